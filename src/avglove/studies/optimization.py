"""Multi-objective glove optimization with pymoo's NSGA-II (thesis Sec. 5.2).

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
"""

from __future__ import annotations

import dataclasses
import os
import time
import zlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem
from pymoo.indicators.hv import HV
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

from .._version import __version__
from ..core.parameters import GEL_GLOVE, Parameters, parameter_kind
from ..errors import AvgloveError, ParameterError
from ..limits import OBJECTIVE_SETS
from ..metrics.designs import evaluate_designs
from ..metrics.objectives import OBJECTIVE_LABELS, OBJECTIVES, VPA_OBJECTIVES, objective_labels
from ..metrics.transmissibility import weighted_transmissibility
from ..metrics.weighting import RANGES, band_centre_hz, band_numbers
from ..parallel.processes import in_processes
from ..results import TabularResult, jsonable
from ..thesis import table_set, thesis_values
from .checkpoint import load_checkpoint, restore_nsga2, save_checkpoint
from .settings import LIMITS, STOP_TOLERANCE_LIMITS, OptimizationSettings

__all__ = [
    "DesignSpace",
    "GloveProblem",
    "OptimizationSettings",
    "OptimizationResult",
    "LIMITS",
    "STOP_TOLERANCE_LIMITS",
    "has_converged",
    "REFERENCE_POINTS",
    "DEFAULT_REFERENCE_POINT",
    "OBJECTIVES",
    "VPA_OBJECTIVES",
    "OBJECTIVE_LABELS",
    "VPAProblem",
    "PROBLEMS",
    "run_many",
    "choose_sets",
    "range_generator",
    "run_nsga2",
    "compare_with_thesis",
]

REFERENCE_POINTS: Mapping[str, tuple[float, float]] = {
    "low": (1.0, 1.0),
    "medium": (1.1, 1.2),
    "high": (0.5, 0.5),
}
"""Hypervolume reference points ``(T_pw, T_fw)`` per named range.

``T = 1`` is a glove that changes nothing; the medium point is wider because
the thesis's medium front reaches ``T_pw = 1.0008`` and ``T_fw = 1.1263``;
the high point bounds the thesis's high front (``T <= 0.37``) with margin.
"""

DEFAULT_REFERENCE_POINT = (2.0, 2.0)
"""Hypervolume reference point of a range that has none in :data:`REFERENCE_POINTS`."""


@dataclass(frozen=True, eq=False)
class DesignSpace:
    """Design variables (parameter symbols) and their bounds.

    Parameters
    ----------
    names : sequence of str
        Parameter symbols to optimize.
    lower, upper : array_like
        Bounds, in the symbols' SI units; ``lower < upper``.
    extra : mapping of str to {"positive", "nonnegative"}, optional
        Variables that are not parameter symbols (e.g. an absorber's mass
        ratio), with the sign their lower bound must have.

    Raises
    ------
    ParameterError
        For an unknown or repeated name, reversed or equal bounds, or a bound
        outside the parameter's physical range.

    Examples
    --------
    >>> space = DesignSpace.thesis()
    >>> space.names[:3], float(space.upper[0])
    (('m_g3', 'k_4', 'k_5'), 0.1302)
    """

    names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    extra: Mapping[str, str] = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "extra", dict(self.extra))
        names = tuple(self.names)
        lower = np.array(self.lower, dtype=float).reshape(-1)
        upper = np.array(self.upper, dtype=float).reshape(-1)
        if not names:
            raise ParameterError("variables: give at least one design variable")
        if len(lower) != len(names) or len(upper) != len(names):
            raise ParameterError(
                f"variables: {len(names)} names but {len(lower)} lower and {len(upper)} upper bounds"
            )
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise ParameterError(f"variables: {', '.join(repeated)} given twice")
        for name, lo, hi in zip(names, lower.tolist(), upper.tolist()):
            if name not in self.extra:
                parameter_kind(name)  # rejects unknown names
            if not (np.isfinite(lo) and np.isfinite(hi)):
                raise ParameterError(f"variable {name}: bounds [{lo!r}, {hi!r}] must be finite")
            if lo >= hi:
                raise ParameterError(f"variable {name}: lower bound {lo!r} is not below upper bound {hi!r}")
            if name in self.extra:
                if lo < 0 or (self.extra[name] == "positive" and lo <= 0):
                    rule = "> 0" if self.extra[name] == "positive" else ">= 0"
                    raise ParameterError(f"variable {name}: lower bound {lo!r} must be {rule}")
            else:
                GEL_GLOVE.replace(**{name: lo})  # bounds must be physical
        lower.setflags(write=False)
        upper.setflags(write=False)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "lower", lower)
        object.__setattr__(self, "upper", upper)

    @classmethod
    def thesis(cls) -> DesignSpace:
        """The nine variables and bounds of Sec. 5.2."""
        opt = thesis_values()["optimization"]
        return cls(tuple(opt["variables"]), opt["lower"], opt["upper"])

    @classmethod
    def from_bounds(cls, bounds: Mapping[str, Any]) -> DesignSpace:
        """Build from ``{name: (lower, upper)}``."""
        names, lower, upper = [], [], []
        for name, pair in bounds.items():
            try:
                lo, hi = (float(v) for v in pair)
            except (TypeError, ValueError):
                raise ParameterError(
                    f"variable {name}: bounds {pair!r} must be two numbers [lower, upper]"
                ) from None
            names.append(name)
            lower.append(lo)
            upper.append(hi)
        return cls(tuple(names), lower, upper)

    def as_dict(self) -> dict[str, list[float]]:
        return {n: [float(lo), float(hi)] for n, lo, hi in zip(self.names, self.lower, self.upper)}

    def designs(self, X: np.ndarray, base: Parameters = GEL_GLOVE) -> Parameters:
        """Return ``base`` with the variables set from the columns of ``X`` (shape (N, k))."""
        X = np.asarray(X, dtype=float)
        return base.replace(**{name: X[..., j] for j, name in enumerate(self.names)})


class GloveProblem(Problem):
    """The vectorized pymoo problem: minimise ``(T_pw, T_fw)`` over a band range.

    A whole population is evaluated at once by :func:`evaluate_designs`
    (designs x bands, structure-aware kernel); the ungloved reference is
    solved once unless a design variable is a hand-arm parameter.

    Parameters
    ----------
    bands : str or (int, int), default "medium"
        A named range (low, medium, high) or first and last band numbers.
    space : DesignSpace, optional
        Variables and bounds; default the nine of Sec. 5.2.
    base : Parameters, optional
        Values of every parameter that is not a variable; default the gel glove.
    name : str, optional
        The range's name; default ``bands`` when it is a name.
    backend : {"auto", "numpy", "numba"}
        The kernel's executor.

    Raises
    ------
    ParameterError
        If the bounds admit a design whose glove leaves the hand loose (the
        lower corner of the bounds is checked: it has the fewest links).

    Examples
    --------
    >>> import numpy as np
    >>> problem = GloveProblem("high")
    >>> F = problem.evaluate(np.vstack([problem.xl, problem.xu]))
    >>> F.shape
    (2, 2)
    """

    objectives: tuple[str, str] = OBJECTIVES
    """The names of the two objectives, in the order of ``F``'s columns."""

    def __init__(
        self,
        bands: Any = "medium",
        space: DesignSpace | None = None,
        base: Parameters = GEL_GLOVE,
        name: str | None = None,
        backend: str = "auto",
    ) -> None:
        self.space = space if space is not None else DesignSpace.thesis()
        self.base = base
        self.bands = band_numbers(bands)
        self._check_lower_corner()
        self.range_name = name or (bands if isinstance(bands, str) else None)
        self.backend = backend
        super().__init__(n_var=len(self.space.names), n_obj=2, xl=self.space.lower, xu=self.space.upper)

    def _check_lower_corner(self) -> None:
        """Refuse bounds that let a design leave the hand loose (every glove link of a path at 0).

        A link carries force where its coefficient is non-zero, and the lower
        corner of the bounds has the fewest non-zero coefficients: where it
        ties the hand to the handle, every design does.
        """
        from ..core.handarm import GLOVED
        from ..errors import ModelError

        corner = {n: float(lo) for n, lo in zip(self.space.names, self.space.lower) if n in self.base.names()}
        try:
            GLOVED.assemble(self.base.replace(**corner))
        except ModelError as error:
            zero = ", ".join(n for n, v in corner.items() if v == 0) or "none"
            raise ParameterError(
                f"variables: the lower bounds (0 for {zero}) allow a glove that does not tie the "
                f"hand to the handle ({error}); raise one of them above 0"
            ) from None

    def evaluate_designs(self, X: np.ndarray) -> np.ndarray:
        """Return ``[T_pw, T_fw]`` for each row of ``X``, shape (N, 2) (:func:`evaluate_designs`)."""
        return evaluate_designs(
            X,
            self.space.names,
            (int(self.bands[0]), int(self.bands[-1])),
            base=self.base,
            backend=self.backend,
        ).F

    def _evaluate(self, X: np.ndarray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
        out["F"] = self.evaluate_designs(X)

    def default_reference_point(self, range_name: str) -> tuple[float, float]:
        """The hypervolume reference point of ``range_name`` for these objectives."""
        return tuple(REFERENCE_POINTS.get(range_name, DEFAULT_REFERENCE_POINT))

    def fingerprint(self) -> dict[str, Any]:
        """Everything about the problem that shapes a front (for checkpoints)."""
        return {
            "problem": type(self).__name__,
            "bands": [int(b) for b in self.bands],
            "variables": self.space.as_dict(),
            "base": {k: jsonable(v) for k, v in self.base.as_dict().items()},
        }


class VPAProblem(GloveProblem):
    """Minimise the VPA-based transmissibility of the palm and of the fingers over a band range.

    Each objective is the power absorbed by the substructure with the glove
    over the power it absorbs without (:mod:`avglove.metrics.power`), both
    summed over the range's bands for a band spectrum (``"flat"``: 1 m/s^2
    rms per band; ``"wh"``: W_h-weighted). The ungloved power is computed once.

    Parameters
    ----------
    bands : str or (int, int), default "medium"
        The range.
    space : DesignSpace, optional
        The variables (default the nine of Sec. 5.2).
    base : Parameters
        Every parameter that is not a variable.
    spectrum : {"flat", "wh"}
        The band spectrum the powers are summed over.
    name : str, optional
        The range's name in results.
    backend : {"auto", "numpy", "numba"}
        The kernel's executor.

    Examples
    --------
    >>> import numpy as np
    >>> problem = VPAProblem("high")
    >>> F = problem.evaluate(np.vstack([problem.xl, problem.xu]))
    >>> F.shape, problem.objectives
    ((2, 2), ('VPA_palm', 'VPA_fingers'))
    """

    objectives = VPA_OBJECTIVES

    def __init__(
        self,
        bands: Any = "medium",
        space: DesignSpace | None = None,
        base: Parameters = GEL_GLOVE,
        name: str | None = None,
        backend: str = "auto",
        spectrum: str = "flat",
    ) -> None:
        from ..core.handarm import UNGLOVED
        from ..metrics.power import DEFAULT_GROUPS, band_spectrum, damper_power

        super().__init__(bands, space, base, name=name, backend=backend)
        self.spectrum = spectrum
        a = band_spectrum(spectrum, (int(self.bands[0]), int(self.bands[-1])))
        self._weight = 2 * a**2
        self._groups = (DEFAULT_GROUPS["palm"], DEFAULT_GROUPS["fingers"])
        reference = damper_power(base.as_dict(), band_centre_hz(self.bands), UNGLOVED)
        self._ungloved = np.array([np.sum(self._weight * reference.of(g)[0]) for g in self._groups])

    def evaluate_designs(self, X: np.ndarray) -> np.ndarray:
        """``[VPA_palm, VPA_fingers]`` for each row of ``X``, shape (N, 2)."""
        from ..core.handarm import GLOVED
        from ..metrics.power import damper_power

        X = np.atleast_2d(np.asarray(X, dtype=float))
        values = self.base.as_dict()
        values.update({name: X[:, j] for j, name in enumerate(self.space.names)})
        power = damper_power(values, band_centre_hz(self.bands), GLOVED, n_designs=X.shape[0])
        gloved = np.column_stack([power.of(g) @ self._weight for g in self._groups])
        return gloved / self._ungloved

    def default_reference_point(self, range_name: str) -> tuple[float, float]:
        return DEFAULT_REFERENCE_POINT

    def fingerprint(self) -> dict[str, Any]:
        return {**super().fingerprint(), "spectrum": self.spectrum}


PROBLEMS: dict[str, type[GloveProblem]] = dict(zip(OBJECTIVE_SETS, (GloveProblem, VPAProblem), strict=True))
"""The objectives ``optimize --objectives`` offers, by name."""


def has_converged(hypervolumes: np.ndarray, tolerance: float, window: int) -> bool:
    """Whether the last ``window`` generations grew the hypervolume by less than ``tolerance`` of it.

    Parameters
    ----------
    hypervolumes : array_like
        The archive's hypervolume after each generation so far (non-decreasing).
    tolerance : float
        The relative growth below which the run has converged; 0 never converges.
    window : int
        The generations over which the growth is measured.

    Returns
    -------
    bool
        ``True`` when there are more than ``window`` values, the last is positive, and
        ``last - hypervolumes[-1 - window] < tolerance * last``.

    Examples
    --------
    >>> has_converged([1.0, 1.5, 1.99999, 2.0], 1e-4, 2)
    False
    >>> has_converged([1.0, 1.99999, 2.0, 2.0], 1e-4, 2)
    True
    >>> has_converged([0.0, 0.0, 0.0], 1e-4, 1)  # nothing inside the reference point yet
    False
    """
    values = np.asarray(hypervolumes, dtype=float)
    if tolerance <= 0 or values.size <= window:
        return False
    last, before = values[-1], values[-1 - window]
    return bool(last > 0 and last - before < tolerance * last)


def range_generator(seed: int, range_key: str) -> np.random.Generator:
    """The generator of one range: a ``SeedSequence`` of the seed, keyed by the range.

    Parameters
    ----------
    seed : int
        The run's seed.
    range_key : str
        The range's name.

    Returns
    -------
    numpy.random.Generator
        Its own stream.

    Examples
    --------
    >>> a = range_generator(1, "low").random()
    >>> a == range_generator(1, "low").random() != range_generator(1, "high").random()
    True
    """
    key = zlib.crc32(range_key.encode("utf-8"))
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(key,)))


def choose_sets(F: np.ndarray) -> dict[str, int]:
    """Pick Sets 1-3 on a front ``F`` (shape (n, 2)): row indices.

    Set 1 has the least ``T_pw``, Set 3 the least ``T_fw`` (ties broken by the
    other objective), Set 2 is nearest the ideal point after normalising both
    objectives to ``[0, 1]`` over the front.

    Parameters
    ----------
    F : ndarray, shape (n, 2)
        A non-dominated front.

    Returns
    -------
    dict of str to int
        ``{"set1", "set2", "set3"}``: row indices.

    Examples
    --------
    >>> import numpy as np
    >>> choose_sets(np.array([[0.1, 0.9], [0.4, 0.35], [0.5, 0.3], [0.9, 0.1]]))
    {'set1': 0, 'set2': 1, 'set3': 3}
    """
    F = np.asarray(F, dtype=float)
    set1 = int(np.lexsort((F[:, 1], F[:, 0]))[0])
    set3 = int(np.lexsort((F[:, 0], F[:, 1]))[0])
    ideal, nadir = F.min(axis=0), F.max(axis=0)
    span = np.where(nadir > ideal, nadir - ideal, 1.0)
    distance = np.linalg.norm((F - ideal) / span, axis=1)
    set2 = int(np.lexsort((F[:, 0], distance))[0])
    return {"set1": set1, "set2": set2, "set3": set3}


@dataclass(frozen=True, eq=False)
class OptimizationResult(TabularResult):
    """A finished NSGA-II run over one band range.

    Attributes
    ----------
    range_name : str
        The range's name.
    bands : ndarray of int
        The band numbers.
    space : DesignSpace
        Variables and bounds.
    X, F : ndarray, shapes (n, k) and (n, 2)
        The non-dominated designs and their ``(T_pw, T_fw)``, sorted by ``T_pw``.
    sets : dict
        ``{"set1"|"set2"|"set3": row index}`` (see :func:`choose_sets`).
    hypervolume : float
        pymoo's hypervolume of ``F`` from ``reference_point``.
    reference_point : tuple of float
    settings : OptimizationSettings
    n_evaluations : int
    wall_time_s : float
        Seconds spent in the run, summed over resumed parts.
    base : Parameters
        The fixed parameters.
    hypervolume_history : ndarray or None
        With ``track_hypervolume``, the archive's hypervolume after each
        generation (NaN for generations before a resume).
    objectives : (str, str)
        The names of ``F``'s columns (default ``("T_pw", "T_fw")``).
    generations : int or None
        The generations run (the initial population counting as the first); ``None`` where not known.
    stop_reason : str or None
        ``"converged"`` (:func:`has_converged`) or ``"generation limit"``; ``None`` where not known.

    Examples
    --------
    >>> result = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=20, n_generations=5))
    >>> result.range_name, result.F.shape[1], sorted(result.sets)
    ('high', 2, ['set1', 'set2', 'set3'])
    """

    range_name: str
    bands: np.ndarray
    space: DesignSpace
    X: np.ndarray
    F: np.ndarray
    sets: dict[str, int]
    hypervolume: float
    reference_point: tuple[float, float]
    settings: OptimizationSettings
    n_evaluations: int
    wall_time_s: float
    base: Parameters
    hypervolume_history: np.ndarray | None = None
    objectives: tuple[str, str] = OBJECTIVES
    generations: int | None = None
    stop_reason: str | None = None

    @property
    def objective_labels(self) -> tuple[str, ...]:
        """The axis label of each objective (:data:`avglove.metrics.objectives.OBJECTIVE_LABELS`)."""
        return objective_labels(self.objectives)

    def columns(self) -> dict[str, np.ndarray]:
        """``m_g3, ..., c_7`` and the two objectives (``T_pw, T_fw``): one row per front point."""
        out = {name: self.X[:, j] for j, name in enumerate(self.space.names)}
        out.update({name: self.F[:, j] for j, name in enumerate(self.objectives)})
        return out

    def set_parameters(self, name: str) -> dict[str, float]:
        """The variables of Set 1, 2 or 3 as ``{symbol: value}``."""
        row = self.X[self.sets[name]]
        return {n: float(v) for n, v in zip(self.space.names, row)}

    def set_design(self, name: str) -> Parameters:
        """The full parameter set of Set 1, 2 or 3."""
        return self.base.replace(**self.set_parameters(name))

    def summary(self) -> dict[str, Any]:
        """The content of ``summary.json``."""
        sets = {
            name: {
                "parameters": self.set_parameters(name),
                self.objectives[0]: float(self.F[i, 0]),
                self.objectives[1]: float(self.F[i, 1]),
            }
            for name, i in self.sets.items()
        }
        if (
            self.objectives != OBJECTIVES and not self.space.extra
        ):  # what the default objectives say of these sets
            X = np.array([self.X[i] for i in self.sets.values()])
            weighted = evaluate_designs(
                X, self.space.names, (int(self.bands[0]), int(self.bands[-1])), base=self.base
            ).F
            for k, name in enumerate(self.sets):
                sets[name].update({"T_pw": float(weighted[k, 0]), "T_fw": float(weighted[k, 1])})
        out: dict[str, Any] = {
            "range": self.range_name,
            "bands": [int(b) for b in self.bands],
            "sets": sets,
            "objectives": list(self.objectives),
            "set2_rule": f"nearest the ideal point after normalising {' and '.join(self.objectives)} to [0, 1] "
            "over the front",
            "hypervolume": self.hypervolume,
            "reference_point": list(self.reference_point),
            "n_front": int(len(self.F)),
            "seed": int(self.settings.seed),
            "settings": {
                **self.settings.as_dict(),
                "algorithm": "pymoo NSGA2",
                "variables": self.space.as_dict(),
            },
            "n_evaluations": int(self.n_evaluations),
            "stopped": {
                "reason": self.stop_reason,
                "generation": self.generations,
                "rule": self.settings.stop_rule,
            },
            "wall_time_s": self.wall_time_s,
            "avglove_version": __version__,
        }
        if self.range_name in RANGES and self.objectives == OBJECTIVES:
            out["thesis_sets"] = compare_with_thesis(self)
        return out


def compare_with_thesis(result: OptimizationResult) -> dict[str, Any]:
    """Compare a front with the thesis's Sets 1-3 of its range (Tables 5.1-5.3).

    Each set's objectives are evaluated by avglove at the set's tabulated
    parameters (the tabulated objectives carry the rounding of the printed
    parameters). ``excess`` is, over the front, the least of the larger
    relative excess ``max((F - F_set) / F_set)``: a front point no worse than
    the set by more than 0.1% in both objectives has ``excess <= 0.001``.

    Parameters
    ----------
    result : OptimizationResult
        A front of one of the thesis's ranges.

    Returns
    -------
    dict
        Per set: its ``parameters``, the ``tabulated`` and the ``avglove`` objectives, ``excess``, the
        ``best_front_point`` that gives it, and ``within_0.1%``.

    Examples
    --------
    >>> result = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=20, n_generations=5))
    >>> entry = compare_with_thesis(result)["set1"]
    >>> sorted(entry)
    ['avglove', 'best_front_point', 'excess', 'parameters', 'tabulated', 'within_0.1%']
    """
    out: dict[str, Any] = {}
    for name in ("set1", "set2", "set3"):
        params, tabulated = table_set(result.range_name, name)
        design = result.base.replace(**params)
        w = weighted_transmissibility(design, result.range_name)
        evaluated = np.array([w.T_pw, w.T_fw])
        excess = np.max((result.F - evaluated) / evaluated, axis=1)
        best = int(np.argmin(excess))
        out[name] = {
            "parameters": params,
            "tabulated": tabulated,
            "avglove": {"T_pw": float(evaluated[0]), "T_fw": float(evaluated[1])},
            "best_front_point": {"T_pw": float(result.F[best, 0]), "T_fw": float(result.F[best, 1])},
            "excess": float(excess[best]),
            "within_0.1%": bool(excess[best] <= 1e-3),
        }
    return out


class ParetoArchive:
    """The non-dominated designs among all evaluated so far (pymoo's non-dominated sorting).

    NSGA-II's population keeps at most ``pop_size`` points of the front; the
    archive keeps every non-dominated design it has seen, so the front
    reported is denser and never loses a point to crowding truncation.
    Rows are kept sorted by ``T_pw``, then ``T_fw``; exact duplicates are dropped.
    """

    def __init__(self, n_var: int) -> None:
        self.X = np.empty((0, n_var))
        self.F = np.empty((0, 2))

    def add(self, X: np.ndarray, F: np.ndarray) -> None:
        """Merge designs ``X`` (n, k) with objectives ``F`` (n, 2) into the archive."""
        X = np.concatenate([self.X, np.asarray(X, dtype=float)])
        F = np.concatenate([self.F, np.asarray(F, dtype=float)])
        front = NonDominatedSorting().do(F, only_non_dominated_front=True)
        X, F = X[front], F[front]
        _, unique = np.unique(np.hstack([F, X]), axis=0, return_index=True)
        X, F = X[unique], F[unique]
        order = np.lexsort((F[:, 1], F[:, 0]))
        self.X, self.F = X[order], F[order]


def run_fingerprint(problem: GloveProblem, settings: OptimizationSettings, range_name: str) -> dict[str, Any]:
    """What a checkpoint must match to be resumed: everything that shapes the front."""
    return {
        "range": range_name,
        **problem.fingerprint(),
        "pop_size": int(settings.pop_size),
        "n_generations": int(settings.n_generations),
        "seed": int(settings.seed),
        "stop_tolerance": float(settings.stop_tolerance),
        "stop_window": int(settings.stop_window),
        "avglove_version": __version__,
    }


def run_nsga2(
    problem: GloveProblem,
    settings: OptimizationSettings = OptimizationSettings(),
    *,
    range_name: str | None = None,
    reference_point: tuple[float, float] | None = None,
    checkpoint: str | os.PathLike[str] | None = None,
    resume: bool = False,
    on_generation: Callable[[int, int], None] | None = None,
    track_hypervolume: bool = False,
) -> OptimizationResult:
    """Run NSGA-II on a :class:`GloveProblem` and return the front.

    Parameters
    ----------
    problem : GloveProblem
    settings : OptimizationSettings
    range_name : str, optional
        Names the range (for the generator and the reference point); default
        the problem's range name, else ``"bands_<first>_<last>"``.
    reference_point : (float, float), optional
        Hypervolume reference; default :data:`REFERENCE_POINTS` for the range,
        else :data:`DEFAULT_REFERENCE_POINT`.
    checkpoint : path, optional
        Where to write the state every ``settings.checkpoint_every``
        generations (atomically), as data (:mod:`avglove.studies.checkpoint`:
        ``.npz``, no pickle). Deleted when the run completes.
    resume : bool
        Continue from ``checkpoint`` if it exists (it must match the settings).
    on_generation : callable, optional
        Called as ``on_generation(generation, n_generations)`` after each one.
    track_hypervolume : bool
        Return the archive's hypervolume after every generation (convergence
        evidence; :attr:`OptimizationResult.hypervolume_history`, NaN after a convergence stop).

    Notes
    -----
    The run stops at ``settings.n_generations`` or, before, when :func:`has_converged` says so of the
    archive's hypervolume after each generation (from ``reference_point``).

    Returns
    -------
    OptimizationResult

    Examples
    --------
    >>> result = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=20, n_generations=5))
    >>> result.F.shape[1], result.n_evaluations
    (2, 100)
    """
    name = range_name or problem.range_name or f"bands_{problem.bands[0]}_{problem.bands[-1]}"
    fingerprint = run_fingerprint(problem, settings, name)
    path = Path(checkpoint) if checkpoint is not None else None
    algorithm = NSGA2(pop_size=settings.pop_size, seed=range_generator(settings.seed, name))
    algorithm.setup(problem, termination=("n_gen", settings.n_generations), verbose=False)
    archive = ParetoArchive(problem.n_var)
    spent, progress = 0.0, []  # seconds so far; the archive's hypervolume after each generation
    if resume and path is not None:
        spent, progress = _resume(path, algorithm, archive, problem, settings, fingerprint)
    if reference_point is None:
        reference_point = problem.default_reference_point(name)
    reference = tuple(float(r) for r in reference_point)
    indicator = HV(ref_point=np.asarray(reference, dtype=float))
    start = time.perf_counter()
    stop_reason = "generation limit"
    while algorithm.has_next():
        algorithm.next()
        archive.add(algorithm.off.get("X"), algorithm.off.get("F"))
        generation = int(algorithm.n_gen) - 1  # pymoo's n_gen counts the generation to come
        progress.append(float(indicator(archive.F)) if archive.F.size else 0.0)
        done = has_converged(progress, settings.stop_tolerance, settings.stop_window)
        if done:
            stop_reason = "converged"
        elif path is not None and generation % settings.checkpoint_every == 0 and algorithm.has_next():
            save_checkpoint(
                path, algorithm, archive, fingerprint, spent + time.perf_counter() - start, np.array(progress)
            )
        if on_generation is not None:
            on_generation(generation, settings.n_generations)
        if done:
            break
    wall = spent + time.perf_counter() - start
    history = None
    if track_hypervolume:
        history = np.full(settings.n_generations, np.nan)
        history[: len(progress)] = progress

    X, F = archive.X, archive.F
    result = OptimizationResult(
        range_name=name,
        bands=problem.bands,
        space=problem.space,
        X=X,
        F=F,
        sets=choose_sets(F),
        hypervolume=float(indicator(F)),
        reference_point=reference,
        settings=settings,
        n_evaluations=int(algorithm.evaluator.n_eval),
        wall_time_s=wall,
        base=problem.base,
        hypervolume_history=history,
        objectives=tuple(problem.objectives),
        generations=len(progress),
        stop_reason=stop_reason,
    )
    if path is not None:
        path.unlink(missing_ok=True)
    return result


def _resume(
    path: Path,
    algorithm: Any,
    archive: ParetoArchive,
    problem: GloveProblem,
    settings: OptimizationSettings,
    fingerprint: dict[str, Any],
) -> tuple[float, list[float]]:
    """Put ``algorithm`` and ``archive`` in the state of the checkpoint at ``path``, where there is one.

    Returns the seconds spent so far and the archive's hypervolume after each generation done."""
    if path.with_suffix(".pkl").exists():
        raise AvgloveError(
            f"checkpoint {str(path.with_suffix('.pkl'))!r} is a pickle of an older avglove and is "
            "not read (unpickling can run code); rerun without --resume, or with --overwrite"
        )
    restored = load_checkpoint(
        path,
        fingerprint,
        n_var=problem.n_var,
        pop_size=settings.pop_size,
        lower=problem.xl,
        upper=problem.xu,
        n_generations=settings.n_generations,
    )
    if restored is None:
        return 0.0, []
    restore_nsga2(algorithm, restored)
    archive.X, archive.F = restored.arrays["archive_X"], restored.arrays["archive_F"]
    return restored.wall_time_s, [float(v) for v in restored.arrays["hypervolume"]]


def _run_job(
    objectives: str, range_name: str, settings: OptimizationSettings, track: bool
) -> OptimizationResult:
    return run_nsga2(PROBLEMS[objectives](range_name), settings, track_hypervolume=track)


def run_many(
    jobs: list[tuple[str, str, OptimizationSettings, bool]], *, processes: int | None = None
) -> list[OptimizationResult]:
    """Independent NSGA-II runs ``(objectives, range_name, settings, track_hypervolume)``, on several cores.

    Each run is seeded by its own settings, so the results are those of
    :func:`run_nsga2` run one after the other (tested), in the order of
    ``jobs``. ``processes`` (default: the cores, at most one per job) worker
    processes are started fresh (``spawn``), each with one numba thread
    (:func:`~avglove.parallel.processes.in_processes`); ``processes=1`` runs here.

    Parameters
    ----------
    jobs : list of (str, str, OptimizationSettings, bool)
        Per run: a key of :data:`PROBLEMS`, a range name, the settings, whether to track the hypervolume.
    processes : int, optional
        Worker processes.

    Returns
    -------
    list of OptimizationResult
        In the order of ``jobs``.

    Examples
    --------
    >>> small = OptimizationSettings(pop_size=10, n_generations=3)
    >>> [r.range_name for r in run_many([("weighted", "high", small, False), ("vpa", "low", small, False)],
    ...                                 processes=1)]
    ['high', 'low']
    """
    for objectives, range_name, _, _ in jobs:
        if objectives not in PROBLEMS:
            raise AvgloveError(f"objectives = {objectives!r} is not allowed; allowed: {', '.join(PROBLEMS)}")
        band_numbers(range_name)
    return in_processes(_run_job, jobs, processes)
