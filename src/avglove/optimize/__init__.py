"""The optimization engine: multi-objective design with pymoo's NSGA-II (thesis Sec. 5.2).

The objectives are the relative W_h-weighted palm and finger transmissibility
``(T_pw, T_fw)`` over a band range, both minimised. The default design
variables and bounds are the nine of Sec. 5.2,
``m_g3, k_4, k_5, k_6, k_7, c_4, c_5, c_6, c_7``; every other parameter keeps
its gel-glove (Table 4.1) value, as the thesis states ("the other parameters
of the optimization glove are not changed"), so ``m_g4`` stays 0.0651 kg
while ``m_g3`` varies, and ``k_7, c_7`` vary independently of ``k_6, c_6``.

Decision making on the final front:

- **Set 1**: the point of least ``T_pw`` (ties: least ``T_fw``);
- **Set 3**: the point of least ``T_fw`` (ties: least ``T_pw``);
- **Set 2**: the trade-off point nearest the ideal point once both
  objectives are normalised to ``[0, 1]`` over the front
  (``(F - ideal) / (nadir - ideal)``, Euclidean distance).

The front's hypervolume (pymoo's indicator) is measured from a fixed
reference point per range, :data:`REFERENCE_POINTS`, so that runs compare.
Randomness comes from one ``numpy.random.Generator`` per range, derived from
the seed and the range name, so a range gives the same front whether it runs
alone or with the others. A run can checkpoint its whole state (population,
generator, generation, the archive's hypervolume so far) and resume to the same front.

A run stops when it has converged (:func:`has_converged`): when the archive's
hypervolume has grown by less than ``stop_tolerance`` of itself over the last
``stop_window`` generations; ``n_generations`` is the upper limit, and
``stop_tolerance = 0`` runs every one of them.

The engine's rooms: :mod:`~avglove.optimize.space` (variables and bounds), :mod:`~avglove.optimize.problem`
(the vectorised problems every study's problem derives from), :mod:`~avglove.optimize.nsga2` (the loop),
:mod:`~avglove.optimize.convergence` (the stop and the archive), :mod:`~avglove.optimize.sets` (decision
making), :mod:`~avglove.optimize.result`, :mod:`~avglove.optimize.settings` (loaded without pymoo),
:mod:`~avglove.optimize.checkpoint` (state as data) and :mod:`~avglove.optimize.runs` (output folders,
resume, several runs on several cores). The names below load their module on first use, so that
``from avglove.optimize.settings import OptimizationSettings`` loads no numerical library.
"""

_LAZY = {
    **dict.fromkeys(("DesignSpace",), "space"),
    **dict.fromkeys(
        ("GloveProblem", "VPAProblem", "PROBLEMS", "REFERENCE_POINTS", "DEFAULT_REFERENCE_POINT"), "problem"
    ),
    **dict.fromkeys(("has_converged", "ParetoArchive"), "convergence"),
    **dict.fromkeys(("choose_sets",), "sets"),
    **dict.fromkeys(("OptimizationResult", "compare_with_thesis"), "result"),
    **dict.fromkeys(("run_nsga2", "range_generator", "run_fingerprint"), "nsga2"),
    **dict.fromkeys(("OptimizationSettings", "LIMITS", "STOP_TOLERANCE_LIMITS"), "settings"),
    **dict.fromkeys(("Checkpoint", "save_checkpoint", "load_checkpoint", "restore_nsga2"), "checkpoint"),
    **dict.fromkeys(
        (
            "RangeJob",
            "plan_ranges",
            "run_range",
            "run_in_folder",
            "result_in_folder",
            "completed_summary",
            "write_outputs",
            "write_front",
            "load_result",
            "run_many",
        ),
        "runs",
    ),
}
"""Where each public name lives."""


def __getattr__(name: str):  # noqa: ANN202 - module attribute hook
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__all__ = sorted(_LAZY)
