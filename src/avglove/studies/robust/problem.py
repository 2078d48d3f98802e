"""Robust optimization: NSGA-II on a statistic over a population, beside the nominal optimum."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ...core.parameters import GEL_GLOVE, Parameters
from ...metrics.designs import evaluate_designs
from ...metrics.weighting import RANGES
from ...optimize.problem import GloveProblem
from ...optimize.space import DesignSpace
from ...parallel.cluster import runner_for
from .population import evaluate_statistic, statistic
from .subjects import Subjects

__all__ = ["RobustProblem", "robust_comparison", "NOMINAL"]


class RobustProblem(GloveProblem):
    """``(stat T_pw, stat T_fw)`` over a population of subjects, for NSGA-II.

    The Dask client (if any) is not part of a checkpoint; attach one with
    :meth:`attach`.

    Parameters
    ----------
    bands : str or (int, int)
        The range.
    subjects : Subjects
        The population.
    statistic_name : str, default "mean"
        ``"mean"`` or a percentile ``"p<q>"`` (:func:`statistic`).
    space : DesignSpace, optional
        The variables (default the nine of Sec. 5.2).
    base : Parameters
        Every parameter that is neither a variable nor a subject's.
    name : str, optional
        The range's name in results.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.studies.robust import lognormal_subjects
    >>> subjects = lognormal_subjects(20, rng=np.random.default_rng(1))
    >>> problem = RobustProblem("high", subjects, "p95")
    >>> problem.evaluate(np.vstack([problem.xl, problem.xu])).shape
    (2, 2)
    """

    def __init__(
        self,
        bands: Any,
        subjects: Subjects,
        statistic_name: str = "mean",
        space: DesignSpace | None = None,
        base: Parameters = GEL_GLOVE,
        name: str | None = None,
    ) -> None:
        statistic(np.zeros((1, 2)), statistic_name)  # validates the name
        super().__init__(bands, space, base, name=name, hand=subjects.hand)
        self.subjects = subjects
        self.statistic_name = statistic_name
        self._client: Any = None

    def fingerprint(self) -> dict[str, Any]:
        return {
            **super().fingerprint(),
            "statistic": self.statistic_name,
            "subjects": self.subjects.n,
            "subjects_sha256": self.subjects.sha256,
        }

    def attach(self, client: Any) -> RobustProblem:
        """Evaluate on ``client`` (a Dask client or :class:`~avglove.parallel.cluster.DaskRunner`; None: in process)."""
        self._client = runner_for(client)
        return self

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_client"] = None
        return state

    def evaluate_designs(self, X: np.ndarray) -> np.ndarray:
        return evaluate_statistic(
            X,
            self.space.names,
            self.subjects,
            (int(self.bands[0]), int(self.bands[-1])),
            self.statistic_name,
            base=self.base,
            client=self._client,
        )


def robust_comparison(
    range_name: str,
    subjects: Subjects,
    settings: Any,
    *,
    statistic_name: str = "mean",
    client: Any = None,
    checkpoint_dir: Path | None = None,
    resume: bool = False,
    on_generation: Any = None,
) -> dict[str, Any]:
    """The nominal and the robust optimum of one range, both evaluated on the same population.

    Returns the two :class:`OptimizationResult` (``"nominal"``, ``"robust"``),
    ``"rows"``: for Sets 1-3 of each, the statistic of ``T_pw`` and ``T_fw``
    over the population and the nominal-subject values, and ``"dominance"``:
    the robust front holds the nominal front's designs evaluated on the
    population, so it weakly dominates every one of them (the counts say so).

    Parameters
    ----------
    range_name : str
        The range.
    subjects : Subjects or HandSet
        The population: subjects drawn or read, or several hands (:class:`~avglove.studies.hands.HandSet`,
        evaluated in this process; each row also gives the design on every hand).
    settings : OptimizationSettings
        NSGA-II's budget for both runs.
    statistic_name : str, default "mean"
        The robust objective's statistic.
    client : dask.distributed.Client or DaskRunner, optional
        Where the population is evaluated.
    checkpoint_dir : Path, optional
        Where each run keeps its checkpoint.
    resume : bool
        Continue from the checkpoints.
    on_generation : callable, optional
        ``on_generation(done, total)`` after each generation (progress).

    Returns
    -------
    dict
        ``nominal``, ``robust``, ``rows`` and ``dominance``, as above.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.studies.robust import lognormal_subjects
    >>> subjects = lognormal_subjects(20, rng=np.random.default_rng(1))
    >>> from avglove.optimize import OptimizationSettings
    >>> r = robust_comparison("high", subjects, OptimizationSettings(pop_size=10, n_generations=3))
    >>> sorted(r)
    ['dominance', 'nominal', 'robust', 'rows']
    """
    from ...optimize.nsga2 import run_nsga2

    folder = Path(checkpoint_dir) if checkpoint_dir is not None else None
    client = runner_for(client)
    hand = subjects.hand if isinstance(subjects, Subjects) else None
    nominal = _nominal_run(folder, range_name, settings, resume, hand)
    hands = not isinstance(subjects, Subjects)
    if hands:
        problem = subjects.problem(range_name, statistic_name, name=range_name)
    else:
        problem = RobustProblem(range_name, subjects, statistic_name, name=range_name).attach(client)
    searched = run_nsga2(
        problem,
        settings,
        range_name=f"{range_name}-robust",
        checkpoint=None if folder is None else folder / "checkpoint.npz",
        resume=resume,
        on_generation=on_generation,
    )
    robust, dominance = _with_nominal_front(searched, nominal, problem)
    rows = []
    for label, result in (("nominal optimum", nominal), ("robust optimum", robust)):
        X = np.array([result.X[result.sets[k]] for k in ("set1", "set2", "set3")])
        if hands:
            each = problem.per_hand(X)
            on_population = statistic(each, statistic_name, axis=1)
        else:
            on_population = evaluate_statistic(
                X, result.space.names, subjects, RANGES[range_name], statistic_name, client=client
            )
        on_nominal = (
            evaluate_designs(X, result.space.names, range_name).F
            if hand is None
            else GloveProblem(range_name, hand=hand).evaluate_designs(X)
        )
        for k, set_name in enumerate(("set1", "set2", "set3")):
            row = {
                "design": f"{label} {set_name}",
                f"{statistic_name}_T_pw": float(on_population[k, 0]),
                f"{statistic_name}_T_fw": float(on_population[k, 1]),
                "nominal_T_pw": float(on_nominal[k, 0]),
                "nominal_T_fw": float(on_nominal[k, 1]),
            }
            if hands:
                row["on_each_hand"] = {
                    h: [float(v) for v in each[k, i]] for i, h in enumerate(subjects.names)
                }
            rows.append(row)
    return {"nominal": nominal, "robust": robust, "rows": rows, "dominance": dominance}


NOMINAL = "nominal"
"""The sub-folder of a range that keeps its finished nominal run (``pareto.csv``, ``summary.json``: the run
folder :func:`~avglove.optimize.runs.load_result` reads), so that ``--resume`` does not redo it."""


def _nominal_run(folder: Path | None, range_name: str, settings: Any, resume: bool, hand: Any = None) -> Any:
    """The nominal optimum of the range on ``hand`` (None: the thesis's): read back from ``folder/nominal`` where
    ``resume`` finds it, else run (checkpointed there) and kept there."""
    from ...optimize.nsga2 import run_fingerprint
    from ...optimize.runs import result_in_folder

    problem = GloveProblem(range_name, hand=hand)
    return result_in_folder(
        problem,
        settings,
        None if folder is None else folder / NOMINAL,
        fingerprint=run_fingerprint(problem, settings, range_name),
        resume=resume,
        range_name=range_name,
    )


def _with_nominal_front(robust: Any, nominal: Any, problem: RobustProblem) -> tuple[Any, dict[str, int]]:
    """The robust front merged with the nominal front's designs evaluated on the population.

    The robust search may miss a design the nominal one found; archiving the
    nominal designs, scored by the same statistic on the same subjects, makes
    the robust front weakly dominate them, so its Sets 1 and 3 are never worse
    than the nominal optimum's on that population.
    """
    import dataclasses

    from pymoo.indicators.hv import HV

    from ...optimize.convergence import ParetoArchive
    from ...optimize.sets import choose_sets

    on_population = problem.evaluate_designs(nominal.X)
    archive = ParetoArchive(problem.n_var)
    archive.add(robust.X, robust.F)
    archive.add(nominal.X, on_population)
    merged = dataclasses.replace(
        robust,
        X=archive.X,
        F=archive.F,
        sets=choose_sets(archive.F),
        hypervolume=float(HV(ref_point=np.asarray(robust.reference_point))(archive.F)),
    )
    weakly = np.all(archive.F[None, :, :] <= on_population[:, None, :], axis=2).any(axis=1)
    from_nominal = sum(any(np.array_equal(x, y) for y in nominal.X) for x in archive.X)
    return merged, {
        "nominal_front_points": int(len(nominal.X)),
        "robust_front_points": int(len(archive.X)),
        "robust_points_from_the_nominal_front": int(from_nominal),
        "nominal_points_weakly_dominated": int(weakly.sum()),
    }
