"""An optimization run over several ranges, written to an output folder.

``DIR/<range>/`` receives, when that range completes:

- ``pareto.csv``: ``<variables>, T_pw, T_fw``, one row per non-dominated
  point, sorted by ``T_pw``, at full precision (re-evaluating a row gives
  its objectives);
- ``summary.json``: Sets 1-3, hypervolume and its reference point, seed,
  settings, evaluations, wall time and, for the thesis's ranges, the
  comparison with Tables 5.1-5.3;
- ``front.png`` (Fig. 5.4) and ``relative_transmissibility.png``
  (Figs. 5.5-5.7: Set 2 against the gel glove).

While it runs, ``DIR/<range>/checkpoint.npz`` holds the state every few
generations as data (:mod:`~avglove.optimize.checkpoint`), written atomically; ``resume=True`` continues from it, and
skips a range whose ``summary.json`` was written with the same settings.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..core.parameters import GEL_GLOVE, Parameters
from ..errors import AvgloveError
from ..files import atomic_write_text, make_folder, remove_partial_writes
from ..metrics.weighting import RANGES, band_numbers
from ..parallel.processes import in_processes
from ..results import write_csv
from .nsga2 import run_fingerprint, run_nsga2
from .problem import PROBLEMS, GloveProblem
from .result import OptimizationResult
from .settings import OptimizationSettings
from .space import DesignSpace

__all__ = [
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
]

CHECKPOINT = "checkpoint.npz"


@dataclass(frozen=True)
class RangeJob:
    """One range to optimize: its name, problem, settings and hypervolume reference.

    Attributes
    ----------
    name : str
        The range's name (its sub-folder).
    problem : GloveProblem
        The problem optimized.
    settings : OptimizationSettings
        NSGA-II's settings.
    reference_point : (float, float)
        The hypervolume reference.
    track_hypervolume : bool
        Whether the run keeps the archive's hypervolume after every generation (convergence evidence).

    Examples
    --------
    >>> from avglove.optimize import OptimizationSettings
    >>> job = plan_ranges("high", OptimizationSettings(pop_size=10, n_generations=3))[0]
    >>> job.name, job.reference_point
    ('high', (0.5, 0.5))
    """

    name: str
    problem: GloveProblem
    settings: OptimizationSettings
    reference_point: tuple[float, float]
    track_hypervolume: bool = False

    @property
    def fingerprint(self) -> dict[str, Any]:
        return {
            **run_fingerprint(self.problem, self.settings, self.name),
            "reference_point": list(self.reference_point),
        }


def plan_ranges(
    selected: str,
    settings: OptimizationSettings,
    *,
    space: DesignSpace | None = None,
    base: Parameters = GEL_GLOVE,
    extra_ranges: Mapping[str, tuple[int, int]] | None = None,
    reference_points: Mapping[str, tuple[float, float]] | None = None,
    objectives: str = "weighted",
    track_hypervolume: bool = False,
    hand: Any = None,
) -> list[RangeJob]:
    """Validate everything and return the jobs; nothing is run or written.

    Parameters
    ----------
    selected : str
        A range name, or ``"all"`` for the thesis's three and every extra range.
    settings : OptimizationSettings
    space : DesignSpace, optional
        Default: the nine variables of Sec. 5.2.
    base : Parameters
        The fixed parameters.
    extra_ranges : mapping, optional
        More named ranges, ``{name: (first_band, last_band)}``.
    reference_points : mapping, optional
        Hypervolume reference points by range name, overriding the defaults.
    objectives : str
        A key of :data:`~avglove.optimize.problem.PROBLEMS`: ``"weighted"``
        (``T_pw, T_fw``) or ``"vpa"`` (the VPA-based palm and finger transmissibility).
    track_hypervolume : bool
        Whether each run keeps its hypervolume after every generation.
    hand : Hand, optional
        The hand the gloves are designed on (default the thesis's).

    Returns
    -------
    list of RangeJob
        One per range, in order.

    Raises
    ------
    AvgloveError
        For an unknown range, a redefined thesis range, bad bands or bounds.

    Examples
    --------
    >>> from avglove.optimize import OptimizationSettings
    >>> [job.name for job in plan_ranges("all", OptimizationSettings(pop_size=10, n_generations=3))]
    ['low', 'medium', 'high']
    """
    ranges: dict[str, Any] = dict(RANGES)
    for name, bands in (extra_ranges or {}).items():
        if name in RANGES or name == "all":
            raise AvgloveError(f"range {name!r} is reserved; give your band range another name")
        band_numbers(bands)
        ranges[name] = tuple(bands)
    points = dict(reference_points or {})
    for name, point in points.items():
        if name not in ranges:
            raise AvgloveError(f"reference_points: {name!r} is not a range; allowed: {', '.join(ranges)}")
        if not all(np.isfinite(point)):
            raise AvgloveError(f"reference_points: {name} = {list(point)!r} must be finite")
    if selected == "all":
        names = list(ranges)
    elif selected in ranges:
        names = [selected]
    else:
        raise AvgloveError(f"--range {selected!r} is not allowed: one of {', '.join([*ranges, 'all'])}")
    if objectives not in PROBLEMS:
        raise AvgloveError(f"--objectives {objectives!r} is not allowed: one of {', '.join(PROBLEMS)}")
    space = space if space is not None else DesignSpace.thesis()
    jobs = []
    for name in names:
        problem = PROBLEMS[objectives](
            name if name in RANGES else ranges[name], space, base, name=name, hand=hand
        )
        point = points.get(name, problem.default_reference_point(name))
        jobs.append(RangeJob(name, problem, settings, tuple(float(v) for v in point), track_hypervolume))
    return jobs


def completed_summary(
    folder: Path, fingerprint: dict[str, Any], outputs: tuple[str, ...] = ("pareto.csv",)
) -> dict[str, Any] | None:
    """``folder/summary.json`` where it was written with ``fingerprint`` and ``outputs`` exist; else None.

    What ``--resume`` skips: a part of a run that finished with the same settings.

    Parameters
    ----------
    folder : Path
        A range's folder.
    fingerprint : dict
        The settings the run must have had.
    outputs : tuple of str
        Files that must exist beside ``summary.json``.

    Returns
    -------
    dict or None
        The summary.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> completed_summary(pathlib.Path(tempfile.mkdtemp()), {"seed": 1}) is None
    True
    """
    if not all((folder / name).is_file() for name in outputs):
        return None
    try:
        data = json.loads((folder / "summary.json").read_text("utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and data.get("fingerprint") == fingerprint else None


def run_range(
    job: RangeJob,
    out: Path,
    *,
    resume: bool = False,
    on_generation: Callable[[int, int], None] | None = None,
) -> tuple[dict[str, Any], bool]:
    """Run one range into ``out/<name>/``; return ``(summary, skipped)``.

    With ``resume``, a range already completed with the same settings is
    skipped (its summary is returned) and a checkpoint is continued.

    Parameters
    ----------
    job : RangeJob
        The range.
    out : Path
        The run's folder.
    resume : bool
        Skip a finished range and continue a checkpoint.
    on_generation : callable, optional
        ``on_generation(done, total)`` after each generation.

    Returns
    -------
    summary : dict
        The content of ``summary.json``.
    skipped : bool
        Whether the range was already done.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from avglove.optimize import OptimizationSettings
    >>> job = plan_ranges("high", OptimizationSettings(pop_size=10, n_generations=3))[0]
    >>> out = pathlib.Path(tempfile.mkdtemp())
    >>> summary, skipped = run_range(job, out)
    >>> skipped, sorted(p.name for p in (out / "high").iterdir())[:2]
    (False, ['front.png', 'pareto.csv'])
    >>> run_range(job, out, resume=True)[1]
    True
    """
    return run_in_folder(
        job.problem,
        job.settings,
        out / job.name,
        fingerprint=job.fingerprint,
        write=write_outputs,
        resume=resume,
        on_generation=on_generation,
        range_name=job.name,
        reference_point=job.reference_point,
    )


def run_in_folder(
    problem: GloveProblem,
    settings: OptimizationSettings,
    folder: Path | None,
    *,
    fingerprint: dict[str, Any],
    write: Callable[[OptimizationResult, Path, dict[str, Any]], None],
    resume: bool = False,
    on_generation: Callable[[int, int], None] | None = None,
    summary: Callable[[OptimizationResult], dict[str, Any]] | None = None,
    **run_options: Any,
) -> tuple[dict[str, Any], bool]:
    """One NSGA-II run kept in a folder: a finished one found again, a checkpoint continued, or a new run.

    What every optimizing command shares: with ``resume``, what an interrupted write left is removed and
    a run finished with the same ``fingerprint`` is returned as it is; else the run goes (from its
    checkpoint, ``folder/checkpoint.npz``, where ``resume``) and ``write`` puts its files in ``folder``,
    ``summary.json`` last.

    Parameters
    ----------
    problem : GloveProblem
        The problem (any study's problem derives from it).
    settings : OptimizationSettings
        NSGA-II's settings.
    folder : Path or None
        The run's folder (None: nothing is kept, nothing resumed).
    fingerprint : dict
        What a finished run or a checkpoint must match (:func:`~avglove.optimize.nsga2.run_fingerprint`).
    write : callable
        ``write(result, folder, summary)``: the run's files.
    resume : bool
        Return a finished run, continue a checkpoint.
    on_generation : callable, optional
        ``on_generation(done, total)`` after each generation.
    summary : callable, optional
        What the study adds to the result's summary (``summary(result) -> dict``).
    **run_options
        Passed to :func:`~avglove.optimize.nsga2.run_nsga2` (``range_name``, ``reference_point``).

    Returns
    -------
    summary : dict
        The run's summary and its ``fingerprint``: the content of ``summary.json``.
    skipped : bool
        Whether a finished run was found.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from avglove.optimize import GloveProblem, OptimizationSettings, run_fingerprint
    >>> problem, settings = GloveProblem("high"), OptimizationSettings(pop_size=8, n_generations=2)
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> fingerprint = run_fingerprint(problem, settings, "high")
    >>> first = run_in_folder(problem, settings, folder, fingerprint=fingerprint, write=write_outputs)
    >>> run_in_folder(problem, settings, folder, fingerprint=fingerprint, write=write_outputs, resume=True)[1]
    True
    """
    if resume and folder is not None:
        remove_partial_writes(folder)
        done = completed_summary(folder, fingerprint)
        if done is not None:
            return done, True
        _refuse_other_finished_run(folder, fingerprint)
    result = _checkpointed(problem, settings, folder, resume, on_generation=on_generation, **run_options)
    content = {
        **result.summary(),
        **(summary(result) if summary is not None else {}),
        "fingerprint": fingerprint,
    }
    if folder is not None:
        write(result, folder, content)
    return content, False


def _refuse_other_finished_run(folder: Path, fingerprint: dict[str, Any]) -> None:
    """``--resume`` on a folder holding a finished run made with other settings (and no checkpoint to continue):
    refused, naming the settings that differ, so that the finished run is not replaced without ``--overwrite``."""
    summary, checkpoint = folder / "summary.json", folder / CHECKPOINT
    if checkpoint.exists() or not summary.is_file():
        return
    try:
        old = json.loads(summary.read_text("utf-8")).get("fingerprint")
    except (OSError, ValueError, AttributeError):
        return  # not a run's summary: nothing finished to keep
    if not isinstance(old, dict):
        return
    changed = [
        f"{key} {old.get(key)!r} -> {fingerprint.get(key)!r}"
        for key in sorted(set(old) | set(fingerprint))
        if old.get(key) != fingerprint.get(key)
    ]
    raise AvgloveError(
        f"--resume: {str(folder)!r} holds a finished run made with other settings ({'; '.join(changed[:3])}): "
        "give --overwrite to replace it, or another --out"
    )


def result_in_folder(
    problem: GloveProblem,
    settings: OptimizationSettings,
    folder: Path | None,
    *,
    fingerprint: dict[str, Any],
    resume: bool = False,
    **run_options: Any,
) -> OptimizationResult:
    """:func:`run_in_folder` for a study that needs the front itself: a finished run read back
    (:func:`load_result`), else run (from its checkpoint, where ``resume``) and kept (:func:`write_front`,
    without figures).

    Parameters
    ----------
    problem : GloveProblem
        The problem.
    settings : OptimizationSettings
        NSGA-II's settings.
    folder : Path or None
        The run's folder (None: nothing is kept, nothing resumed).
    fingerprint : dict
        What a finished run or a checkpoint must match.
    resume : bool
        Read a finished run back, continue a checkpoint.
    **run_options
        Passed to :func:`~avglove.optimize.nsga2.run_nsga2` (``range_name``, ``on_generation``).

    Returns
    -------
    OptimizationResult

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from avglove.optimize import GloveProblem, OptimizationSettings, run_fingerprint
    >>> problem, settings = GloveProblem("high"), OptimizationSettings(pop_size=8, n_generations=2)
    >>> folder, fingerprint = pathlib.Path(tempfile.mkdtemp()), run_fingerprint(problem, settings, "high")
    >>> first = result_in_folder(problem, settings, folder, fingerprint=fingerprint)
    >>> again = result_in_folder(problem, settings, folder, fingerprint=fingerprint, resume=True)
    >>> bool(np.array_equal(first.F, again.F))
    True
    """
    if resume and folder is not None:
        found = load_result(folder, problem, settings, fingerprint)
        if found is not None:
            return found
    result = _checkpointed(problem, settings, folder, resume, **run_options)
    if folder is not None:
        write_front(result, folder, {**result.summary(), "fingerprint": fingerprint}, figure=False)
    return result


def _checkpointed(
    problem: GloveProblem,
    settings: OptimizationSettings,
    folder: Path | None,
    resume: bool,
    **run_options: Any,
) -> OptimizationResult:
    """The run, checkpointed in ``folder`` (continued from there where ``resume``)."""
    return run_nsga2(
        problem,
        settings,
        checkpoint=folder / CHECKPOINT if folder is not None else None,
        resume=resume,
        **run_options,
    )


def write_front(
    result: OptimizationResult,
    folder: Path,
    summary: dict[str, Any],
    *,
    figure: bool = True,
    set2: bool = False,
) -> None:
    """Write ``pareto.csv``, ``front.png`` (with ``figure``; the thesis's sets on it where ``summary`` has
    them), ``relative_transmissibility.png`` (with ``set2``), then ``summary.json`` (last: it marks
    completion).

    The folder :func:`load_result` reads back; :func:`write_outputs` is this with every figure.

    Parameters
    ----------
    result : OptimizationResult
        The run.
    folder : Path
        Its folder (made where missing).
    summary : dict
        The content of ``summary.json``.
    figure : bool
        Whether to draw the front.
    set2 : bool
        Whether to draw Set 2 beside the gel glove over 1-1250 Hz (:meth:`OptimizationResult.plot_set2`).

    Returns
    -------
    None

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from avglove.optimize import GloveProblem, OptimizationSettings, run_nsga2
    >>> result = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=8, n_generations=2))
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> write_front(result, folder, result.summary(), figure=False)
    >>> sorted(p.name for p in folder.iterdir())
    ['pareto.csv', 'summary.json']
    """
    from ..plotting import save_figure

    make_folder(folder)
    write_csv(result.columns(), folder / "pareto.csv")
    if figure:
        save_figure(result.plot(summary.get("thesis_sets")), folder / "front.png")
    if set2:
        f = np.geomspace(1.0, 1250.0, 800)  # the whole range: what the glove does outside its band shows
        fig, _ = result.plot_set2(f, title=f"Optimized glove, {result.range_name} range (cf. Figs. 5.5-5.7)")
        save_figure(fig, folder / "relative_transmissibility.png")
    atomic_write_text(folder / "summary.json", json.dumps(summary, indent=2, allow_nan=False) + "\n")


def load_result(
    folder: Path, problem: GloveProblem, settings: OptimizationSettings, fingerprint: dict[str, Any]
) -> OptimizationResult | None:
    """A finished run read back from its folder (:func:`write_front`), where it was run with ``fingerprint``.

    Parameters
    ----------
    folder : Path
        The run's folder: ``summary.json`` and ``pareto.csv``.
    problem : GloveProblem
        The problem it was run on.
    settings : OptimizationSettings
        Its settings.
    fingerprint : dict
        What the run must have had (:func:`~avglove.optimize.nsga2.run_fingerprint`).

    Returns
    -------
    OptimizationResult or None
        The front to the last digit (the CSV holds every digit), its sets and hypervolume; None where the
        folder holds no such run, or one that does not fit the problem (it is then run again).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from avglove.optimize import GloveProblem, OptimizationSettings, run_fingerprint, run_nsga2
    >>> problem, settings = GloveProblem("high"), OptimizationSettings(pop_size=8, n_generations=2)
    >>> result = run_nsga2(problem, settings)
    >>> fingerprint = run_fingerprint(problem, settings, "high")
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> write_front(result, folder, {**result.summary(), "fingerprint": fingerprint}, figure=False)
    >>> again = load_result(folder, problem, settings, fingerprint)
    >>> bool(np.array_equal(again.F, result.F)), again.hypervolume == result.hypervolume
    (True, True)
    """
    import csv

    summary = completed_summary(folder, fingerprint)
    if summary is None:
        return None
    names = [*problem.space.names, *problem.objectives]
    try:
        with open(folder / "pareto.csv", newline="", encoding="utf-8") as handle:
            rows = list(csv.DictReader(handle))
        table = np.array([[float(row[n]) for n in names] for row in rows], dtype=float).reshape(
            -1, len(names)
        )
        stopped = summary.get("stopped") or {}
        counts = int(summary["n_evaluations"]), float(summary["wall_time_s"])
    except (OSError, ValueError, KeyError, TypeError):
        return None  # not usable: the run is redone
    X, F = table[:, : problem.n_var], table[:, problem.n_var :]
    if not (len(X) and np.all(np.isfinite(table)) and np.all(X >= problem.xl) and np.all(X <= problem.xu)):
        return None
    return OptimizationResult.from_front(
        problem,
        settings,
        X,
        F,
        range_name=summary.get("range", problem.range_name),
        reference_point=tuple(summary["reference_point"]),
        n_evaluations=counts[0],
        wall_time_s=counts[1],
        generations=stopped.get("generation"),
        stop_reason=stopped.get("reason"),
    )


def write_outputs(result: OptimizationResult, folder: Path, summary: dict[str, Any]) -> None:
    """Write ``pareto.csv``, the figures, then ``summary.json`` (last: it marks completion).

    Parameters
    ----------
    result : OptimizationResult
        The run.
    folder : Path
        Its folder (made where missing).
    summary : dict
        The content of ``summary.json``.

    Returns
    -------
    None

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from avglove.optimize import GloveProblem, OptimizationSettings, run_nsga2
    >>> result = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=10, n_generations=2))
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> write_outputs(result, folder, result.summary())
    >>> sorted(p.name for p in folder.iterdir())
    ['front.png', 'pareto.csv', 'relative_transmissibility.png', 'summary.json']
    """
    write_front(result, folder, summary, set2=True)


def _run_job(job: RangeJob) -> OptimizationResult:
    return run_nsga2(
        job.problem,
        job.settings,
        range_name=job.name,
        reference_point=job.reference_point,
        track_hypervolume=job.track_hypervolume,
    )


def run_many(jobs: Sequence[RangeJob], *, processes: int | None = None) -> list[OptimizationResult]:
    """Independent NSGA-II runs, on several cores (:func:`plan_ranges` makes the jobs).

    Each run is seeded by its own settings, so the results are those of
    :func:`~avglove.optimize.nsga2.run_nsga2` run one after the other (tested), in the order of
    ``jobs``. ``processes`` (default: the cores, at most one per job) worker
    processes are started fresh (``spawn``), each with one numba thread
    (:func:`~avglove.parallel.processes.in_processes`); ``processes=1`` runs here.

    Parameters
    ----------
    jobs : sequence of RangeJob
        The runs: each its range, problem, settings, reference point, and whether it tracks its
        hypervolume.
    processes : int, optional
        Worker processes.

    Returns
    -------
    list of OptimizationResult
        In the order of ``jobs``.

    Examples
    --------
    >>> small = OptimizationSettings(pop_size=10, n_generations=3)
    >>> jobs = plan_ranges("high", small) + plan_ranges("low", small, objectives="vpa")
    >>> [r.range_name for r in run_many(jobs, processes=1)]
    ['high', 'low']
    """
    return in_processes(_run_job, [(job,) for job in jobs], processes)
