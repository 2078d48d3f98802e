"""Weighted transmissibility of a nonlinear model at one excitation level: every stable response of each band.

A model with cubic springs has no transfer function: its palm and finger
response per unit base motion depends on the base amplitude ``Z_0``, and a
band may have more than one response. Here each band centre of a range is
excited at ``Z_0`` (the same base displacement amplitude at every band) and
its responses are found two ways:

1. **Harmonic balance on every branch that crosses the range**
   (:func:`covering_response`): the branch is followed up from a decade
   below the range's first band (:data:`BRANCH_MARGIN`, where the springs
   are hardly stretched and the solution is the linear one) through every
   fold, up to a decade above its last, and down from there; at each band
   centre every crossing of these branches is solved and its Floquet
   multipliers say whether it is stable.
2. **A basin check by time integration**
   (:func:`~avglove.solvers.balance.attractors.settled_orbits`): from rest and from
   ``starts`` seeded random states (each DOF uniform within
   :data:`START_SPREAD` times its largest balanced amplitude at that band,
   its velocity within ``omega`` times that), the full equations are
   integrated until the response repeats. Each end state is matched to a
   balanced solution (same harmonics within :data:`MATCH_TOL`) or, where it
   matches none, kept as an attractor the balance cannot represent: a 1/k
   subharmonic, a period-1 response that breaks the springs' symmetry (even
   harmonics), one that did not repeat within the budget, or a period-1 response on a solution
   curve neither end's branch joins (an isola).

The attractors of a band are its stable balanced solutions (reached by a
start or not) and the time-series attractors. Per band and site, an attractor's
value is its W_h-weighted acceleration per base amplitude: the fundamental,
``|X_1| omega^2 W_h(f) / Z_0``, for a balanced solution (as a band filter
centred on the excitation reads it; ``*_with_harmonics`` adds every harmonic
at its own W_h weight), and every component of the time series at its own
frequency and weight for the others. The range values of Eqs. 5.1-5.3 combine
the bands against the linear bare hand:

- ``T_pw_best``, ``T_fw_best``: every band on its attractor of smallest value;
  ``T_pw_worst``, ``T_fw_worst``: of largest. Which one a hand meets depends
  on the history (``share`` says how many starts reached each).
- ``T_pw``, ``T_fw`` (kept for compatibility): the stable balanced solution of
  least response, the smallest norm of all its harmonics over all DOFs. That
  norm is dominated by the absorber, so it is the solution where the absorber
  moves least, which between the folds of a hardening absorber is the one of
  *larger* palm response: not a best case.
- ``T_pw_upper``, ``T_fw_upper`` (kept for compatibility): the largest value,
  equal to ``*_worst``.

Where no band attractor is a stable balanced solution (at large levels a
symmetry-breaking bifurcation: the settled response grows even harmonics,
which the odd-harmonic balance does not follow), the balance's values
(``T_pw``, ``T_fw`` and their ``_with_harmonics``) are None and the band
is described by its time-series attractors.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.handarm import UNGLOVED
from ..core.model import Model
from ..errors import AvgloveError
from ..limits import RANDOM_STARTS, SITES
from ..solvers.balance.attractors import MAX_PERIOD, Orbit, settled_orbits
from ..solvers.balance.continuation import _solve_between
from ..solvers.balance.floquet import _floquet
from ..solvers.balance.harmonics import _Balance
from ..solvers.balance.response import BalancedResponse, balance_response
from ..solvers.harmonic import harmonic_response
from .weighting import band_centre_hz, band_numbers, wh_weighting

__all__ = [
    "LevelTransmissibility",
    "Attractor",
    "level_transmissibility",
    "covering_response",
    "BRANCH_MARGIN",
    "RANDOM_STARTS",
    "START_SPREAD",
    "MATCH_TOL",
]


BRANCH_MARGIN = 10.0
"""How far beyond a range the branches are followed: from its first band centre divided by this to its last
times this (a decade each way)."""
START_SPREAD = 1.5
"""Random starts lie within this many times each DOF's largest balanced amplitude at the band."""
MATCH_TOL = 1e-2
"""A settled orbit is a balanced solution when their harmonics differ by less than this, relative to the
solution's largest; two orbits are one attractor when their component magnitudes do."""


@dataclass(frozen=True, eq=False)
class Attractor:
    """One stable response of a band.

    Attributes
    ----------
    kind : {"balanced", "time series"}
        A stable harmonic-balance solution, or an attractor the balance cannot represent.
    period : int
        Forcing periods per repeat: 1, ``k`` for a 1/k subharmonic, 0 where not periodic within the budget.
    solution : int or None
        The index of the balanced solution at the band (None for a time-series attractor).
    starts : int
        How many starts of the basin check settled on it (0: stable, but reached by none).
    from_rest : bool
        Whether the start from rest settled on it.
    value : dict
        ``{"palm": t, "finger": t}``: the band's W_h-weighted acceleration per base amplitude (m/s^2 per m);
        the fundamental for a balanced solution, every component for a time-series attractor.
    value_with_harmonics : dict
        The same with every harmonic (every component) at its own W_h weight.
    asymmetry : float
        The largest even harmonic or mean of a period-1 time-series attractor relative to its largest
        component (NaN otherwise): the broken symmetry the odd-harmonic balance cannot follow.
    spring_stroke_m : float
        The largest stretch of the cubic springs over its period (over the recorded window where not periodic).
    state : ndarray, shape (2 n,)
        A state ``[x, x']`` on it at a whole number of forcing periods (``omega t = 0`` mod ``2 pi``): where
        to start an integration that stays on it.

    Examples
    --------
    See :func:`level_transmissibility`.
    """

    kind: str
    period: int
    solution: int | None
    starts: int
    from_rest: bool
    value: dict[str, float]
    value_with_harmonics: dict[str, float]
    asymmetry: float
    spring_stroke_m: float
    state: np.ndarray

    @property
    def description(self) -> str:
        """What it is, in words: a balanced solution reached by a start or by none, a 1/k subharmonic, a
        period-1 response with broken symmetry or on no followed branch, or one that is not periodic."""
        if self.kind == "balanced":
            return "balanced, reached" if self.starts else "balanced, reached by none"
        if self.period > 1:
            return "1/k subharmonic"
        if self.period == 0:
            return "not periodic"
        return (
            "period-1, broken symmetry" if self.asymmetry > MATCH_TOL else "period-1, on no followed branch"
        )

    def to_dict(self, total_starts: int, bare: Mapping[str, float]) -> dict[str, Any]:
        """JSON-ready, with each site's value relative to the bare hand's at the band (``T_p``, ``T_f``)."""
        return {
            "kind": self.kind,
            "periodic": self.period > 0,
            "subharmonic": self.period if self.period > 0 else None,
            "solution": self.solution,
            "starts": self.starts,
            "share": self.starts / total_starts,
            "from_rest": self.from_rest,
            "T_p": self.value["palm"] / bare["palm"],
            "T_f": self.value["finger"] / bare["finger"],
            "T_p_with_harmonics": self.value_with_harmonics["palm"] / bare["palm"],
            "T_f_with_harmonics": self.value_with_harmonics["finger"] / bare["finger"],
            "asymmetry": None if np.isnan(self.asymmetry) else self.asymmetry,
            "spring_stroke_peak_m": self.spring_stroke_m,
        }


@dataclass(frozen=True, eq=False)
class LevelTransmissibility:
    """Weighted transmissibility of a nonlinear model at one base amplitude ``Z_0``.

    Attributes
    ----------
    Z_0 : float
        Base displacement amplitude at every band centre (m).
    bands : ndarray of int
    frequency_hz : ndarray
        Band centres (Hz).
    harmonics : int
        The highest harmonic balanced (chosen by the convergence check unless given).
    values : dict
        ``T_pw_best``, ``T_pw_worst``, ``T_fw_best``, ``T_fw_worst`` (over every
        band's attractors) and each with ``_with_harmonics``; ``T_pw``,
        ``T_fw`` (the stable balanced solution of least response, None where a
        band has none) and each with ``_with_harmonics``; ``T_pw_upper``,
        ``T_fw_upper`` (equal to ``*_worst``) and theirs.
    solutions : ndarray of int, shape (B,)
        Stable balanced solutions found at each band centre.
    unstable : ndarray of int, shape (B,)
        Unstable balanced solutions found at each band centre.
    attractors : tuple of tuple of Attractor
        Each band's attractors.
    bare : dict
        ``{"palm": (B,), "finger": (B,)}``: the bare hand's W_h-weighted acceleration per base amplitude.
    basin : dict
        How the basin check was made: starts, seed, spread, the longest period sought, the budget.
    spring_stroke_m : dict
        ``{"lower": (B,), "upper": (B,)}``: the largest relative displacement
        ``max_t |u(t)|`` over the cubic springs, every harmonic included (m),
        of the balanced solutions of least and largest response.
    picked : dict
        ``{"lower": (B, nh, n), "upper": (B, nh, n)}``: the odd harmonics of
        those two solutions at each band centre (m; zero at a band without a
        stable balanced solution).

    Examples
    --------
    See :func:`level_transmissibility`.
    """

    Z_0: float
    bands: np.ndarray
    frequency_hz: np.ndarray
    harmonics: int
    values: dict[str, float | None]
    solutions: np.ndarray
    unstable: np.ndarray
    attractors: tuple[tuple[Attractor, ...], ...]
    bare: dict[str, np.ndarray]
    basin: dict[str, Any]
    spring_stroke_m: dict[str, np.ndarray]
    picked: dict[str, np.ndarray]

    @property
    def bands_without_stable_solution(self) -> list[int]:
        """Bands where every balanced (odd-harmonic) solution is unstable: the response there breaks the
        symmetry (even harmonics appear) or is not periodic, and the balance's ``T_*`` are None."""
        return [int(b) for b, n in zip(self.bands, self.solutions) if n == 0]

    @property
    def multi_valued_bands(self) -> list[int]:
        """Bands with more than one stable balanced solution."""
        return [int(b) for b, n in zip(self.bands, self.solutions) if n > 1]

    @property
    def multi_attractor_bands(self) -> list[int]:
        """Bands with more than one attractor (balanced or not)."""
        return [int(b) for b, a in zip(self.bands, self.attractors) if len(a) > 1]

    @property
    def not_period_1_bands(self) -> list[int]:
        """Bands with an attractor that is not period-1 (a subharmonic, or not periodic within the budget)."""
        return [int(b) for b, a in zip(self.bands, self.attractors) if any(x.period != 1 for x in a)]

    @property
    def not_balanced_bands(self) -> list[int]:
        """Bands with an attractor the odd-harmonic balance cannot represent."""
        return [int(b) for b, a in zip(self.bands, self.attractors) if any(x.kind != "balanced" for x in a)]

    def summary(self) -> dict[str, Any]:
        """What a table row says about this level, as a person reads it: the best and worst values and the
        bands that need a word (``"-"`` for none).

        Returns
        -------
        dict
            ``T_pw best``, ``T_pw worst``, ``T_fw best``, ``T_fw worst``; ``bands with several`` (attractors),
            ``bands not period-1`` (and what their attractors are), ``bands without a stable balanced
            solution``.
        """

        def kinds(i: int) -> str:
            words = {f"1/{a.period} subharmonic" if a.period else "not periodic" for a in self.attractors[i]}
            return ", ".join(sorted(words - {"1/1 subharmonic"}))

        index = {int(b): i for i, b in enumerate(self.bands)}
        v = self.values
        return {
            "T_pw best": v["T_pw_best"],
            "T_pw worst": v["T_pw_worst"],
            "T_fw best": v["T_fw_best"],
            "T_fw worst": v["T_fw_worst"],
            "bands with several": ", ".join(map(str, self.multi_attractor_bands)) or "-",
            "bands not period-1": ", ".join(f"{b} ({kinds(index[b])})" for b in self.not_period_1_bands)
            or "-",
            "bands without a stable balanced solution": ", ".join(
                map(str, self.bands_without_stable_solution)
            )
            or "-",
        }

    def to_dict(self) -> dict[str, Any]:
        total = int(self.basin["starts"]) + 1
        return {
            "Z0_m": self.Z_0,
            **self.values,
            "harmonics": self.harmonics,
            "multi_valued_bands": self.multi_valued_bands,
            "multi_attractor_bands": self.multi_attractor_bands,
            "not_period_1_bands": self.not_period_1_bands,
            "not_balanced_bands": self.not_balanced_bands,
            "bands_without_stable_solution": self.bands_without_stable_solution,
            "stable_solutions_per_band": self.solutions.tolist(),
            "unstable_solutions_per_band": self.unstable.tolist(),
            "attractors_per_band": [len(a) for a in self.attractors],
            "attractors": {
                str(int(b)): [
                    a.to_dict(total, {s: float(self.bare[s][i]) for s in SITES}) for a in self.attractors[i]
                ]
                for i, b in enumerate(self.bands)
            },
            "basin": self.basin,
            "spring_stroke_peak_m": {
                k: [None if n == 0 else float(x) for x, n in zip(v, self.solutions)]
                for k, v in self.spring_stroke_m.items()
            },
        }


def _band_solutions(balance: _Balance, branches: Any, omega: float, tol: float) -> list[np.ndarray]:
    """Every solution at ``omega`` on the branches: each crossing refined at that frequency."""
    found: list[np.ndarray] = []
    for b in branches:
        W = b.omega_rad_s
        Y = np.array([balance.unknowns(x) for x in b.X_h])
        for k in np.flatnonzero((W[:-1] - omega) * (W[1:] - omega) <= 0):
            y, ok = _solve_between(balance, (Y[k], W[k]), (Y[k + 1], W[k + 1]), omega, tol, 30)
            if not ok:
                raise AvgloveError(
                    f"harmonic balance did not converge at the band centre {omega / (2 * np.pi):.4g} Hz"
                )
            scale = max(np.max(np.abs(y)), 1e-300)
            if all(np.max(np.abs(y - other)) > 1e-7 * scale for other in found):
                found.append(y)
    return found


def _window(bands: Any, margin: float) -> tuple[float, float]:
    """The frequencies (Hz) the branches of one range, or the union of several, are followed over."""
    one = isinstance(bands, str) or (
        len(bands) == 2 and all(isinstance(b, (int, float, np.integer, np.floating)) for b in bands)
    )
    ranges = [bands] if one else list(bands)
    numbers = np.concatenate([band_numbers(r) for r in ranges])
    if not (np.isfinite(margin) and margin >= 1.0):
        raise AvgloveError(f"margin = {margin!r} is not allowed: need a finite number >= 1")
    return float(band_centre_hz(numbers.min())) / margin, float(band_centre_hz(numbers.max())) * margin


def covering_response(
    model: Model,
    values: Mapping[str, Any],
    bands: Any,
    Z_0: float,
    *,
    harmonics: int | None = None,
    margin: float = BRANCH_MARGIN,
) -> BalancedResponse:
    """The balanced branches over one range, or several, from ``margin`` below to ``margin`` above.

    Parameters
    ----------
    model, values : Model, mapping
        A model with cubic springs and its scalar parameter values.
    bands : str, (int, int) or sequence of them
        The range, or ranges, to cover.
    Z_0 : float
        Base displacement amplitude (m).
    harmonics : int, optional
        The highest harmonic; by default :func:`~avglove.solvers.balance.response.balance_response` chooses it.
    margin : float
        The branches run from the lowest band centre over ``margin`` to the highest times ``margin``.

    Returns
    -------
    BalancedResponse

    Examples
    --------
    The default absorber at 10 mm: from a decade below, the branch climbs the resonance and folds back
    inside the medium range.

    >>> from avglove import GEL_GLOVE, GLOVED
    >>> from avglove.core.absorber import AbsorberParameters, with_absorber
    >>> a = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.05, k_nl=1e8)
    >>> values = {**GEL_GLOVE.as_dict(), **a.as_dict()}
    >>> r = covering_response(with_absorber(GLOVED, "nltva"), values, "medium", 0.01)
    >>> [f"{f:.1f}" for f in r.folds_hz]
    ['19.3', '79.9']
    """
    lo, hi = _window(bands, margin)
    return balance_response(
        model, values, lo, hi, Z_0, harmonics=harmonics, stability=False, approach_from_hz=lo / 4
    )


def _band_weights(centres: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``omega^2 W_h(f)`` at the band centres (B,) and at their odd harmonics (B, nh)."""
    omega = 2 * np.pi * centres
    return omega**2 * wh_weighting(centres), np.outer(omega, h) ** 2 * wh_weighting(np.outer(centres, h))


def _orbit_values(orbit: Orbit, sites: Mapping[str, int], Z_0: float) -> dict[str, float]:
    """Every component of a settled orbit at its own frequency and W_h weight, per base amplitude."""
    f = orbit.frequency_hz
    weight = (2 * np.pi * f) ** 2 * wh_weighting(f)
    return {
        s: float(np.sqrt(np.sum((np.abs(orbit.components[:, i]) * weight) ** 2)) / Z_0)
        for s, i in sites.items()
    }


def _orbit_stroke(balance: _Balance, orbit: Orbit) -> float:
    """The cubic springs' largest stretch over the orbit's components (m)."""
    q = orbit.divisor
    J = orbit.components.shape[0]
    theta = 2 * np.pi * np.arange(64 * q) / (64 * q)
    x = orbit.mean[None, :] + np.real(np.exp(1j * np.outer(theta, np.arange(1, J + 1))) @ orbit.components)
    z = balance.Z_0 * np.cos(q * theta)
    return float(np.max(np.abs(x @ balance.B.T - z[:, None] * balance.base[None, :]), initial=0.0))


def _same_orbit(a: Orbit, b: Orbit) -> bool:
    """One attractor: the same period and component magnitudes within MATCH_TOL (a shift of whole forcing
    periods changes the phases of a subharmonic's components, not their sizes)."""
    if a.period != b.period or a.components.shape != b.components.shape:
        return False
    size = max(float(np.max(np.abs(a.components))), 1e-300)
    return bool(np.max(np.abs(np.abs(a.components) - np.abs(b.components))) <= MATCH_TOL * size)


def _matching_solution(orbit: Orbit, X_h: np.ndarray, stable: np.ndarray, h: np.ndarray) -> int | None:
    """The stable balanced solution a period-1, symmetric orbit is, or None."""
    if orbit.period != 1 or orbit.asymmetry() > MATCH_TOL or orbit.components.shape[0] < h[-1]:
        return None
    ours = orbit.odd_harmonics(h)
    for i in np.flatnonzero(stable):
        size = max(float(np.max(np.abs(X_h[i]))), 1e-300)
        if np.max(np.abs(ours - X_h[i])) <= MATCH_TOL * size:
            return int(i)
    return None


def _starts(rng: np.random.Generator, X_h: np.ndarray, h: np.ndarray, omega: float, n: int, count: int):
    """The start from rest and ``count`` random ones, with each DOF's amplitude scale (its largest peak over
    the balanced solutions at the band)."""
    theta = 2 * np.pi * np.arange(64) / 64
    peaks = np.max(
        np.abs(np.real(np.einsum("shn,ht->stn", X_h, np.exp(1j * np.outer(h, theta))))), axis=(0, 1)
    )
    scale = np.maximum(peaks, 1e-12)
    spread = START_SPREAD * np.concatenate([scale, omega * scale])
    return np.vstack([np.zeros(2 * n), rng.uniform(-1.0, 1.0, (count, 2 * n)) * spread]), scale


def _band_attractors(
    model: Model,
    values: Mapping[str, Any],
    balance: _Balance,
    found: list[np.ndarray],
    omega: float,
    rng: np.random.Generator,
    starts: int,
    max_period: int,
) -> tuple[np.ndarray, np.ndarray, list[Attractor]]:
    """The balanced solutions at one band centre, their stability, and every attractor of the band."""
    h = balance.h
    if not found:
        raise AvgloveError(f"no branch crosses the band centre {omega / (2 * np.pi):.4g} Hz")
    X_h = balance.harmonics_of(np.array(found))
    stable = np.max(np.abs(_floquet(balance, X_h, np.full(len(found), omega))), axis=1) < 1.0
    sites = {s: model.index(s) for s in SITES}
    begin, scale = _starts(rng, X_h, h, omega, model.n_dof, starts)
    orbits = settled_orbits(model, values, omega, balance.Z_0, begin, scale, max_period=max_period)
    f = omega / (2 * np.pi)
    weight, weight_h = _band_weights(np.array([f]), h)
    counts = {int(i): [0, False] for i in np.flatnonzero(stable)}
    others: list[tuple[Orbit, list[Any]]] = []
    for k, orbit in enumerate(orbits):
        i = _matching_solution(orbit, X_h, stable, h)
        if i is not None:
            counts[i][0] += 1
            counts[i][1] |= k == 0
            continue
        for first, tally in others:
            if _same_orbit(first, orbit) or (first.period == 0 and orbit.period == 0):
                tally[0] += 1
                tally[1] |= k == 0
                break
        else:
            others.append((orbit, [1, k == 0]))
    attractors = []
    for i, (n_starts, rest) in counts.items():
        stroke = _peak_stroke(balance, X_h[i][None])[0]
        attractors.append(
            Attractor(
                kind="balanced",
                period=1,
                solution=i,
                starts=n_starts,
                from_rest=rest,
                value={s: float(np.abs(X_h[i][0, j]) * weight[0] / balance.Z_0) for s, j in sites.items()},
                value_with_harmonics={
                    s: float(np.sqrt(np.sum((np.abs(X_h[i][:, j]) * weight_h[0]) ** 2)) / balance.Z_0)
                    for s, j in sites.items()
                },
                asymmetry=float("nan"),
                spring_stroke_m=float(stroke),
                state=np.concatenate(
                    [np.real(X_h[i].sum(axis=0)), np.real((1j * omega * h[:, None] * X_h[i]).sum(axis=0))]
                ),
            )
        )
    for orbit, (n_starts, rest) in others:
        value = _orbit_values(orbit, sites, balance.Z_0)
        attractors.append(
            Attractor(
                kind="time series",
                period=orbit.period,
                solution=None,
                starts=n_starts,
                from_rest=rest,
                value=value,
                value_with_harmonics=value,
                asymmetry=orbit.asymmetry(),
                spring_stroke_m=_orbit_stroke(balance, orbit),
                state=orbit.state,
            )
        )
    return X_h, stable, attractors


def _checked_response(
    response: BalancedResponse | None,
    model: Model,
    values: Mapping[str, Any],
    bands: Any,
    Z_0: float,
    harmonics: Any,
) -> BalancedResponse:
    """``response``, checked to cover the range's window at ``Z_0``, or the covering response when None."""
    if response is None:
        return covering_response(model, values, bands, Z_0, harmonics=harmonics)
    lo, hi = _window(bands, BRANCH_MARGIN)
    low, high = response.f_range_hz
    if not (response.Z_0 == Z_0 and low <= lo * (1 + 1e-12) and high >= hi * (1 - 1e-12)):
        raise AvgloveError(
            f"response covers {low:.4g}-{high:.4g} Hz at Z0 = {response.Z_0:g} m; this range needs "
            f"{lo:.4g}-{hi:.4g} Hz at Z0 = {Z_0:g} m"
        )
    return response


def _peak_stroke(balance: _Balance, X: np.ndarray) -> np.ndarray:
    """The cubic springs' largest stretch over the period of each solution ``(B, nh, n)`` (m)."""
    theta = 2 * np.pi * np.arange(256) / 256
    u = np.real(np.einsum("bhc,hs->bsc", balance.relative(X), np.exp(1j * np.outer(balance.h, theta))))
    return np.max(np.abs(u), axis=(1, 2))


def level_transmissibility(
    values: Mapping[str, Any],
    bands: Any,
    Z_0: float,
    model: Model,
    *,
    reference: Model = UNGLOVED,
    harmonics: int | None = None,
    tol: float = 1e-10,
    response: BalancedResponse | None = None,
    starts: int = RANDOM_STARTS,
    seed: int = 0,
    max_period: int = MAX_PERIOD,
) -> LevelTransmissibility:
    """``T_pw`` and ``T_fw`` of a model with cubic springs at base amplitude ``Z_0``: every band's attractors.

    Parameters
    ----------
    values : mapping
        Scalar parameter values, including the cubic stiffness.
    bands : {"low", "medium", "high"} or (int, int)
        The band range.
    Z_0 : float
        Base displacement amplitude at every band centre (m).
    model : Model
        The gloved model with cubic springs (``palm`` and ``finger`` outputs).
    reference : Model, optional
        The linear bare-hand reference (default the 4-DOF model).
    harmonics : int, optional
        The highest harmonic; by default :func:`balance_response` chooses it.
    tol : float
        Newton's relative step tolerance.
    response : BalancedResponse, optional
        Branches already followed at ``Z_0`` (:func:`covering_response`, e.g. over every range at once);
        they must cover this range's window.
    starts : int
        Seeded random starts per band of the basin check, besides the start from rest (0: from rest only).
    seed : int
        The seed; band ``b``'s starts come from ``numpy.random.default_rng([seed, b])``, so a band has the
        same starts in every range and at every level.
    max_period : int
        The longest period the basin check seeks, in forcing periods.

    Returns
    -------
    LevelTransmissibility

    Examples
    --------
    As the level vanishes, the nonlinear absorber's values are the linearised ones:

    >>> from avglove import GEL_GLOVE, GLOVED, weighted_transmissibility
    >>> from avglove.core.absorber import AbsorberParameters, with_absorber
    >>> a = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.05, k_nl=1e8)
    >>> values = {**GEL_GLOVE.as_dict(), **a.as_dict()}
    >>> level = level_transmissibility(values, "medium", 1e-6, with_absorber(GLOVED, "nltva"), starts=2)
    >>> linear = weighted_transmissibility(values, "medium", model=with_absorber(GLOVED, "tva"))
    >>> round(level.values["T_pw_best"], 6) == round(linear.T_pw, 6), level.multi_attractor_bands
    (True, [])
    """
    if model.is_linear:
        raise AvgloveError(f"model {model.name!r} has no cubic spring: use weighted_transmissibility")
    if isinstance(starts, bool) or not isinstance(starts, (int, np.integer)) or starts < 0:
        raise AvgloveError(f"starts = {starts!r} is not allowed: need a whole number >= 0")
    numbers = band_numbers(bands)
    centres = band_centre_hz(numbers)
    response = _checked_response(response, model, values, bands, Z_0, harmonics)
    balance = _Balance(model, values, Z_0, response.harmonics)
    h = balance.h
    bare_response = harmonic_response(reference.assemble(values), centres)
    weight, weight_h = _band_weights(centres, h)
    bare = {s: np.abs(bare_response.dof(s)) / bare_response.Z_0 * weight for s in SITES}
    picks: dict[str, list[Any]] = {"lower": [], "upper": []}
    stable_count, unstable_count, attractors = [], [], []
    for b, w in zip(numbers, 2 * np.pi * centres):
        found = _band_solutions(balance, response.branches, w, tol)
        rng = np.random.default_rng([int(seed), int(b)])
        X_h, stable, band = _band_attractors(model, values, balance, found, w, rng, int(starts), max_period)
        attractors.append(tuple(band))
        stable_count.append(int(stable.sum()))
        unstable_count.append(int((~stable).sum()))
        norms = np.where(stable, [np.linalg.norm(y) for y in found], np.nan)
        for which, pick in (("lower", np.nanargmin), ("upper", np.nanargmax)):
            picks[which].append(X_h[int(pick(norms))] if stable.any() else None)
    out = _range_values(picks, attractors, bare, weight, weight_h, {s: model.index(s) for s in SITES}, Z_0)
    nothing = np.zeros((h.size, model.n_dof), dtype=complex)
    picked = {k: np.array([nothing if x is None else x for x in v]) for k, v in picks.items()}
    return LevelTransmissibility(
        Z_0=float(Z_0),
        bands=numbers,
        frequency_hz=centres,
        harmonics=response.harmonics,
        values=out,
        solutions=np.array(stable_count),
        unstable=np.array(unstable_count),
        attractors=tuple(attractors),
        bare=bare,
        basin={
            "starts": int(starts),
            "seed": int(seed),
            "from": "rest, and each DOF uniform within "
            f"{START_SPREAD:g} times its largest balanced amplitude at the band (velocity: omega times that)",
            "max_period": int(max_period),
            "match_tol": MATCH_TOL,
            "branches_from_hz": response.f_range_hz[0],
            "branches_to_hz": response.f_range_hz[1],
        },
        spring_stroke_m={which: _peak_stroke(balance, X) for which, X in picked.items()},
        picked=picked,
    )


def _range_values(
    picks: Mapping[str, Sequence[Any]],
    attractors: Sequence[Sequence[Attractor]],
    bare: Mapping[str, np.ndarray],
    weight: np.ndarray,
    weight_h: np.ndarray,
    sites: Mapping[str, int],
    Z_0: float,
) -> dict[str, float | None]:
    """The range values: best and worst over every band's attractors, and the balance's least response."""
    out: dict[str, float | None] = {}
    missing = any(x is None for x in picks["lower"])
    for site, letter in (("palm", "p"), ("finger", "f")):
        bare_w = float(np.sqrt(np.sum(bare[site] ** 2)))
        for suffix, key in (("", "value"), ("_with_harmonics", "value_with_harmonics")):
            per_band = [[getattr(a, key)[site] for a in band] for band in attractors]
            for name, pick in (("best", min), ("worst", max)):
                chosen = np.array([pick(v) for v in per_band])
                out[f"T_{letter}w_{name}{suffix}"] = float(np.sqrt(np.sum(chosen**2)) / bare_w)
            out[f"T_{letter}w_upper{suffix}"] = out[f"T_{letter}w_worst{suffix}"]
            if missing:
                out[f"T_{letter}w{suffix}"] = None
                continue
            t = np.abs(np.array(picks["lower"])[:, :, sites[site]]) / Z_0  # (B, nh)
            out[f"T_{letter}w{suffix}"] = float(
                (
                    np.sqrt(np.sum((t[:, 0] * weight) ** 2))
                    if suffix == ""
                    else np.sqrt(np.sum((t * weight_h) ** 2))
                )
                / bare_w
            )
    return dict(sorted(out.items()))
