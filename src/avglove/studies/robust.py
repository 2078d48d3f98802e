"""Robust glove design across hand-arm variability, in process or scaled out on Dask.

- **Subjects** (:func:`lognormal_subjects`, :func:`subjects_from_csv`): each
  hand-arm parameter (``m_0 ... c_3``; not the glove, not the wheel) drawn
  lognormal with median the nominal value and a coefficient of variation
  (default 20%), optionally correlated (one coefficient between all
  log-parameters, or a full matrix), from a seeded ``numpy.random.Generator``;
  or user samples from a CSV (missing columns keep their nominal value).
- **A design over a population** (:func:`evaluate_population`): ``T_pw``
  and ``T_fw`` of every design for every subject, their mean, P5, P50 and P95
  per range, and the share of subjects for whom the screening estimate
  passes (``T_pw`` <= 0.90 over the medium range and <= 0.60 over the high).
- **Robust optimization** (:class:`RobustProblem`): NSGA-II on a statistic of
  ``(T_pw, T_fw)`` over the population (``"mean"`` or a percentile such as
  ``"p95"``).
- **Scale-out** (:mod:`avglove.parallel.cluster`): the subjects x designs
  rows are cut into chunks sized to the cluster's worker threads, each one
  kernel call; in process they run in a loop, with a Dask client as tasks on
  its workers (in process where the work is too small to pay for the tasks).
  Every row is computed alone, so the numbers are identical whatever the
  cut and wherever it runs (tested on a real ``LocalCluster``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..core.parameters import GEL_GLOVE, HAND_ARM_NAMES, Parameters
from ..errors import AvgloveError
from ..io import read_csv_columns
from ..metrics.designs import evaluate_designs
from ..metrics.screening import LIMITS
from ..metrics.weighting import RANGES
from ..optimize.problem import GloveProblem
from ..optimize.space import DesignSpace
from ..parallel.cluster import KERNEL_ROWS, plan_chunks, run_plan, runner_for

__all__ = [
    "Subjects",
    "lognormal_subjects",
    "subjects_from_csv",
    "check_subjects",
    "PopulationResult",
    "evaluate_rows",
    "evaluate_statistic",
    "evaluate_population",
    "statistic",
    "RobustProblem",
    "robust_comparison",
]


@dataclass(frozen=True, eq=False)
class Subjects:
    """A population: ``values`` (S, k) of the hand-arm parameters ``names``.

    Attributes
    ----------
    names : tuple of str
        Hand-arm parameter symbols.
    values : ndarray, shape (S, k)
        One row per subject.

    Examples
    --------
    >>> import numpy as np
    >>> subjects = lognormal_subjects(20, rng=np.random.default_rng(1))
    >>> subjects.n, subjects.values.shape[1] == len(subjects.names)
    (20, True)
    """

    names: tuple[str, ...]
    values: np.ndarray

    @property
    def n(self) -> int:
        return self.values.shape[0]

    @property
    def sha256(self) -> str:
        """The SHA-256 of the values: what a checkpoint or a finished run checks it was made with."""
        import hashlib

        return hashlib.sha256(np.ascontiguousarray(self.values).tobytes()).hexdigest()


def lognormal_subjects(
    n: int,
    *,
    rng: np.random.Generator,
    cv: float = 0.2,
    correlation: float | np.ndarray = 0.0,
    base: Parameters = GEL_GLOVE,
    names: Sequence[str] = HAND_ARM_NAMES,
) -> Subjects:
    """Draw ``n`` subjects: lognormal hand-arm parameters, median the nominal value.

    Parameters
    ----------
    n : int
        Number of subjects.
    rng : numpy.random.Generator
        The source of randomness.
    cv : float, default 0.2
        Coefficient of variation of each parameter; ``sigma = sqrt(ln(1 + cv^2))``
        of its logarithm.
    correlation : float or ndarray, default 0
        One coefficient between every pair of log-parameters, or a (k, k)
        correlation matrix.
    base : Parameters
        The nominal values.
    names : sequence of str
        The parameters that vary (default every hand-arm parameter).

    Returns
    -------
    Subjects
        The population.

    Examples
    --------
    >>> import numpy as np
    >>> s = lognormal_subjects(20000, rng=np.random.default_rng(0))
    >>> cv = s.values.std(axis=0) / s.values.mean(axis=0)
    >>> bool(np.all(np.abs(cv - 0.2) < 0.01))
    True
    """
    if not isinstance(rng, np.random.Generator):
        raise AvgloveError(f"rng = {rng!r} is not a numpy.random.Generator")
    if int(n) < 1:
        raise AvgloveError(f"subjects = {n!r} is not allowed: it must be an integer >= 1")
    if not (np.isfinite(cv) and cv >= 0):
        raise AvgloveError(f"cv = {cv!r} is not allowed: it must be finite and >= 0")
    names = tuple(names)
    k = len(names)
    R = np.full((k, k), float(correlation)) if np.ndim(correlation) == 0 else np.asarray(correlation, float)
    np.fill_diagonal(R, 1.0)
    if R.shape != (k, k) or not np.allclose(R, R.T):
        raise AvgloveError(f"correlation must be a number or a symmetric ({k}, {k}) matrix")
    try:
        L = np.linalg.cholesky(R)
    except np.linalg.LinAlgError:
        raise AvgloveError(
            "correlation is not positive definite (for one coefficient: need -1/(k-1) < r < 1)"
        ) from None
    sigma = np.sqrt(np.log1p(float(cv) ** 2))
    nominal = np.array([base[name] for name in names])
    normals = rng.standard_normal((int(n), k)) @ L.T
    return Subjects(names, nominal * np.exp(sigma * normals))


def subjects_from_csv(path: str | Path, base: Parameters = GEL_GLOVE) -> Subjects:
    """Read subjects from a CSV whose columns are hand-arm parameter symbols (others rejected).

    Parameters
    ----------
    path : path
        The CSV file: one column per hand-arm parameter, one row per subject.
    base : Parameters
        The glove and every parameter the file does not give.

    Returns
    -------
    Subjects
        The population over every hand-arm parameter: the file's columns, ``base`` for the others.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "s.csv"
    >>> _ = path.write_text("k_3,m_p\\n55000,1.4\\n60000,1.5\\n")
    >>> s = subjects_from_csv(path)
    >>> s.n, s.values[:, s.names.index("k_3")].tolist()
    (2, [55000.0, 60000.0])
    """
    columns = read_csv_columns(path, HAND_ARM_NAMES, option="--samples")
    for name, values in columns.items():
        if np.any(values <= 0):
            raise AvgloveError(f"--samples {str(path)!r}: {name} must be > 0 in every row")
    n = len(next(iter(columns.values())))
    values = np.column_stack([columns.get(name, np.full(n, base[name])) for name in HAND_ARM_NAMES])
    return Subjects(HAND_ARM_NAMES, values)


def check_subjects(subjects: Subjects, base: Parameters = GEL_GLOVE, *, where: str = "subject") -> None:
    """Check that the gel glove's response is finite for every subject, before any long run.

    Parameters
    ----------
    subjects : Subjects
        The population.
    base : Parameters
        The glove and every other parameter.
    where : str, default "subject"
        What a row is called in the message (``"row"`` of a CSV, say).

    Raises
    ------
    ModelError
        If the glove of ``base`` does not tie the hand to the handle.
    AvgloveError
        Naming the first subject (1-based, as ``where`` counts them) whose
        hand-arm parameters give a non-finite or singular response.

    Examples
    --------
    >>> import numpy as np
    >>> subjects = lognormal_subjects(20, rng=np.random.default_rng(1))
    >>> check_subjects(subjects)
    """
    from ..core.handarm import GLOVED

    GLOVED.assemble(base)  # a glove that leaves the hand loose is a ModelError for every subject
    names = list(subjects.names)
    for bands in RANGES.values():
        T = evaluate_designs(subjects.values, names, bands, base=base, check_finite=False)
        ok = np.isfinite(T.T_pw) & np.isfinite(T.T_fw)
        if not np.all(ok):
            i = int(np.argmin(ok))
            shown = ", ".join(
                f"{n} = {subjects.values[i, j]:.6g}"
                for j, n in enumerate(names)
                if subjects.values[i, j] != base[n]
            )
            raise AvgloveError(
                f"{where} {i + 1} gives a non-finite response ({shown or 'nominal values'}): "
                "check its hand-arm parameters"
            )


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
    base = Parameters(**base_values)
    variables = list(names) + list(subjects.names)
    parts = []
    for a in range(start, stop, KERNEL_ROWS):
        d, s = np.divmod(np.arange(a, min(stop, a + KERNEL_ROWS)), subjects.n)
        Y = np.column_stack([X[d], subjects.values[s]])
        parts.append(evaluate_designs(Y, variables, bands, base=base, chunk_size=KERNEL_ROWS).F)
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
        super().__init__(bands, space, base, name=name)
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
    >>> subjects = lognormal_subjects(20, rng=np.random.default_rng(1))
    >>> from avglove.optimize import OptimizationSettings
    >>> r = robust_comparison("high", subjects, OptimizationSettings(pop_size=10, n_generations=3))
    >>> sorted(r)
    ['dominance', 'nominal', 'robust', 'rows']
    """
    from ..optimize.nsga2 import run_nsga2

    folder = Path(checkpoint_dir) if checkpoint_dir is not None else None
    client = runner_for(client)
    nominal = _nominal_run(folder, range_name, settings, resume)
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
        on_nominal = evaluate_designs(X, result.space.names, range_name).F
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


def _nominal_run(folder: Path | None, range_name: str, settings: Any, resume: bool) -> Any:
    """The nominal optimum of the range: read back from ``folder/nominal`` where ``resume`` finds it, else run
    (checkpointed there) and kept there."""
    from ..optimize.nsga2 import run_fingerprint
    from ..optimize.runs import result_in_folder

    problem = GloveProblem(range_name)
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

    from ..optimize.convergence import ParetoArchive
    from ..optimize.sets import choose_sets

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
