"""The time-domain check of a balanced state: the full nonlinear equations integrated to a settled
periodic response and its harmonics."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from ...core.model import Model
from ...errors import AvgloveError
from .harmonics import _Balance

__all__ = ["PeriodicState", "periodic_steady_state", "time_steady_state"]


@dataclass(frozen=True, eq=False)
class PeriodicState:
    """The settled response of a time integration, as harmonics.

    Attributes
    ----------
    harmonics : ndarray of int
        ``1, 2, .., H``.
    X_h : ndarray, complex, shape (H, n)
        Each harmonic's complex amplitude over the last window (m).
    drift : float
        The largest change of any harmonic between the two last windows,
        relative to the largest amplitude: how far from steady the response was.

    Examples
    --------
    See :func:`periodic_steady_state`.
    """

    harmonics: np.ndarray
    X_h: np.ndarray
    drift: float

    @property
    def fundamental(self) -> np.ndarray:
        return self.X_h[0]


def periodic_steady_state(
    model: Model,
    values: Mapping[str, Any],
    omega_rad_s: float,
    Z_0: float,
    X_h: np.ndarray,
    *,
    settle_periods: int = 60,
    measure_periods: int = 10,
    harmonics: int = 9,
    perturbation: np.ndarray | None = None,
    rtol: float = 1e-9,
    atol: float = 1e-12,
) -> PeriodicState:
    """Integrate the nonlinear equations from a balanced state; return the harmonics of the settled response.

    The start is ``x(0) = Re sum X_h``, ``x'(0) = Re sum i h omega X_h`` over the
    odd harmonics given (plus ``perturbation``, a ``(2 n,)`` state offset).
    After ``settle_periods`` the harmonics ``1 .. harmonics`` are measured by
    Fourier projection over two consecutive windows of ``measure_periods``
    each (DOP853); their difference is the ``drift``.

    Parameters
    ----------
    model, values : Model, mapping
        The model and its scalar parameter values.
    omega_rad_s : float
        The excitation frequency (rad/s).
    Z_0 : float
        Base displacement amplitude (m).
    X_h : ndarray, complex, shape (nh, n) or (n,)
        The start: odd harmonics ``1, 3, ..`` (or the fundamental) of a balanced solution (m).
    settle_periods, measure_periods : int
        Periods integrated before measuring, and the length of each window.
    harmonics : int
        The highest harmonic measured.
    perturbation : ndarray, shape (2 n,), optional
        Added to the start state ``[x, x']``.
    rtol, atol : float
        DOP853's tolerances.

    Returns
    -------
    PeriodicState

    Examples
    --------
    A linear oscillator started on its steady state stays there:

    >>> import numpy as np
    >>> from avglove.core.model import BASE, Dof, Model, SpringDamper
    >>> one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    >>> values = {"m": 1.0, "k": 100.0, "c": 2.0}
    >>> X = np.array([[(100.0 + 10j) / (100.0 - 25.0 + 10j)]])  # (k + i w c) / (k - m w^2 + i w c)
    >>> s = periodic_steady_state(one, values, 5.0, 1.0, X, settle_periods=5, measure_periods=2)
    >>> bool(abs(s.fundamental[0] / X[0, 0] - 1) < 1e-6 and s.drift < 1e-6)
    True
    """
    X_h = np.atleast_2d(np.asarray(X_h, dtype=complex))
    odd = np.arange(1, 2 * X_h.shape[0], 2)
    system = model.assemble(values)
    balance = _Balance(model, values, Z_0)
    n = model.n_dof
    Minv = np.linalg.inv(system.M)
    w = float(omega_rad_s)

    def rhs(t: float, s: np.ndarray) -> np.ndarray:
        x, v = s[:n], s[n:]
        z = Z_0 * np.cos(w * t)
        dz = -Z_0 * w * np.sin(w * t)
        ddz = -Z_0 * w * w * np.cos(w * t)
        force = system.k_base * z + system.c_base * dz + system.m_base * ddz - system.K @ x - system.C @ v
        if balance.k.size:
            u = balance.B @ x - balance.base * z
            force -= (balance.k * u**3) @ balance.B
        return np.concatenate([v, Minv @ force])

    period = 2 * np.pi / w
    t0 = settle_periods * period
    t1 = (settle_periods + 2 * measure_periods) * period
    per = 64 * max(1, harmonics)
    t_eval = np.linspace(t0, t1, 2 * per * measure_periods + 1)
    s0 = np.concatenate([np.real(np.sum(X_h, axis=0)), np.real(np.sum(1j * w * odd[:, None] * X_h, axis=0))])
    if perturbation is not None:
        s0 = s0 + np.asarray(perturbation, dtype=float)
    sol = solve_ivp(rhs, (0.0, t1), s0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol)
    if not sol.success:  # pragma: no cover
        raise AvgloveError(f"solve_ivp failed: {sol.message}")
    h = np.arange(1, harmonics + 1)
    windows = []
    for k in range(2):
        part = slice(k * per * measure_periods, (k + 1) * per * measure_periods)
        x, t = sol.y[:n, part], t_eval[part]
        windows.append(2 * np.mean(x[None] * np.exp(-1j * np.outer(h, w * t))[:, None, :], axis=2))
    size = max(np.max(np.abs(windows[1])), 1e-300)
    return PeriodicState(
        harmonics=h, X_h=windows[1], drift=float(np.max(np.abs(windows[1] - windows[0])) / size)
    )


def time_steady_state(
    model: Model,
    values: Mapping[str, Any],
    omega_rad_s: float,
    Z_0: float,
    X0: np.ndarray,
    *,
    settle_periods: int = 60,
    measure_periods: int = 10,
    rtol: float = 1e-9,
    atol: float = 1e-12,
) -> np.ndarray:
    """Integrate the nonlinear equations from a balanced state; return the settled fundamental ``(n,)``.

    Parameters
    ----------
    model, values : Model, mapping
        The model and its scalar parameter values.
    omega_rad_s : float
        The excitation frequency (rad/s).
    Z_0 : float
        Base displacement amplitude (m).
    X0 : ndarray, complex, shape (n,) or (nh, n)
        The fundamental or the odd harmonics of the start (m).
    settle_periods, measure_periods, rtol, atol
        As for :func:`periodic_steady_state`.

    Returns
    -------
    ndarray, complex, shape (n,)
        The settled fundamental (m).

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.core.model import BASE, Dof, Model, SpringDamper
    >>> one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    >>> X = np.array([(100.0 + 10j) / (100.0 - 25.0 + 10j)])
    >>> x = time_steady_state(one, {"m": 1.0, "k": 100.0, "c": 2.0}, 5.0, 1.0, X, settle_periods=5)
    >>> bool(abs(x[0] / X[0] - 1) < 1e-6)
    True
    """
    return periodic_steady_state(
        model,
        values,
        omega_rad_s,
        Z_0,
        X0,
        settle_periods=settle_periods,
        measure_periods=measure_periods,
        harmonics=1,
        rtol=rtol,
        atol=atol,
    ).fundamental
