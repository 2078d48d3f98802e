"""A whole frequency range balanced: the harmonics chosen by a convergence check, the branch followed up
and down, every point marked stable or not."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...core.model import Model
from ...errors import AvgloveError
from ...limits import MAX_HARMONIC
from .continuation import (
    HBBranch,
    _as_branch,
    _branch,
    _newton,
    _start,
)
from .harmonics import _Balance

__all__ = ["BalancedResponse", "balance_response"]


@dataclass(frozen=True, eq=False)
class BalancedResponse:
    """The harmonic-balance response over a frequency range, every solution curve found and its stability.

    Attributes
    ----------
    branches : tuple of HBBranch
        The branch followed up from the bottom of the range and, where it is
        a different solution curve, the one followed down from the top.
    f_range_hz : (float, float)
    Z_0 : float
        Base displacement amplitude (m).
    harmonics : int
        The highest harmonic ``H`` balanced.
    harmonic_change : float or None
        With ``H`` chosen by the convergence check, the largest change of any
        DOF's peak amplitude from ``H - 2`` to ``H``, relative to that DOF's
        largest peak on the branch (None when ``H`` was given).
    end_state : str
        In words: one curve over the range, or two coexisting at an end and
        the amplitude each has there.

    Examples
    --------
    See :func:`balance_response`.
    """

    branches: tuple[HBBranch, ...]
    f_range_hz: tuple[float, float]
    Z_0: float
    harmonics: int
    harmonic_change: float | None
    end_state: str

    @property
    def folds_hz(self) -> np.ndarray:
        """Every fold's frequency (Hz), over all branches, ascending."""
        return np.sort(np.concatenate([b.frequency_hz[b.folds] for b in self.branches]))

    def to_dict(self, dofs: Any = None) -> dict[str, Any]:
        """JSON-ready: per branch the frequencies, the amplitude per ``Z_0`` (fundamental and peak) of ``dofs``
        (default every DOF), the Floquet multiplier and stability; the folds, ``H`` and the end state."""
        model = self.branches[0].model
        names = list(dofs) if dofs is not None else list(model.dof_names)
        return {
            "Z0_m": self.Z_0,
            "harmonics": self.harmonics,
            "harmonic_change": self.harmonic_change,
            "folds_hz": self.folds_hz.tolist(),
            "end_state": self.end_state,
            "branches": [
                {
                    "followed_from": "bottom" if i == 0 else "top",
                    "exit": b.exit,
                    "frequency_hz": b.frequency_hz.tolist(),
                    **{f"{d}_amplitude_per_Z0": (b.amplitude(d) / self.Z_0).tolist() for d in names},
                    **{f"{d}_peak_per_Z0": (b.peak(d) / self.Z_0).tolist() for d in names},
                    "floquet_multiplier": None if b.multiplier is None else b.multiplier.tolist(),
                    "stable": None if b.stable is None else b.stable.tolist(),
                }
                for i, b in enumerate(self.branches)
            ],
        }


def _peak_change(coarse: HBBranch, balance: _Balance, tol: float) -> float:
    """Re-solve the coarse branch's points with the finer balance (arclength-constrained along the secant)."""
    dofs = coarse.model.dof_names
    W = coarse.omega_rad_s
    scale = {d: max(np.max(coarse.peak(d)), 1e-300) for d in dofs}
    fine = []
    for p in range(len(W)):
        q = min(p + 1, len(W) - 1)
        r = max(p - 1, 0)
        y0 = balance.unknowns(coarse.X_h[p])
        secant = np.concatenate(
            [balance.unknowns(coarse.X_h[q]) - balance.unknowns(coarse.X_h[r]), [W[q] - W[r]]]
        )
        anchor = np.concatenate([y0, [W[p]]])
        y, w, _, ok = _newton(balance, y0, W[p], secant, anchor, tol, 30)
        if not ok:
            return np.inf
        fine.append(y)
    refined = _as_branch(balance, np.array(fine), W, coarse.exit, False)
    return float(max(np.max(np.abs(refined.peak(d) - coarse.peak(d))) / scale[d] for d in dofs))


def _approach(
    balance: _Balance, w: float, approach_from_hz: float | None, continuation: Mapping[str, Any]
) -> np.ndarray | None:
    """The start at ``w``: None (from the linear solution) where that converges, else the end of the branch
    followed up from ``approach_from_hz``."""
    tol = continuation.get("tol", 1e-10)
    try:
        return _start(balance, w, None, tol)
    except AvgloveError:
        if approach_from_hz is None or not 0 < 2 * np.pi * approach_from_hz < w:
            raise
    Y, W, exit = _branch(balance, 2 * np.pi * approach_from_hz, w, **continuation)
    if exit != "top" or not np.isclose(W[-1], w, rtol=1e-12):
        raise AvgloveError(
            f"harmonic balance: the branch followed up from {approach_from_hz:g} Hz did not reach "
            f"{w / (2 * np.pi):.6g} Hz"
        )
    return Y[-1]


def balance_response(
    model: Model,
    values: Mapping[str, Any],
    f_lo_hz: float,
    f_hi_hz: float,
    Z_0: float,
    *,
    harmonics: int | None = None,
    harmonic_tol: float = 1e-3,
    stability: bool = True,
    approach_from_hz: float | None = None,
    **continuation: Any,
) -> BalancedResponse:
    """The harmonic-balance response over ``[f_lo_hz, f_hi_hz]``: every branch reached from either end.

    The branch is followed up from ``f_lo_hz`` until it leaves the range. A
    second branch is followed down from ``f_hi_hz`` (from the linear
    solution there); where it starts on the first branch's end it is the same
    curve and dropped, otherwise the two coexist at ``f_hi_hz`` (the fold that
    joins them lies beyond the range) and both are kept, as ``end_state``
    says. Solution curves reached from neither end (isolas) are not sought.

    Parameters
    ----------
    model, values : Model, mapping
        A model with cubic springs and its scalar parameter values.
    f_lo_hz, f_hi_hz : float
        The frequency range (Hz), ``0 < f_lo_hz < f_hi_hz``.
    Z_0 : float
        Base displacement amplitude (m).
    harmonics : int, optional
        The highest harmonic ``H`` (odd). By default it is chosen: ``H = 1,
        3, 5, ..`` until every DOF's peak amplitude along the branch changes
        by less than ``harmonic_tol`` (relative to its largest) from ``H - 2``
        to ``H``; the branch of that ``H`` is returned.
    harmonic_tol : float
        Tolerance of that check.
    stability : bool, default True
        Floquet multipliers of every point.
    approach_from_hz : float, optional
        Where the solution at ``f_lo_hz`` cannot be reached from the linear one
        (not even by raising the level in steps: a fold in the level), follow
        the branch up from this lower frequency to ``f_lo_hz`` and start there.
    **continuation
        ``step``, ``max_step``, ``max_points``, ``tol`` of :func:`continue_branch`.

    Returns
    -------
    BalancedResponse

    Examples
    --------
    The base-excited Duffing oscillator of :func:`continue_branch`, whose
    resonant branch folds back inside 5-30 Hz:

    >>> import numpy as np
    >>> from avglove.core.model import BASE, CubicSpring, Dof, Model, SpringDamper
    >>> duffing = Model("duffing", [Dof("x", "m")],
    ...                 [SpringDamper(BASE, "x", k="k", c="c"), CubicSpring("x", BASE, k_nl="knl")])
    >>> w = 2 * np.pi * 10
    >>> r = balance_response(duffing, {"m": 1.0, "k": w**2, "c": 2 * 0.02 * w, "knl": 2.5e4}, 5.0, 30.0, 0.01)
    >>> len(r.folds_hz), len(r.branches), bool(r.branches[0].stable[0])
    (2, 1, True)

    Raises
    ------
    AvgloveError
        If the continuation fails, or ``H`` does not converge by
        :data:`MAX_HARMONIC`.
    """
    if not (np.isfinite(f_lo_hz) and np.isfinite(f_hi_hz) and 0 < f_lo_hz < f_hi_hz):
        raise AvgloveError(f"frequencies ({f_lo_hz!r}, {f_hi_hz!r}) Hz: need 0 < lo < hi")
    w_lo, w_hi = 2 * np.pi * f_lo_hz, 2 * np.pi * f_hi_hz
    balance, Y, W, exit, change = _converged_branch(
        model, values, Z_0, harmonics, harmonic_tol, w_lo, w_hi, approach_from_hz, continuation
    )
    up = _as_branch(balance, Y, W, exit, stability)
    branches, end_state = _from_the_top(balance, up, Y, W, exit, (f_lo_hz, f_hi_hz), stability, continuation)
    return BalancedResponse(
        branches=tuple(branches),
        f_range_hz=(float(f_lo_hz), float(f_hi_hz)),
        Z_0=float(Z_0),
        harmonics=balance.H,
        harmonic_change=change,
        end_state=end_state,
    )


def _converged_branch(
    model: Model,
    values: Mapping[str, Any],
    Z_0: float,
    harmonics: int | None,
    harmonic_tol: float,
    w_lo: float,
    w_hi: float,
    approach_from_hz: float | None,
    continuation: dict[str, Any],
) -> tuple[_Balance, np.ndarray, np.ndarray, str, float | None]:
    """The branch up from ``w_lo`` with ``harmonics`` or, by default, the ``H`` whose peaks have converged."""

    def follow(balance: _Balance) -> tuple[np.ndarray, np.ndarray, str]:
        start = _approach(balance, w_lo, approach_from_hz, continuation)
        return _branch(balance, w_lo, w_hi, start=start, **continuation)

    if harmonics is not None:
        balance = _Balance(model, values, Z_0, harmonics)
        return (balance, *follow(balance), None)
    tol = continuation.get("tol", 1e-10)
    change: float | None = None
    previous = None
    H = 1
    while True:
        balance = _Balance(model, values, Z_0, H)
        Y, W, exit = follow(balance)
        if previous is not None:
            change = _peak_change(previous, balance, tol)
            if change < harmonic_tol:
                return balance, Y, W, exit, change
        if H + 2 > MAX_HARMONIC:
            what = (
                f"the peak amplitudes still change by {change:.3g}"
                if np.isfinite(change)
                else "the branch could not be re-solved"
            )
            raise AvgloveError(
                f"harmonic balance did not converge in H: {what} from H = {H - 2} to {H} "
                f"(tolerance {harmonic_tol:g}); give harmonics"
            )
        previous = _as_branch(balance, Y, W, exit, False)
        H += 2


def _from_the_top(
    balance: _Balance,
    up: Any,
    Y: np.ndarray,
    W: np.ndarray,
    exit: str,
    f_range_hz: tuple[float, float],
    stability: bool,
    continuation: dict[str, Any],
) -> tuple[list[Any], str]:
    """The branch reached from the range's top where it is not the end of ``up``; the branches, the end state."""
    f_lo_hz, f_hi_hz = f_range_hz
    w_lo, w_hi = 2 * np.pi * f_lo_hz, 2 * np.pi * f_hi_hz
    y_top = _start(balance, w_hi, None, continuation.get("tol", 1e-10))
    top_end = Y[-1] if (exit == "top" and np.isclose(W[-1], w_hi, rtol=1e-12)) else None
    scale = np.max(np.abs(Y))
    if top_end is not None and np.max(np.abs(y_top - top_end)) <= 1e-6 * scale:
        return [up], (
            f"one solution curve from {f_lo_hz:g} to {f_hi_hz:g} Hz (followed up from {f_lo_hz:g} Hz; "
            f"it ends on the solution reached from {f_hi_hz:g} Hz)"
        )
    Yd, Wd, exit_d = _branch(balance, w_hi, w_lo, start=y_top, **continuation)
    down = _as_branch(balance, Yd, Wd, exit_d, stability)
    size = {"up": float(np.linalg.norm(Y[-1])), "down": float(np.linalg.norm(Yd[0]))}
    where = "above" if size["up"] > size["down"] else "below"
    return [up, down], (
        f"two solutions at {f_hi_hz:g} Hz: the branch followed up from {f_lo_hz:g} Hz ends "
        f"{where} the one reached from {f_hi_hz:g} Hz (response norms {size['up']:.4g} and "
        f"{size['down']:.4g} m); "
        + (
            "the fold joining them lies above the range"
            if exit == "top"
            else f"the first branch turned back and left the range at {W[-1] / (2 * np.pi):.4g} Hz"
        )
    )
