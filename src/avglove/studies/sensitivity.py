"""Global sensitivity of ``T_pw`` and ``T_fw``: Sobol indices over the design space, with SALib.

The thesis varies one parameter at a time around the gel glove (Figs. 4.2-4.7);
this module asks, over the whole design space of Sec. 5.2, how much of the
variance of each objective each parameter explains alone (first order,
``S1``) and with all its interactions (total, ``ST``).

- **Inputs.** ``m_g3`` uniform within its bounds; stiffness and damping
  log-uniform within theirs (:class:`~avglove.optimize.space.DesignSpace`).
  With ``include_hand`` the hand-arm parameters join, each lognormal with
  median its nominal value and the robust study's coefficient of variation
  (:func:`~avglove.studies.robust.lognormal_subjects`; a distribution, not bounds).
- **Sampling and analysis.** SALib's Sobol sequence (Saltelli's scheme,
  scrambled, seeded) on the unit hypercube, mapped to each input by its
  inverse distribution function; ``SALib.analyze.sobol.analyze`` with
  bootstrap confidence intervals (95%). The indices of a monotone map of one
  input are those of the input, so the unit-cube design carries over.
- **Convergence.** The base sample ``N`` (a power of 2) is doubled until
  every ``ST_conf`` is below ``tolerance`` or ``max_samples`` is reached; the
  ``N`` reached is reported. A round computes only what decides the next:
  the total order's intervals (SALib's estimator and bootstrap draws, to the
  last bit); a doubled design begins with the previous one (the Sobol
  sequence's prefix), so only its new ``N (k + 2)`` runs are evaluated. First
  and total order with their intervals come from SALib's analysis once, at the
  ``N`` reached; the second-order indices from one more design of base
  ``min(N, SECOND_ORDER_SAMPLES)`` (``N (2k + 2)`` runs).
- **Glove and subject.** With the hand, a second analysis of the two groups
  (glove, hand) says how much of the variance is the glove's and how much
  the subject's.

Every random step takes the seed (a ``numpy.random.Generator`` is derived
from it), so the same seed gives the same indices.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.parameters import GEL_GLOVE, HAND_ARM_NAMES, Parameters
from ..errors import AvgloveError
from ..limits import DEFAULT_SAMPLES, DEFAULT_TOLERANCE, MAX_SAMPLES
from ..metrics.designs import evaluate_designs
from ..metrics.objectives import OBJECTIVES
from ..metrics.weighting import RANGES
from ..optimize.space import DesignSpace

__all__ = [
    "Variable",
    "design_variables",
    "hand_variables",
    "SobolResult",
    "sobol_indices",
    "glove_sensitivity",
    "SobolCheckpoint",
    "CHECKPOINT",
    "DEFAULT_SAMPLES",
    "DEFAULT_TOLERANCE",
    "MAX_SAMPLES",
    "CONFIDENCE",
]

SECOND_ORDER_SAMPLES = 4096
"""The base sample of the second-order analysis, after the doubling (at most the N reached)."""
RESAMPLES = 100
"""Bootstrap resamples of each confidence interval (95%)."""
CONFIDENCE = 0.95
"""Confidence level of the bootstrap intervals (SALib's ``conf_level``)."""
_EDGE = 1e-12


@dataclass(frozen=True)
class Variable:
    """One input: its name and distribution (``"uniform"``, ``"loguniform"`` within bounds, or ``"lognormal"``).

    For ``"lognormal"``, ``low`` is the median and ``high`` the coefficient of variation.

    Attributes
    ----------
    name : str
        The parameter.
    distribution : {"uniform", "loguniform", "lognormal"}
        Its distribution.
    low, high : float
        Its bounds (or, lognormal, its median and coefficient of variation).

    Examples
    --------
    >>> Variable("k_6", "loguniform", 1e5, 1e6).name
    'k_6'
    """

    name: str
    distribution: str
    low: float
    high: float

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Map unit-interval values ``u`` to the variable by its inverse distribution function."""
        from scipy.special import ndtri

        u = np.clip(u, _EDGE, 1 - _EDGE)
        if self.distribution == "uniform":
            return self.low + u * (self.high - self.low)
        if self.distribution == "loguniform":
            return np.exp(np.log(self.low) + u * (np.log(self.high) - np.log(self.low)))
        if self.distribution == "lognormal":
            return self.low * np.exp(np.sqrt(np.log1p(self.high**2)) * ndtri(u))
        raise AvgloveError(
            f"distribution = {self.distribution!r} is not allowed; allowed: uniform, loguniform, lognormal"
        )


def design_variables(names: Sequence[str] | None = None, space: DesignSpace | None = None) -> list[Variable]:
    """The glove variables of Sec. 5.2 (or those of ``names``): masses uniform, the rest log-uniform.

    Parameters
    ----------
    names : sequence of str, optional
        A subset of the design variables.
    space : DesignSpace, optional
        The variables and bounds (default Sec. 5.2's).

    Returns
    -------
    list of Variable
        One per variable.

    Examples
    --------
    >>> [(v.name, v.distribution) for v in design_variables(["m_g3", "k_6"])]
    [('m_g3', 'uniform'), ('k_6', 'loguniform')]
    """
    space = space if space is not None else DesignSpace.thesis()
    chosen = list(space.names) if names is None else list(names)
    unknown = [n for n in chosen if n not in space.names]
    if unknown or not chosen or len(set(chosen)) != len(chosen):
        raise AvgloveError(
            f"--variables {' '.join(chosen)!r} is not allowed: distinct names among {', '.join(space.names)}"
        )
    out = []
    for name in chosen:
        j = space.names.index(name)
        kind = "uniform" if name.startswith("m_") else "loguniform"
        out.append(Variable(name, kind, float(space.lower[j]), float(space.upper[j])))
    return out


def hand_variables(
    base: Mapping[str, Any] = GEL_GLOVE, cv: float = 0.2, names: Sequence[str] = HAND_ARM_NAMES
) -> list[Variable]:
    """The hand-arm parameters, lognormal with median ``base`` and coefficient of variation ``cv``.

    Parameters
    ----------
    base : Parameters or mapping
        The medians.
    cv : float, default 0.2
        The coefficient of variation.
    names : sequence of str
        The parameters (default the thesis's hand's; another hand's :attr:`~avglove.core.hands.Hand.symbols`).

    Returns
    -------
    list of Variable
        One lognormal variable per hand-arm parameter.

    Examples
    --------
    >>> v = hand_variables()[0]
    >>> v.distribution, v.high
    ('lognormal', 0.2)
    """
    return [Variable(name, "lognormal", float(base[name]), float(cv)) for name in names]


@dataclass(frozen=True, eq=False)
class SobolResult:
    """Sobol indices of several outputs over the same inputs.

    Attributes
    ----------
    names : tuple of str
        The inputs.
    indices : dict
        Per output: ``S1``, ``ST``, ``S1_conf``, ``ST_conf`` (arrays over
        ``names``) and ``S2``, ``S2_conf`` (k x k, upper triangle).
    samples : int
        The base sample N reached.
    converged : bool
        Whether every ``ST_conf`` is below the tolerance.
    history : list of (int, float)
        ``(N, largest ST_conf)`` after each doubling.
    groups : dict or None
        Per output, ``{"S1": {group: v}, "ST": {...}, "S1_conf": ..., "ST_conf": ...}``.

    Examples
    --------
    >>> v = [Variable("x1", "uniform", 0, 1), Variable("x2", "uniform", 0, 1)]
    >>> r = sobol_indices(lambda X: (X[:, 0] + 2 * X[:, 1])[:, None], v, rng=np.random.default_rng(1),
    ...                   outputs=["y"], samples=256, tolerance=0.5)
    >>> r.names, r.samples, r.converged
    (('x1', 'x2'), 256, True)
    """

    names: tuple[str, ...]
    indices: dict[str, dict[str, np.ndarray]]
    samples: int
    converged: bool
    history: list[tuple[int, float]]
    groups: dict[str, dict[str, dict[str, float]]] | None = None

    def top_pairs(self, output: str, n: int = 5) -> list[dict[str, Any]]:
        """The ``n`` largest second-order indices of ``output``, with their intervals."""
        S2, conf = self.indices[output]["S2"], self.indices[output]["S2_conf"]
        k = len(self.names)
        pairs = [(i, j) for i in range(k) for j in range(i + 1, k)]
        pairs.sort(key=lambda p: -np.nan_to_num(S2[p], nan=-np.inf))
        return [
            {"pair": [self.names[i], self.names[j]], "S2": float(S2[i, j]), "S2_conf": float(conf[i, j])}
            for i, j in pairs[:n]
        ]

    def to_state(self) -> dict[str, Any]:
        """Every number of the result as JSON-able data (NaN kept), for :meth:`from_state`."""
        return {
            "names": list(self.names),
            "indices": {
                o: {k: np.asarray(v).tolist() for k, v in d.items()} for o, d in self.indices.items()
            },
            "samples": self.samples,
            "converged": self.converged,
            "history": [list(h) for h in self.history],
            "groups": self.groups,
        }

    @classmethod
    def from_state(cls, state: Mapping[str, Any]) -> SobolResult:
        """The result :meth:`to_state` gave, with the same numbers.

        Examples
        --------
        >>> v = [Variable("x1", "uniform", 0, 1), Variable("x2", "uniform", 0, 1)]
        >>> r = sobol_indices(lambda X: (X[:, 0] + X[:, 1])[:, None], v, rng=np.random.default_rng(1),
        ...                   outputs=["y"], samples=256, tolerance=0.5)
        >>> SobolResult.from_state(r.to_state()).to_dict() == r.to_dict()
        True
        """
        return cls(
            names=tuple(state["names"]),
            indices={
                o: {k: np.array(v, dtype=float) for k, v in d.items()} for o, d in state["indices"].items()
            },
            samples=int(state["samples"]),
            converged=bool(state["converged"]),
            history=[(int(a), float(b)) for a, b in state["history"]],
            groups=state["groups"],
        )

    def to_dict(self) -> dict[str, Any]:
        """``{output: {"S1": {NAME: v}, "ST": ..., "S1_conf": ..., "ST_conf": ..., "S2": [...]}, ...}``."""
        out: dict[str, Any] = {}
        for output, values in self.indices.items():
            out[output] = {
                key: {n: float(v) for n, v in zip(self.names, values[key])}
                for key in ("S1", "ST", "S1_conf", "ST_conf")
            }
            out[output]["S2"] = self.top_pairs(output)
            if self.groups is not None:
                out[output]["groups"] = self.groups[output]
        out["samples"] = self.samples
        out["converged"] = self.converged
        out["history"] = [{"samples": n, "largest_ST_conf": c} for n, c in self.history]
        return out


def _analyse(problem: dict[str, Any], Y: np.ndarray, seed: int, second: bool) -> dict[str, Any]:
    from SALib.analyze import sobol

    return sobol.analyze(
        problem, Y, calc_second_order=second, num_resamples=RESAMPLES, conf_level=CONFIDENCE, seed=seed
    )


def sobol_indices(
    evaluate: Callable[[np.ndarray], np.ndarray],
    variables: Sequence[Variable],
    *,
    rng: np.random.Generator,
    outputs: Sequence[str] = OBJECTIVES,
    samples: int = DEFAULT_SAMPLES,
    tolerance: float = DEFAULT_TOLERANCE,
    max_samples: int = MAX_SAMPLES,
    groups: Mapping[str, Sequence[str]] | None = None,
    on_round: Callable[[int, float], None] | None = None,
    state: Mapping[str, Any] | None = None,
    on_state: Callable[[dict[str, Any]], None] | None = None,
) -> SobolResult:
    """Sobol indices of ``evaluate``'s outputs, N doubled until every ``ST_conf`` < ``tolerance``.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(X)`` for X (n, k) in the variables' units returns (n, len(outputs)).
    variables : sequence of Variable
    rng : numpy.random.Generator
        Seeds the Sobol sequence's scrambling and the bootstrap of each round.
    samples : int
        The first base sample N (a power of 2).
    groups : mapping, optional
        Also the indices of these groups of variables (``{name: [variable, ...]}``).
    on_round : callable, optional
        ``on_round(N, largest ST_conf)`` after each round (progress).
    state : mapping, optional
        Where an interrupted call stopped, as ``on_state`` gave it: the doubling continues from there, with
        the same numbers as a call that was never interrupted.
    on_state : callable, optional
        ``on_state(state)`` after each round that the doubling goes on from (a checkpoint, JSON-able).
    outputs : sequence of str
        The names of ``evaluate``'s outputs.
    tolerance : float
        Doubling N stops once every ``ST_conf`` is below it.
    max_samples : int
        The largest N.

    Returns
    -------
    SobolResult
        S1, ST (and S2) with their intervals, per output.

    Examples
    --------
    An additive model ``y = x1 + 2 x2`` of uniform inputs: ``S1 = ST = (0.2, 0.8)``.

    >>> v = [Variable("x1", "uniform", 0, 1), Variable("x2", "uniform", 0, 1)]
    >>> r = sobol_indices(lambda X: (X[:, 0] + 2 * X[:, 1])[:, None], v, rng=np.random.default_rng(1),
    ...                   outputs=["y"], samples=1024, tolerance=0.05)
    >>> np.round(r.indices["y"]["ST"], 2).tolist()
    [0.2, 0.8]
    """

    if not isinstance(rng, np.random.Generator):
        raise AvgloveError(f"rng = {rng!r} is not a numpy.random.Generator")
    n = int(samples)
    if n < 2 or n & (n - 1) or n > max_samples:
        raise AvgloveError(f"samples = {samples!r} is not allowed: a power of 2 from 2 to {max_samples}")
    names = [v.name for v in variables]
    problem = {"num_vars": len(names), "names": names, "bounds": [[0.0, 1.0]] * len(names)}
    scramble_seed = int(rng.integers(2**31))
    history: list[tuple[int, float]] = []
    if state is not None:
        rng.bit_generator.state = state["rng"]
        n, scramble_seed = int(state["n"]), int(state["scramble_seed"])
        history = [(int(a), float(b)) for a, b in state["history"]]
    Y = None
    while True:  # total order decides the next round: N (k + 2) runs, the previous round's reused
        seed = int(rng.integers(2**31))
        Y = _outputs(evaluate, variables, problem, outputs, n, scramble_seed, False, Y)
        worst = float(max(np.max(_total_order(problem, Y[:, k], seed)) for k in range(len(outputs))))
        history.append((n, worst))
        if on_round is not None:
            on_round(n, worst)
        if worst < tolerance or 2 * n > max_samples:
            break
        n *= 2
        if on_state is not None:
            on_state(
                {"n": n, "scramble_seed": scramble_seed, "history": history, "rng": rng.bit_generator.state}
            )
    indices = _indices(problem, outputs, Y, seed, False)  # first order too, once, at the N reached
    bootstrap = int(rng.integers(2**31))
    second = _round(
        evaluate, variables, problem, outputs, min(n, SECOND_ORDER_SAMPLES), scramble_seed, bootstrap, True
    )
    for output in outputs:
        indices[output].update({key: second[output][key] for key in ("S2", "S2_conf")})
    grouped = None
    if groups is not None:
        grouped = _group_indices(evaluate, variables, groups, outputs, n, scramble_seed, bootstrap)
    return SobolResult(tuple(names), indices, n, worst < tolerance, history, grouped)


def _outputs(
    evaluate: Callable[[np.ndarray], np.ndarray],
    variables: Sequence[Variable],
    problem: dict[str, Any],
    outputs: Sequence[str],
    n: int,
    scramble_seed: int,
    second: bool,
    known: np.ndarray | None = None,
) -> np.ndarray:
    """The outputs (rows, outputs) on the Saltelli design of base ``n``.

    ``known`` holds them on the design of a smaller base with the same seed: that design is the first rows
    of this one (the Sobol sequence's prefix), so only the new rows are evaluated."""
    if second or "groups" in problem:
        from SALib.sample import sobol as sobol_sample

        unit = sobol_sample.sample(problem, n, calc_second_order=second, scramble=True, seed=scramble_seed)
    else:
        unit = _saltelli(problem["num_vars"], n, scramble_seed)
    done = 0 if known is None else len(known)
    X = np.column_stack([v.from_unit(unit[done:, j]) for j, v in enumerate(variables)])
    Y = np.asarray(evaluate(X), dtype=float).reshape(len(X), len(outputs))
    if not np.all(np.isfinite(Y)):
        raise AvgloveError("the model gave a non-finite output for a sampled point")
    return Y if known is None else np.concatenate([known, Y])


def _saltelli(d: int, n: int, seed: int) -> np.ndarray:
    """SALib's first-order Saltelli design on the unit cube (``sobol.sample`` with ``calc_second_order=False``,
    ``scramble=True``), the same numbers, built with whole-array copies instead of its loop over rows.

    Per base point: the row of ``A``, then ``A`` with column ``j`` from ``B`` for each ``j``, then ``B``."""
    from scipy.stats import qmc

    base = qmc.Sobol(d=2 * d, scramble=True, seed=seed).random(n)
    A, B = base[:, :d], base[:, d:]
    rows = np.repeat(A[:, None, :], d + 2, axis=1)
    own = np.arange(d)
    rows[:, own + 1, own] = B
    rows[:, d + 1] = B
    return rows.reshape(-1, d) * 1.0 + 0.0  # SALib's scaling to the bounds [0, 1]


def _first_and_total(
    problem: dict[str, Any], y: np.ndarray, seed: int, first: bool
) -> dict[str, np.ndarray] | None:
    """``ST``, ``ST_conf`` (and with ``first`` ``S1``, ``S1_conf``) of one output of a first-order design, as
    :func:`SALib.analyze.sobol.analyze` computes them: its normalisation, its bootstrap draws from ``seed``
    and its estimators, to the last bit. SALib resamples and stacks the same arrays again for each variable;
    here that is done once. None where SALib's own handling applies: an output that does not vary, or seed 0
    (for which SALib draws from numpy's global generator)."""
    from SALib.analyze.sobol import separate_output_values
    from scipy.stats import norm

    d = problem["num_vars"]
    n = y.size // (d + 2)
    if not seed or y.std() == 0:  # SALib draws from the global generator, or normalises a constant
        return None
    y = (y - y.mean()) / y.std()
    A, B, AB, _ = separate_output_values(y, d, n, False)
    r = np.random.default_rng(seed).integers(n, size=(n, RESAMPLES))
    Ar, Br = A[r], B[r]
    eps = np.finfo(float).eps
    stacked, resampled = np.r_[A, B], np.r_[Ar, Br]
    if np.ptp(stacked) <= eps or np.ptp(resampled) <= eps:
        return None
    Z = norm.ppf(0.5 + CONFIDENCE / 2)
    variance, variances = np.var(stacked, axis=0), np.var(resampled, axis=0)

    def ratio(numerator: np.ndarray, of: np.ndarray) -> np.ndarray:
        return np.divide(numerator, of, out=np.zeros_like(of, dtype=np.float64), where=of > eps)

    out: dict[str, list[Any]] = {"ST": [], "ST_conf": []} | ({"S1": [], "S1_conf": []} if first else {})
    for j in range(d):
        ABj, ABr = AB[:, j], AB[r, j]
        out["ST"].append(ratio(0.5 * np.mean((A - ABj) ** 2, axis=0), variance))
        out["ST_conf"].append(Z * ratio(0.5 * np.mean((Ar - ABr) ** 2, axis=0), variances).std(ddof=1))
        if first:
            out["S1"].append(ratio(np.mean(B * (ABj - A), axis=0), variance))
            out["S1_conf"].append(Z * ratio(np.mean(Br * (ABr - Ar), axis=0), variances).std(ddof=1))
    return {key: np.array(values, dtype=float) for key, values in out.items()}


def _total_order(problem: dict[str, Any], y: np.ndarray, seed: int) -> np.ndarray:
    """``ST_conf`` of one output: what decides the next round (SALib's, to the last bit)."""
    found = _first_and_total(problem, y, seed, first=False)
    return found["ST_conf"] if found is not None else np.asarray(_analyse(problem, y, seed, False)["ST_conf"])


def _indices(
    problem: dict[str, Any], outputs: Sequence[str], Y: np.ndarray, bootstrap: int, second: bool
) -> dict[str, Any]:
    """SALib's analysis of every output: first and total order (and second) with their intervals."""
    keys = ("S1", "ST", "S1_conf", "ST_conf") + (("S2", "S2_conf") if second else ())
    out = {}
    for k, output in enumerate(outputs):
        a = None if second or "groups" in problem else _first_and_total(problem, Y[:, k], bootstrap, True)
        a = a if a is not None else _analyse(problem, Y[:, k], bootstrap, second)
        out[output] = {key: np.asarray(a[key], dtype=float) for key in keys}
    return out


def _round(
    evaluate: Callable[[np.ndarray], np.ndarray],
    variables: Sequence[Variable],
    problem: dict[str, Any],
    outputs: Sequence[str],
    n: int,
    scramble_seed: int,
    bootstrap: int,
    second: bool,
) -> dict[str, Any]:
    """One Saltelli design of base size ``n``, evaluated and analysed for every output."""
    Y = _outputs(evaluate, variables, problem, outputs, n, scramble_seed, second)
    return _indices(problem, outputs, Y, bootstrap, second)


def _group_indices(
    evaluate: Callable[[np.ndarray], np.ndarray],
    variables: Sequence[Variable],
    groups: Mapping[str, Sequence[str]],
    outputs: Sequence[str],
    n: int,
    scramble_seed: int,
    bootstrap: int,
) -> dict[str, dict[str, dict[str, float]]]:
    """First-order (closed) and total indices of groups of variables, from SALib's grouped design."""
    names = [v.name for v in variables]
    membership = {name: group for group, members in groups.items() for name in members}
    missing = [name for name in names if name not in membership]
    if missing:
        raise AvgloveError(f"groups leave out {missing}")
    problem = {
        "num_vars": len(names),
        "names": names,
        "bounds": [[0.0, 1.0]] * len(names),
        "groups": [membership[name] for name in names],
    }
    labels = list(dict.fromkeys(problem["groups"]))
    indices = _round(evaluate, variables, problem, outputs, n, scramble_seed, bootstrap, False)
    return {
        output: {key: {g: float(v) for g, v in zip(labels, values[key])} for key in values}
        for output, values in indices.items()
    }


def glove_sensitivity(
    range_name: str,
    *,
    rng: np.random.Generator,
    variables: Sequence[str] | None = None,
    include_hand: bool = False,
    cv: float = 0.2,
    base: Parameters = GEL_GLOVE,
    samples: int = DEFAULT_SAMPLES,
    tolerance: float = DEFAULT_TOLERANCE,
    max_samples: int = MAX_SAMPLES,
    on_round: Callable[[int, float], None] | None = None,
    state: Mapping[str, Any] | None = None,
    on_state: Callable[[dict[str, Any]], None] | None = None,
    hand: Any = None,
) -> SobolResult:
    """Sobol indices of ``T_pw`` and ``T_fw`` over the design space of Sec. 5.2 for one range.

    Parameters
    ----------
    range_name : {"low", "medium", "high"}
    rng : numpy.random.Generator
    variables : sequence of str, optional
        A subset of the nine glove variables (default all nine).
    include_hand : bool
        Add the hand-arm parameters, lognormal (median ``base``, coefficient
        of variation ``cv``), and the indices of the glove and hand groups.
    cv : float, default 0.2
        The hand-arm parameters' coefficient of variation (with ``include_hand``).
    base : Parameters
        Every parameter that is not an input.
    samples : int
        The first base sample N (a power of 2).
    tolerance : float
        Doubling N stops once every ``ST_conf`` is below it.
    max_samples : int
        The largest N.
    on_round : callable, optional
        ``on_round(N, largest ST_conf)`` after each round.
    state, on_state : optional
        Resume from, and report, the doubling's state (:func:`sobol_indices`).
    hand : Hand, optional
        The hand the glove is on (default the thesis's); with ``include_hand``, its own parameters are sampled.

    Returns
    -------
    SobolResult
        The indices of ``T_pw`` and ``T_fw``, with their intervals and the rounds.

    Examples
    --------
    >>> r = glove_sensitivity("high", rng=np.random.default_rng(1), samples=256, max_samples=256)
    >>> r.names[:3], r.samples
    (('m_g3', 'k_4', 'k_5'), 256)
    """
    if range_name not in RANGES:
        raise AvgloveError(f"--range {range_name!r} is not allowed: one of {', '.join(RANGES)}")
    inputs = design_variables(variables)
    groups = None
    other = hand is not None and not hand.is_thesis
    values = hand.values_for(base) if other else base
    models = hand.on_wheel if other else {}
    extra = {s: (values[s], kind) for s, kind in hand.kinds.items()} if other else {}
    if include_hand:
        sampled = hand_variables(values, cv, hand.symbols if other else HAND_ARM_NAMES)
        groups = {"glove": [v.name for v in inputs], "hand": [v.name for v in sampled]}
        inputs = inputs + sampled
    names = [v.name for v in inputs]

    def evaluate(X: np.ndarray) -> np.ndarray:
        return evaluate_designs(X, names, range_name, base=values, extra=extra, **models).F

    return sobol_indices(
        evaluate,
        inputs,
        rng=rng,
        samples=samples,
        tolerance=tolerance,
        max_samples=max_samples,
        groups=groups,
        on_round=on_round,
        state=state,
        on_state=on_state,
    )


CHECKPOINT = "sensitivity.checkpoint.json"
"""The file in ``--out`` that an interrupted run continues from with ``--resume`` (removed when it finishes)."""


def _whole_checkpoint(saved: dict[str, Any]) -> bool:
    """Whether a checkpoint's parts have the shapes a resumed run reads: each finished range's result (rebuilt)
    and generator state (set on a generator), the range under way's state; a tampered file is not one."""
    try:
        if not isinstance(saved.get("fingerprint"), dict) or not isinstance(saved.get("done"), dict):
            return False
        probe = np.random.default_rng()
        for entry in saved["done"].values():
            SobolResult.from_state(entry["result"])
            probe.bit_generator.state = entry["rng"]
        current = saved.get("current")
        if current is not None:
            state = current["state"]
            str(current["range"])
            probe.bit_generator.state = state["rng"]
            n = int(state["n"])
            int(state["scramble_seed"])
            if n < 2 or n & (n - 1):  # the doubling goes on from a power of 2
                return False
            [(int(a), float(b)) for a, b in state["history"]]
    except (KeyError, TypeError, ValueError, AttributeError, IndexError):
        return False
    return True


class SobolCheckpoint:
    """The rounds of a Sobol study done so far, as data: each finished range's indices and the generator after
    it, and the state of the range under way after its last round (JSON, written atomically).

    Parameters
    ----------
    out : Path or None
        The run's folder (None: nothing is kept).
    fingerprint : dict
        The settings a checkpoint must have been written with to be continued.
    resume : bool
        Continue the checkpoint in ``out``, where there is one.

    Raises
    ------
    AvgloveError
        With ``resume``, for a file that is not such a checkpoint or was written with other settings
        (naming them).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp())
    >>> saved = SobolCheckpoint(out, {"seed": 1}, resume=False)
    >>> state = {"rng": np.random.default_rng(1).bit_generator.state, "n": 64, "scramble_seed": 7, "history": []}
    >>> saved.save_round("low", state)
    >>> SobolCheckpoint(out, {"seed": 1}, resume=True).state_of("low")["n"]
    64
    """

    def __init__(self, out: Any, fingerprint: dict[str, Any], *, resume: bool) -> None:
        import json

        from ..io import read_input

        self.path = None if out is None else out / CHECKPOINT
        self.fingerprint = json.loads(json.dumps(fingerprint))
        self.done: dict[str, Any] = {}
        self.current: dict[str, Any] | None = None
        if resume and self.path is not None and self.path.exists():
            try:
                saved = json.loads(read_input(self.path, "--resume", "checkpoint").decode("utf-8"))
                ok = isinstance(saved, dict) and saved.get("format") == "avglove-sensitivity-checkpoint"
            except ValueError:
                ok = False
            if not ok or not _whole_checkpoint(saved):
                raise AvgloveError(f"--resume: {str(self.path)!r} is not a sensitivity checkpoint")
            if saved["fingerprint"] != self.fingerprint:
                differ = sorted(
                    k for k in self.fingerprint if saved["fingerprint"].get(k) != self.fingerprint[k]
                )
                raise AvgloveError(
                    f"--resume: {str(self.path)!r} was written with other settings ({', '.join(differ)}); "
                    "rerun with the same settings or without --resume"
                )
            self.done, self.current = saved["done"], saved["current"]

    def state_of(self, name: str) -> dict[str, Any] | None:
        """Where the range ``name`` stopped, if it was under way."""
        return self.current["state"] if self.current and self.current["range"] == name else None

    def save_round(self, name: str, state: dict[str, Any]) -> None:
        """Keep the state of the range ``name`` after a round."""
        self.current = {"range": name, "state": state}
        self._write()

    def save_range(self, name: str, result: dict[str, Any], rng_state: dict[str, Any]) -> None:
        """Keep a finished range's result and the generator's state after it."""
        self.done[name] = {"result": result, "rng": rng_state}
        self.current = None
        self._write()

    def finish(self) -> None:
        """The run's results are written: the checkpoint is no longer needed."""
        if self.path is not None:
            self.path.unlink(missing_ok=True)

    def _write(self) -> None:
        import json

        from ..files import atomic_write_text

        if self.path is None:
            return
        data = {
            "format": "avglove-sensitivity-checkpoint",
            "fingerprint": self.fingerprint,
            "done": self.done,
            "current": self.current,
        }
        atomic_write_text(self.path, json.dumps(data))
