"""A design over a population: every design for every subject, in process or on Dask, and the statistics."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...core.parameters import GEL_GLOVE, Parameters
from ...errors import AvgloveError
from ...metrics.designs import evaluate_designs
from ...metrics.screening import LIMITS
from ...metrics.weighting import RANGES
from ...parallel.cluster import KERNEL_ROWS, plan_chunks, run_plan, runner_for
from .subjects import Subjects

__all__ = ["PopulationResult", "evaluate_rows", "evaluate_statistic", "evaluate_population", "statistic"]


def _rows(
    subjects: Subjects,
    X: np.ndarray,
    names: tuple[str, ...],
    bands: tuple[int, int],
    base_values: Mapping[str, float],
    start: int,
    stop: int,
) -> np.ndarray:
    """Rows ``start .. stop`` of designs x subjects: objectives (rows, 2). One task.

    The rows go to the kernel :data:`~avglove.parallel.cluster.KERNEL_ROWS` at a
    time, so that the working set stays in cache whatever the task's size.
    """
    base, models, extra = subjects.on_hand(Parameters(**base_values))
    variables = list(names) + list(subjects.names)
    parts = []
    for a in range(start, stop, KERNEL_ROWS):
        d, s = np.divmod(np.arange(a, min(stop, a + KERNEL_ROWS)), subjects.n)
        Y = np.column_stack([X[d], subjects.values[s]])
        parts.append(
            evaluate_designs(Y, variables, bands, base=base, extra=extra, chunk_size=KERNEL_ROWS, **models).F
        )
    return np.concatenate(parts) if parts else np.empty((0, 2))


def evaluate_rows(
    X: np.ndarray,
    names: Sequence[str],
    subjects: Subjects,
    bands: tuple[int, int],
    *,
    base: Parameters = GEL_GLOVE,
    client: Any = None,
    chunk_rows: int | None = None,
) -> np.ndarray:
    """Objectives of every design for every subject, shape (D, S, 2), in process or on Dask.

    The cut into tasks never changes a number: every row is computed alone.

    Parameters
    ----------
    X : ndarray, shape (D, k)
        Designs over the variables ``names``.
    names : sequence of str
    subjects : Subjects
    bands : (int, int)
        First and last band numbers.
    base : Parameters
        Every parameter that is neither a design variable nor a subject's.
    client : dask.distributed.Client or DaskRunner, optional
        Where the tasks run; the rows are cut by :func:`~avglove.parallel.cluster.plan_chunks`
        for its worker threads (in process where the work is too small to pay
        for the tasks). None: in process.
    chunk_rows : int, optional
        A fixed chunk size instead of the plan.
    names : sequence of str
        The design variables.
    subjects : Subjects
        The population.

    Returns
    -------
    ndarray, shape (D, S, 2)
        ``(T_pw, T_fw)`` per design and subject.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.studies.robust import lognormal_subjects
    >>> subjects = lognormal_subjects(20, rng=np.random.default_rng(1))
    >>> evaluate_rows(np.array([[1e5], [2e5]]), ["k_6"], subjects, (23, 31)).shape
    (2, 20, 2)
    """
    X = np.atleast_2d(np.asarray(X, dtype=float))
    overlap = set(names) & set(subjects.names)
    if overlap:
        raise AvgloveError(f"design variables {sorted(overlap)} are also subject parameters")
    runner = runner_for(client)
    total, n_bands = X.shape[0] * subjects.n, int(bands[1]) - int(bands[0]) + 1
    plan = (
        plan_chunks(total, n_bands, 0, chunk_rows=chunk_rows)
        if runner is None
        else runner.plan(total, n_bands, chunk_rows)
    )
    base_values = {k: float(v) for k, v in base.as_dict().items()}
    args = [(X, tuple(names), (int(bands[0]), int(bands[1])), base_values, a, b) for a, b in plan.bounds]
    return np.concatenate(run_plan(runner, plan, _rows, subjects, args)).reshape(X.shape[0], subjects.n, 2)


def _design_statistics(
    subjects: Subjects,
    X: np.ndarray,
    names: tuple[str, ...],
    bands: tuple[int, int],
    base_values: Mapping[str, float],
    statistic_name: str,
    start: int,
    stop: int,
) -> np.ndarray:
    """The statistic over the subjects of designs ``start .. stop``: (designs, 2). One task."""
    F = _rows(subjects, X[start:stop], names, bands, base_values, 0, (stop - start) * subjects.n)
    return statistic(F.reshape(stop - start, subjects.n, 2), statistic_name, axis=1)


def evaluate_statistic(
    X: np.ndarray,
    names: Sequence[str],
    subjects: Subjects,
    bands: tuple[int, int],
    statistic_name: str = "mean",
    *,
    base: Parameters = GEL_GLOVE,
    client: Any = None,
) -> np.ndarray:
    """The statistic of ``(T_pw, T_fw)`` over the subjects for every design, (D, 2), in process or on Dask.

    The same numbers as ``statistic(evaluate_rows(...), statistic_name)``, but
    each task reduces its designs' rows itself, so only (D, 2) values travel
    back from the workers (the objective of :class:`RobustProblem`).

    Parameters
    ----------
    X : ndarray, shape (D, k)
        Designs over the variables ``names``.
    names : sequence of str
        The design variables.
    subjects : Subjects
        The population.
    bands : (int, int)
        First and last band numbers.
    statistic_name : str, default "mean"
        ``"mean"`` or a percentile ``"p<q>"``.
    base : Parameters
        Every other parameter.
    client : dask.distributed.Client or DaskRunner, optional
        Where the tasks run (None: in process).

    Returns
    -------
    ndarray, shape (D, 2)
        The statistic of ``T_pw`` and ``T_fw`` per design.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.studies.robust import lognormal_subjects
    >>> subjects = lognormal_subjects(30, rng=np.random.default_rng(1))
    >>> X = np.array([[1e5], [2e5]])
    >>> a = evaluate_statistic(X, ["k_6"], subjects, (23, 31), "p95")
    >>> bool(np.array_equal(a, statistic(evaluate_rows(X, ["k_6"], subjects, (23, 31)), "p95")))
    True
    """
    X = np.atleast_2d(np.asarray(X, dtype=float))
    statistic(np.zeros((1, 2)), statistic_name)  # validates the name
    runner = runner_for(client)
    designs, n_bands = X.shape[0], int(bands[1]) - int(bands[0]) + 1
    plan = plan_chunks(designs * subjects.n, n_bands, 0 if runner is None else runner.slots)
    per_design = plan.by_items(designs)
    base_values = {k: float(v) for k, v in base.as_dict().items()}
    args = [
        (X, tuple(names), (int(bands[0]), int(bands[1])), base_values, statistic_name, a, b)
        for a, b in per_design.bounds
    ]
    return np.concatenate(run_plan(runner, per_design, _design_statistics, subjects, args))


def statistic(values: np.ndarray, name: str, axis: int = 1) -> np.ndarray:
    """``"mean"`` or a percentile ``"p<q>"`` (``"p95"``) of ``values`` over ``axis``.

    Parameters
    ----------
    values : ndarray
        The values, e.g. (D, S, 2) objectives.
    name : str
        ``"mean"`` or ``"p<q>"`` with ``0 <= q <= 100``.
    axis : int, default 1
        The axis reduced (the subjects).

    Returns
    -------
    ndarray
        ``values`` without ``axis``.

    Examples
    --------
    >>> import numpy as np
    >>> float(statistic(np.arange(101.0)[None, :], "p95")[0])
    95.0
    """
    if name == "mean":
        return np.mean(values, axis=axis)
    if name.startswith("p"):
        try:
            q = float(name[1:])
        except ValueError:
            q = -1.0
        if 0 <= q <= 100:
            return np.percentile(values, q, axis=axis)
    raise AvgloveError(f"statistic = {name!r} is not allowed; allowed: mean, p0 .. p100 (e.g. p95)")


@dataclass(frozen=True, eq=False)
class PopulationResult:
    """Objectives of designs over a population, per range.

    ``F[range]`` has shape (D, S, 2); ``passes`` (D, S) is the screening
    estimate of each subject (medium and high ranges).

    Attributes
    ----------
    subjects : Subjects
        The population.
    F : dict of str to ndarray
        Per range, the objectives (D, S, 2).
    passes : ndarray of bool, shape (D, S), or None
        The screening estimate per design and subject (with the medium and high ranges).

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.studies.robust import lognormal_subjects
    >>> subjects = lognormal_subjects(20, rng=np.random.default_rng(1))
    >>> r = evaluate_population(np.array([[1e5]]), ["k_6"], subjects)
    >>> sorted(r.F), r.passes.shape
    (['high', 'low', 'medium'], (1, 20))
    """

    subjects: Subjects
    F: dict[str, np.ndarray]
    passes: np.ndarray | None

    def summary(self, design: int = 0) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for name, F in self.F.items():
            out[name] = {
                objective: {
                    "mean": float(F[design, :, j].mean()),
                    "p5": float(np.percentile(F[design, :, j], 5)),
                    "p50": float(np.percentile(F[design, :, j], 50)),
                    "p95": float(np.percentile(F[design, :, j], 95)),
                }
                for j, objective in enumerate(("T_pw", "T_fw"))
            }
        if self.passes is not None:
            out["screening_pass_share"] = float(self.passes[design].mean())
        out["subjects"] = self.subjects.n
        return out


def evaluate_population(
    X: np.ndarray,
    names: Sequence[str],
    subjects: Subjects,
    *,
    ranges: Sequence[str] = tuple(RANGES),
    base: Parameters = GEL_GLOVE,
    client: Any = None,
) -> PopulationResult:
    """Every design over every subject and range, with the screening share when both are available.

    Parameters
    ----------
    X : ndarray, shape (D, k)
        Designs over the variables ``names``.
    names : sequence of str
        The design variables.
    subjects : Subjects
        The population.
    ranges : sequence of str
        The ranges evaluated.
    base : Parameters
        Every other parameter.
    client : dask.distributed.Client or DaskRunner, optional
        Where the tasks run (None: in process).

    Returns
    -------
    PopulationResult
        Per range the objectives of every design and subject, and the screening.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.studies.robust import lognormal_subjects
    >>> subjects = lognormal_subjects(50, rng=np.random.default_rng(1))
    >>> r = evaluate_population(np.array([[1e5]]), ["k_6"], subjects)
    >>> r.F["high"].shape
    (1, 50, 2)
    """
    runner = runner_for(client)
    F = {name: evaluate_rows(X, names, subjects, RANGES[name], base=base, client=runner) for name in ranges}
    passes = None
    if "medium" in F and "high" in F:
        passes = (F["medium"][..., 0] <= LIMITS["medium"]) & (F["high"][..., 0] <= LIMITS["high"])
    return PopulationResult(subjects, F, passes)
