"""Pseudo-arclength continuation of a balanced branch ``(X, omega)`` through its folds."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...core.model import Model
from ...errors import AvgloveError
from ...results import TabularResult
from .floquet import _floquet
from .harmonics import _Balance

__all__ = ["HBBranch", "continue_branch"]


_PEAK_SAMPLES = 256


@dataclass(frozen=True, eq=False)
class HBBranch(TabularResult):
    """A branch of harmonic-balance solutions.

    Attributes
    ----------
    model : Model
    omega_rad_s : ndarray, shape (P,)
        Frequencies along the branch (not monotonic through folds).
    X : ndarray, complex, shape (P, n)
        Fundamental complex amplitudes (m).
    Z_0 : float
        Base amplitude (m).
    folds : ndarray of int
        Indices where the branch turns back in frequency.
    harmonics : ndarray of int, shape (nh,)
        The harmonics balanced, ``1, 3, .., H``.
    X_h : ndarray, complex, shape (P, nh, n)
        Every harmonic's complex amplitude (m); ``X_h[:, 0]`` is ``X``.
    multiplier : ndarray, shape (P,) or None
        The largest Floquet multiplier magnitude of each point (None when not
        computed); a point is stable when it is below 1.
    exit : {"top", "bottom"}
        Which end of the frequency range the branch left by.

    Examples
    --------
    See :func:`continue_branch`; ``branch.peak("z_a")`` is the largest
    ``|x(t)|`` of the absorber along it, every harmonic included.
    """

    model: Model
    omega_rad_s: np.ndarray
    X: np.ndarray
    Z_0: float
    folds: np.ndarray
    harmonics: np.ndarray
    X_h: np.ndarray
    multiplier: np.ndarray | None = None
    exit: str = "top"

    @property
    def frequency_hz(self) -> np.ndarray:
        return self.omega_rad_s / (2 * np.pi)

    @property
    def stable(self) -> np.ndarray | None:
        """Whether each point is stable (every Floquet multiplier inside the unit circle), or None."""
        return None if self.multiplier is None else self.multiplier < 1.0

    def amplitude(self, dof: str) -> np.ndarray:
        """``|X_1|`` of one DOF or output along the branch (m): the fundamental."""
        return np.abs(self.X[:, self.model.index(dof)])

    def waveform(self, dof: str, samples: int = _PEAK_SAMPLES) -> np.ndarray:
        """One period of the DOF's motion ``(P, samples)`` (m), at ``omega t = 2 pi k / samples``."""
        theta = 2 * np.pi * np.arange(samples) / samples
        return np.real(self.X_h[:, :, self.model.index(dof)] @ np.exp(1j * np.outer(self.harmonics, theta)))

    def peak(self, dof: str) -> np.ndarray:
        """The largest ``|x(t)|`` of one DOF over the period (m), every harmonic included."""
        return np.max(np.abs(self.waveform(dof)), axis=1)

    def columns(self) -> dict[str, np.ndarray]:
        out = {"frequency_hz": self.frequency_hz}
        out.update({f"{d}_amplitude": np.abs(self.X[:, i]) for i, d in enumerate(self.model.dof_names)})
        out.update({f"{d}_peak": self.peak(d) for d in self.model.dof_names})
        if self.multiplier is not None:
            out["floquet_multiplier"] = self.multiplier
            out["stable"] = self.stable.astype(int)
        return out


def _newton(
    balance: _Balance,
    y: np.ndarray,
    w: float,
    tangent: np.ndarray | None,
    anchor: np.ndarray | None,
    tol: float,
    max_iter: int,
) -> tuple[np.ndarray, float, int, bool]:
    for it in range(1, max_iter + 1):
        R = balance.residual(y, w)
        J, dw = balance.jacobian(y, w)
        try:
            if tangent is None:
                delta = np.linalg.solve(J, -R)
                y = y + delta
            else:
                A = np.vstack([np.column_stack([J, dw]), tangent])
                rhs = -np.concatenate([R, [tangent @ (np.concatenate([y, [w]]) - anchor)]])
                delta = np.linalg.solve(A, rhs)
                y, w = y + delta[:-1], w + delta[-1]
        except np.linalg.LinAlgError:
            return y, w, it, False
        if not np.all(np.isfinite(delta)):
            return y, w, it, False
        if balance.converged(y, w, float(np.linalg.norm(delta)), tol):
            return y, w, it, True
    return y, w, max_iter, False


def _solve_between(
    balance: _Balance,
    a: tuple[np.ndarray, float],
    b: tuple[np.ndarray, float],
    w: float,
    tol: float,
    max_iter: int,
) -> tuple[np.ndarray, bool]:
    """The solution at ``w`` between two branch points ``(y, omega)``: Newton at that fixed frequency from the
    linear interpolation of the two (from the first where they share a frequency)."""
    (ya, wa), (yb, wb) = a, b
    guess = ya if wb == wa else ya + (w - wa) / (wb - wa) * (yb - ya)
    y, _, _, ok = _newton(balance, guess, w, None, None, tol, max_iter)
    return y, ok


def _start(balance: _Balance, w: float, guess: np.ndarray | None, tol: float) -> np.ndarray:
    """The solution at ``w``: Newton from ``guess`` (default the linear solution) or, where that fails, from the
    linear solution at a small fraction of ``Z_0``, carried up to ``Z_0`` in steps (continuation in the level)."""
    s = balance.system

    def linear(scale: float) -> np.ndarray:
        X1 = np.linalg.solve(s.K - w**2 * s.M + 1j * w * s.C, balance.forcing(w)) * scale
        return balance.unknowns(X1[None])

    y, _, _, ok = _newton(balance, linear(1.0) if guess is None else guess, w, None, None, tol, 50)
    if ok:
        return y
    Z_0 = balance.Z_0
    fractions = np.geomspace(1e-4, 1.0, 41)
    try:
        balance.Z_0 = Z_0 * fractions[0]
        y = linear(fractions[0])
        for previous, fraction in zip(fractions, fractions[1:]):
            balance.Z_0 = Z_0 * fraction
            y, _, _, ok = _newton(balance, y * (fraction / previous), w, None, None, tol, 50)
            if not ok:
                raise AvgloveError(
                    f"harmonic balance did not converge at {w / (2 * np.pi):.6g} Hz: carried from a "
                    f"small level up to Z0 = {Z_0:g} m it stopped at {Z_0 * fraction:.3g} m (a fold "
                    "in the level, or too strong a nonlinearity): start the range elsewhere or lower "
                    "the level"
                )
    finally:
        balance.Z_0 = Z_0
    return y


def _branch(
    balance: _Balance,
    w_from: float,
    w_to: float,
    *,
    start: np.ndarray | None = None,
    step: float = 0.01,
    max_step: float = 0.03,
    max_points: int = 5000,
    tol: float = 1e-10,
) -> tuple[np.ndarray, np.ndarray, str]:
    """Follow the branch from ``w_from`` toward ``w_to`` until it leaves ``[min, max]`` of the two."""
    lo, hi = min(w_from, w_to), max(w_from, w_to)
    sense = 1.0 if w_to > w_from else -1.0
    y = _start(balance, w_from, start, tol)
    w = w_from
    y_scale = max(np.max(np.abs(y)), 1e-12)
    S = np.concatenate([np.full(y.size, y_scale), [hi - lo]])
    points_y, points_w = [y], [w]
    tangent_prev = None
    h = step
    while True:
        J, dw = balance.jacobian(y, w)
        _, _, vt = np.linalg.svd(np.column_stack([J, dw]) * S)
        t = vt[-1] * S
        t = t / np.linalg.norm(t / S)
        if (tangent_prev is None and sense * t[-1] < 0) or (
            tangent_prev is not None and (t / S) @ (tangent_prev / S) < 0
        ):
            t = -t
        while True:
            anchor = np.concatenate([y, [w]]) + h * t
            yn, wn, iterations, ok = _newton(balance, anchor[:-1], anchor[-1], t / S**2, anchor, tol, 12)
            if ok:
                break
            h /= 2
            if h < 1e-8:
                raise AvgloveError(f"continuation stalled near {w / (2 * np.pi):.6g} Hz")
        if not lo <= wn <= hi:
            edge = hi if wn > hi else lo
            # end exactly on the edge where the fixed-frequency solve converges there
            ye, ok = _solve_between(balance, (y, w), (yn, wn), edge, tol, 20)
            points_y.append(ye if ok else yn)
            points_w.append(edge if ok else wn)
            return np.array(points_y), np.array(points_w), "top" if wn > hi else "bottom"
        y, w = yn, wn
        points_y.append(y)
        points_w.append(w)
        if len(points_w) >= max_points:
            raise AvgloveError(
                f"continuation used its {max_points} points and stopped at {w / (2 * np.pi):.6g} Hz "
                f"before leaving the range: narrow the frequency range"
            )
        tangent_prev = t
        h = min(h * (1.5 if iterations <= 3 else 1.0 if iterations <= 6 else 0.5), max_step)


def _folds(W: np.ndarray) -> np.ndarray:
    dW = np.diff(W)
    return np.flatnonzero(np.sign(dW[:-1]) * np.sign(dW[1:]) < 0) + 1


def _as_branch(balance: _Balance, Y: np.ndarray, W: np.ndarray, exit: str, stability: bool) -> HBBranch:
    X_h = balance.harmonics_of(Y)
    multiplier = np.max(np.abs(_floquet(balance, X_h, W)), axis=1) if stability else None
    return HBBranch(
        model=balance.model,
        omega_rad_s=W,
        X=X_h[:, 0],
        Z_0=balance.Z_0,
        folds=_folds(W),
        harmonics=balance.h.copy(),
        X_h=X_h,
        multiplier=multiplier,
        exit=exit,
    )


def _check_range(f_start_hz: float, f_stop_hz: float) -> None:
    if not (
        np.isfinite(f_start_hz)
        and np.isfinite(f_stop_hz)
        and f_start_hz > 0
        and f_stop_hz > 0
        and f_start_hz != f_stop_hz
    ):
        raise AvgloveError(
            f"frequencies ({f_start_hz!r}, {f_stop_hz!r}) Hz: need two different positive values"
        )


def continue_branch(
    model: Model,
    values: Mapping[str, Any],
    f_start_hz: float,
    f_stop_hz: float,
    Z_0: float = 1.0,
    *,
    harmonics: int = 1,
    stability: bool = False,
    step: float = 0.01,
    max_step: float = 0.03,
    max_points: int = 5000,
    tol: float = 1e-10,
) -> HBBranch:
    """Follow the harmonic-balance branch from ``f_start_hz`` toward ``f_stop_hz`` (pseudo-arclength).

    The branch starts from the linear solution at ``f_start_hz`` and is
    followed, through any folds, until it leaves the range between the two
    frequencies, by either end (``HBBranch.exit``); the last point lies on
    that end.

    Parameters
    ----------
    model : Model
        A model with cubic springs (a linear model gives its linear response).
    values : mapping
        Scalar parameter values, including ``k_nl``.
    f_start_hz, f_stop_hz : float
        Where the branch starts and the other end of the range (Hz); the
        branch sweeps down when ``f_stop_hz < f_start_hz``.
    Z_0 : float
        Base displacement amplitude (m).
    harmonics : int, default 1
        The highest harmonic ``H`` (odd); ``1`` is the single-harmonic balance.
    stability : bool, default False
        Compute each point's Floquet multipliers (:func:`floquet_multipliers`).
    step, max_step : float
        Initial and largest arclength step, relative to the scaled unknowns
        (amplitudes by their starting size, frequency by the range).
    max_points : int
        Safety limit on the number of points.
    tol : float
        Newton's relative step tolerance.

    Returns
    -------
    HBBranch

    Raises
    ------
    AvgloveError
        If the start does not converge, the continuation stalls, or uses
        ``max_points`` before it leaves the range.

    Examples
    --------
    A base-excited Duffing oscillator (10 Hz, 2% damping) bends to higher
    frequency and folds twice:

    >>> import numpy as np
    >>> from avglove.core.model import BASE, CubicSpring, Dof, Model, SpringDamper
    >>> duffing = Model("duffing", [Dof("x", "m")],
    ...                 [SpringDamper(BASE, "x", k="k", c="c"), CubicSpring("x", BASE, k_nl="knl")])
    >>> w = 2 * np.pi * 10
    >>> values = {"m": 1.0, "k": w**2, "c": 2 * 0.02 * w, "knl": 2.5e4}
    >>> branch = continue_branch(duffing, values, 5.0, 30.0, Z_0=0.01, harmonics=3)
    >>> len(branch.folds), branch.exit
    (2, 'top')
    """
    _check_range(f_start_hz, f_stop_hz)
    balance = _Balance(model, values, Z_0, harmonics)
    Y, W, exit = _branch(
        balance,
        2 * np.pi * f_start_hz,
        2 * np.pi * f_stop_hz,
        step=step,
        max_step=max_step,
        max_points=max_points,
        tol=tol,
    )
    return _as_branch(balance, Y, W, exit, stability)
