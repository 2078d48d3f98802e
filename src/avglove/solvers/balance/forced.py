"""Harmonic balance of a force-driven model (every harmonic 0, 1, .., H of a periodic force)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...core.model import Model
from ...errors import AvgloveError
from ...limits import MAX_FORCED_HARMONIC
from .continuation import (
    _newton,
)
from .harmonics import _Balance

__all__ = ["ForcedBalance", "forced_balance", "MAX_FORCED_HARMONIC"]


class _ForcedBalance(_Balance):
    """The balance of every harmonic ``h = 0, 1, .., H`` of a periodic force on one DOF (``h = 0``: the mean).

    A force with a mean and harmonics of every order (a pulse train) drives the even harmonics and a
    static offset too, so none is left out; the base does not move.
    """

    def __init__(self, model: Model, values: Mapping[str, Any], dof: str, F_h: np.ndarray) -> None:
        super().__init__(model, values, 0.0, 1)
        F_h = np.asarray(F_h, dtype=complex)
        if F_h.ndim != 1 or not 2 <= F_h.size <= MAX_FORCED_HARMONIC + 1:
            raise AvgloveError(
                f"a periodic force needs its mean and 1 to {MAX_FORCED_HARMONIC} harmonics; got {F_h.size - 1}"
            )
        self.H = F_h.size - 1
        self.h = np.arange(self.H + 1)
        samples = 8
        while samples <= 4 * self.H:
            samples *= 2
        theta = 2 * np.pi * np.arange(samples) / samples
        ht = np.outer(theta, self.h)
        self.Gamma = np.hstack([np.cos(ht), -np.sin(ht)])
        self.P = 2.0 / samples * self.Gamma.T
        self.P[0] *= 0.5  # the mean is the plain average of the samples
        self.F = np.zeros((self.h.size, self.n), dtype=complex)
        self.F[:, model.index(dof)] = F_h
        self.scale = 1.0

    def residual(self, y: np.ndarray, w: float) -> np.ndarray:
        F = self.scale * self.F
        return super().residual(y, w) - np.concatenate([F.real.ravel(), F.imag.ravel()])

    def converged(self, y: np.ndarray, w: float, step: float, tol: float) -> bool:
        force = self.scale * np.linalg.norm(self.F) + 1e-300
        return bool(
            np.linalg.norm(self.residual(y, w)) < 1e-10 * force or step < tol * max(1e-300, np.linalg.norm(y))
        )

    def linear(self, w: float) -> np.ndarray:
        """The unknowns of the linear model's response (the cubic springs left out)."""
        X = np.linalg.solve(self._dynamic(w), (self.scale * self.F)[..., None])[..., 0]
        return self.unknowns(X)


@dataclass(frozen=True, eq=False)
class ForcedBalance:
    """The periodic response of a nonlinear model to a periodic force, by harmonic balance.

    Attributes
    ----------
    model : Model
        The model solved.
    frequency_hz : float
        The force's fundamental frequency (Hz).
    X_h : ndarray, complex, shape (H + 1, n)
        The mean (row 0) and harmonics ``1 .. H`` of every DOF (m): ``x = Re sum_h X_h e^{i h omega t}``.
    residual : float
        The balance's residual norm, relative to the force's.
    steps : int
        Steps of the continuation in the force's level (1 where Newton converged from the linear response).

    Examples
    --------
    See :func:`forced_balance`.
    """

    model: Model
    frequency_hz: float
    X_h: np.ndarray
    residual: float
    steps: int

    def dof(self, name: str) -> np.ndarray:
        """The harmonics ``0 .. H`` of one DOF or output (m)."""
        return self.X_h[:, self.model.index(name)]


def forced_balance(
    model: Model,
    values: Mapping[str, Any],
    f_hz: float,
    F_h: np.ndarray,
    *,
    dof: str = "tool",
    tol: float = 1e-12,
) -> ForcedBalance:
    """Harmonic balance of a model with cubic springs under a periodic force ``Re sum_h F_h e^{i h omega t}``.

    Newton from the linear response; where that fails, the force's level is carried up from 1% in
    steps, each started from the last (continuation in the level). The solution is the one reached
    that way; other periodic responses a hardening spring may have at the same force are not
    searched for.

    Parameters
    ----------
    model : Model
        A model whose DOFs are tied to the ground (no base motion), with cubic springs.
    values : mapping
        Its scalar parameter values.
    f_hz : float
        The force's fundamental frequency (Hz), > 0.
    F_h : array_like, complex, shape (H + 1,)
        The force's mean (``F_h[0]``, real) and harmonics ``1 .. H`` (N), H at most
        :data:`MAX_FORCED_HARMONIC`.
    dof : str, default "tool"
        The DOF or output the force acts on.
    tol : float
        Newton's step tolerance, relative to the solution.

    Returns
    -------
    ForcedBalance

    Examples
    --------
    A Duffing oscillator ``m x'' + c x' + k x + k3 x^3 = F cos(omega t)`` at one harmonic: the balance
    ``(k - m w^2 + i w c) X + (3/4) k3 |X|^2 X = F`` holds for the fundamental of the solution.

    >>> import numpy as np
    >>> from avglove import GROUND, Dof, Model, SpringDamper
    >>> from avglove.core.model import CubicSpring
    >>> duffing = Model("Duffing", [Dof("x", "m")], [SpringDamper(GROUND, "x", k="k", c="c"),
    ...                                               CubicSpring(GROUND, "x", k_nl="k3")])
    >>> values = {"m": 1.0, "k": 100.0, "c": 2.0, "k3": 1e4}
    >>> r = forced_balance(duffing, values, 1.0, [0.0, 1.0], dof="x")
    >>> X, w = r.dof("x")[1], 2 * np.pi
    >>> bool(abs((100 - w**2 + 2j * w) * X + 0.75 * 1e4 * abs(X) ** 2 * X - 1.0) < 1e-10)
    True
    """
    frequency = float(f_hz)
    if not (np.isfinite(frequency) and frequency > 0):
        raise AvgloveError(f"f_hz = {f_hz!r} must be finite and > 0 Hz")
    balance = _ForcedBalance(model, values, dof, np.asarray(F_h))
    w = 2 * np.pi * frequency
    y, _, _, ok = _newton(balance, balance.linear(w), w, None, None, tol, 50)
    steps = 1
    if not ok:
        y = None
        levels = np.geomspace(1e-2, 1.0, 25)
        for level in levels:
            balance.scale = level
            guess = balance.linear(w) if y is None else y
            y, _, _, ok = _newton(balance, guess, w, None, None, tol, 50)
            if not ok:
                raise AvgloveError(
                    f"harmonic balance under the periodic force did not converge at {frequency:.6g} Hz: carried "
                    f"up from 1% of the force it stopped at {100 * level:.3g}% (a fold in the level, or too "
                    "strong a nonlinearity)"
                )
        steps = levels.size
    residual = float(np.linalg.norm(balance.residual(y, w)) / max(np.linalg.norm(balance.F), 1e-300))
    return ForcedBalance(
        model=model, frequency_hz=frequency, X_h=balance.harmonics_of(y), residual=residual, steps=steps
    )
