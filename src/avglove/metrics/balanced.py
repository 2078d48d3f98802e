"""Weighted transmissibility of a nonlinear model at one excitation level, from the harmonic balance.

A model with cubic springs has no transfer function: its palm and finger
response per unit base motion depends on the base amplitude ``Z_0``. Here each
band centre of a range is excited at ``Z_0`` (the same base displacement
amplitude at every band, as along a branch of
:func:`~avglove.solvers.nonlinear.balance_response`), the balanced solutions
there are found on the branches that cover the range, and the weighted
``T_pw``, ``T_fw`` of Eqs. 5.1-5.3 are formed from them against the linear
bare hand.

Where a band has several stable solutions (between the folds of a hardening
absorber), ``T_pw`` and ``T_fw`` take the one of least response (the branch a
slow upward sweep from rest reaches first) and ``T_pw_upper``, ``T_fw_upper``
the one of largest: which one a hand sees depends on the history. Where every
solution of a band is unstable (at large levels, a symmetry-breaking
bifurcation: the settled response grows even harmonics, which this odd-harmonic
balance does not follow), the band is reported and the weighted values are None. ``T_*`` use
the fundamental, as a band filter centred on the excitation would; the
``*_with_harmonics`` forms add the higher harmonics, each weighted by W_h at
its own frequency, ``sqrt(sum_b sum_h (|X_h| (h omega_b)^2 W_h(h f_b))^2)`` over
the same sum of the bare hand.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.handarm import UNGLOVED
from ..core.model import Model
from ..errors import AvgloveError
from ..solvers.harmonic import harmonic_response
from ..solvers.nonlinear import _Balance, _floquet, _solve_between, balance_response
from .weighting import band_centre_hz, band_numbers, wh_weighting

__all__ = ["LevelTransmissibility", "level_transmissibility"]

SITES = ("palm", "finger")

APPROACH_FROM_HZ = 1.0
"""Where a range's lowest band cannot be solved from the linear solution, its branch is followed up from here
(band 0, where the hand moves with the wheel and the springs are hardly stretched)."""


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
        ``T_pw``, ``T_fw`` (fundamental, least-response stable solution),
        ``T_pw_upper``, ``T_fw_upper`` (largest-response stable solution) and
        each with ``_with_harmonics``; None where a band has no stable
        solution (:attr:`bands_without_stable_solution`).
    solutions : ndarray of int, shape (B,)
        Stable solutions found at each band centre.
    unstable : ndarray of int, shape (B,)
        Unstable solutions found at each band centre.
    spring_stroke_m : dict
        ``{"lower": (B,), "upper": (B,)}``: the largest relative displacement
        ``max_t |u(t)|`` over the cubic springs, every harmonic included (m),
        of the two picked solutions.
    picked : dict
        ``{"lower": (B, nh, n), "upper": (B, nh, n)}``: the odd harmonics of
        the two picked solutions at each band centre (m; zero at a band
        without a stable solution).

    Examples
    --------
    See :func:`level_transmissibility`.
    """

    Z_0: float
    bands: np.ndarray
    frequency_hz: np.ndarray
    harmonics: int
    values: dict[str, float]
    solutions: np.ndarray
    unstable: np.ndarray
    spring_stroke_m: dict[str, np.ndarray]
    picked: dict[str, np.ndarray]

    @property
    def bands_without_stable_solution(self) -> list[int]:
        """Bands where every balanced (odd-harmonic) solution is unstable: the response there breaks the
        symmetry (even harmonics appear) or is not periodic, and ``T_*`` are None."""
        return [int(b) for b, n in zip(self.bands, self.solutions) if n == 0]

    @property
    def multi_valued_bands(self) -> list[int]:
        """Bands with more than one stable solution."""
        return [int(b) for b, n in zip(self.bands, self.solutions) if n > 1]

    def to_dict(self) -> dict[str, Any]:
        return {
            "Z0_m": self.Z_0,
            **self.values,
            "harmonics": self.harmonics,
            "multi_valued_bands": self.multi_valued_bands,
            "bands_without_stable_solution": self.bands_without_stable_solution,
            "stable_solutions_per_band": self.solutions.tolist(),
            "unstable_solutions_per_band": self.unstable.tolist(),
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


def level_transmissibility(
    values: Mapping[str, Any],
    bands: Any,
    Z_0: float,
    model: Model,
    *,
    reference: Model = UNGLOVED,
    harmonics: int | None = None,
    tol: float = 1e-10,
) -> LevelTransmissibility:
    """``T_pw`` and ``T_fw`` of a model with cubic springs at base amplitude ``Z_0`` over a band range.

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
    >>> level = level_transmissibility(values, "medium", 1e-6, with_absorber(GLOVED, "nltva"))
    >>> linear = weighted_transmissibility(values, "medium", model=with_absorber(GLOVED, "tva"))
    >>> round(level.values["T_pw"], 6) == round(linear.T_pw, 6), level.multi_valued_bands
    (True, [])
    """
    if model.is_linear:
        raise AvgloveError(f"model {model.name!r} has no cubic spring: use weighted_transmissibility")
    numbers = band_numbers(bands)
    centres = band_centre_hz(numbers)
    response = balance_response(
        model,
        values,
        float(centres[0]) / 1.05,
        float(centres[-1]) * 1.05,
        Z_0,
        harmonics=harmonics,
        stability=False,
        approach_from_hz=APPROACH_FROM_HZ,
    )
    balance = _Balance(model, values, Z_0, response.harmonics)
    h = balance.h
    sites = {s: model.index(s) for s in SITES}
    bare = harmonic_response(reference.assemble(values), centres)
    omega = 2 * np.pi * centres
    weight = omega**2 * wh_weighting(centres)
    weight_h = (np.outer(omega, h)) ** 2 * wh_weighting(np.outer(centres, h))  # (B, nh)
    picks: dict[str, list[np.ndarray]] = {"lower": [], "upper": []}
    stable_count, unstable_count = [], []
    for w in omega:
        found = _band_solutions(balance, response.branches, w, tol)
        X_h = balance.harmonics_of(np.array(found))
        stable = np.max(np.abs(_floquet(balance, X_h, np.full(len(found), w))), axis=1) < 1.0
        stable_count.append(int(stable.sum()))
        unstable_count.append(int((~stable).sum()))
        if not stable.any():
            picks["lower"].append(None)
            picks["upper"].append(None)
            continue
        norms = np.array([np.linalg.norm(y) for y in found])
        norms[~stable] = np.nan
        picks["lower"].append(X_h[int(np.nanargmin(norms))])
        picks["upper"].append(X_h[int(np.nanargmax(norms))])
    out: dict[str, float | None] = {}
    missing = np.array([x is None for x in picks["lower"]])
    for site, letter in (("palm", "p"), ("finger", "f")):
        bare_w = np.sqrt(np.sum((np.abs(bare.dof(site)) / bare.Z_0 * weight) ** 2))
        for which, suffix in (("lower", ""), ("upper", "_upper")):
            if missing.any():
                out[f"T_{letter}w{suffix}"] = out[f"T_{letter}w{suffix}_with_harmonics"] = None
                continue
            t = np.abs(np.array(picks[which])[:, :, sites[site]]) / Z_0  # (B, nh)
            out[f"T_{letter}w{suffix}"] = float(np.sqrt(np.sum((t[:, 0] * weight) ** 2)) / bare_w)
            out[f"T_{letter}w{suffix}_with_harmonics"] = float(np.sqrt(np.sum((t * weight_h) ** 2)) / bare_w)
    nothing = np.zeros((h.size, model.n_dof), dtype=complex)
    picks = {k: [nothing if x is None else x for x in v] for k, v in picks.items()}
    theta = 2 * np.pi * np.arange(256) / 256
    stroke = {
        which: np.max(
            np.abs(
                np.real(
                    np.einsum("bhc,hs->bsc", balance.relative(np.array(X)), np.exp(1j * np.outer(h, theta)))
                )
            ),
            axis=(1, 2),
        )
        for which, X in picks.items()
    }
    return LevelTransmissibility(
        Z_0=float(Z_0),
        bands=numbers,
        frequency_hz=centres,
        harmonics=response.harmonics,
        values=out,
        solutions=np.array(stable_count),
        unstable=np.array(unstable_count),
        spring_stroke_m=stroke,
        picked={k: np.array(v) for k, v in picks.items()},
    )
