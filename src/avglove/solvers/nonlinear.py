"""Harmonic balance with arclength continuation for models with cubic springs, and its time-domain check.

For base motion ``z = Z_0 cos(omega t)`` each DOF is sought as
``x = Re(X e^{i omega t})`` (the fundamental only). A cubic spring
``k_nl u^3`` on the relative motion ``u = Re(U e^{i omega t})`` of its two
ends contributes its fundamental, ``(3/4) k_nl |U|^2 U``, so the balance is

``(K - omega^2 M + i omega C) X + G(X) = Z_0 (k_b + i omega c_b - omega^2 m_b)``.

:func:`continue_branch` follows its solutions ``(X, omega)`` with
pseudo-arclength continuation (tangent predictor, Newton corrector on the
augmented system with the analytic Jacobian, adaptive step), so the branch
is followed through folds, where the amplitude has several values at one
frequency. :func:`time_steady_state` integrates the full nonlinear equations
with :func:`scipy.integrate.solve_ivp` from a harmonic-balance state and
returns the fundamental amplitude of the settled response, the check.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from ..core.model import BASE, Model
from ..errors import AvgloveError
from ..results import TabularResult

__all__ = ["HBBranch", "continue_branch", "time_steady_state", "hb_residual"]


@dataclass(frozen=True)
class _Cubic:
    i: int
    j: int | None  # None: ground
    to_base: bool
    k: float


def _cubics(model: Model, values: Mapping[str, Any]) -> list[_Cubic]:
    names = model.dof_names
    out = []
    for link in model.nonlinear_links:
        k = float(sum(float(values[s]) for s in link.k_nl))
        ends = [e for e in (link.a, link.b)]
        dofs = [names.index(e) for e in ends if e in names]
        other = [e for e in ends if e not in names]
        if len(dofs) == 2:
            out.append(_Cubic(dofs[0], dofs[1], False, k))
        else:
            out.append(_Cubic(dofs[0], None, other[0] == BASE, k))
    return out


class _Balance:
    """Residual and Jacobian of the harmonic balance in real unknowns ``[Re X, Im X]``."""

    def __init__(self, model: Model, values: Mapping[str, Any], Z_0: float) -> None:
        used = set(model.symbols) | {s for link in model.nonlinear_links for s in link.k_nl}
        if any(np.ndim(values[s]) for s in used):
            raise AvgloveError("harmonic balance needs one design (scalar parameter values)")
        self.system = model.assemble(values)
        self.cubics = _cubics(model, values)
        self.n = model.n_dof
        self.Z_0 = float(Z_0)

    def linear(self, w: float) -> tuple[np.ndarray, np.ndarray]:
        s = self.system
        D = s.K - w**2 * s.M + 1j * w * s.C
        F = self.Z_0 * (s.k_base + 1j * w * s.c_base - w**2 * s.m_base)
        return D, F

    def residual(self, y: np.ndarray, w: float) -> np.ndarray:
        n = self.n
        X = y[:n] + 1j * y[n:]
        D, F = self.linear(w)
        R = D @ X - F
        for c in self.cubics:
            U = X[c.i] - (X[c.j] if c.j is not None else (self.Z_0 if c.to_base else 0.0))
            f = 0.75 * c.k * abs(U) ** 2 * U
            R[c.i] += f
            if c.j is not None:
                R[c.j] -= f
        return np.concatenate([R.real, R.imag])

    def jacobian(self, y: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
        """``dR/dy`` (2n, 2n) and ``dR/domega`` (2n,)."""
        n = self.n
        D, _ = self.linear(w)
        J = np.block([[D.real, -D.imag], [D.imag, D.real]])
        X = y[:n] + 1j * y[n:]
        for c in self.cubics:
            U = X[c.i] - (X[c.j] if c.j is not None else (self.Z_0 if c.to_base else 0.0))
            a, b = U.real, U.imag
            q = 0.75 * c.k
            dfa = q * np.array([3 * a * a + b * b, 2 * a * b])  # d(Re f, Im f)/da
            dfb = q * np.array([2 * a * b, a * a + 3 * b * b])  # d(Re f, Im f)/db
            for row, sign_r in ((c.i, 1.0), (c.j, -1.0)):
                if row is None:
                    continue
                for col, sign_c in ((c.i, 1.0), (c.j, -1.0)):
                    if col is None:
                        continue
                    s = sign_r * sign_c
                    J[row, col] += s * dfa[0]
                    J[row, col + n] += s * dfb[0]
                    J[row + n, col] += s * dfa[1]
                    J[row + n, col + n] += s * dfb[1]
        h = 1e-7 * max(1.0, w)
        dw = (self.residual(y, w + h) - self.residual(y, w - h)) / (2 * h)
        return J, dw


def hb_residual(model: Model, values: Mapping[str, Any], X: np.ndarray, omega_rad_s: float, Z_0: float) -> np.ndarray:
    """The complex harmonic-balance residual of a solution ``X`` (for checks)."""
    balance = _Balance(model, values, Z_0)
    r = balance.residual(np.concatenate([X.real, X.imag]), omega_rad_s)
    return r[: model.n_dof] + 1j * r[model.n_dof:]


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
    """

    model: Model
    omega_rad_s: np.ndarray
    X: np.ndarray
    Z_0: float
    folds: np.ndarray

    @property
    def frequency_hz(self) -> np.ndarray:
        return self.omega_rad_s / (2 * np.pi)

    def amplitude(self, dof: str) -> np.ndarray:
        """``|X|`` of one DOF or output along the branch (m)."""
        return np.abs(self.X[:, self.model.index(dof)])

    def columns(self) -> dict[str, np.ndarray]:
        out = {"frequency_hz": self.frequency_hz}
        out.update({f"{d}_amplitude": np.abs(self.X[:, i]) for i, d in enumerate(self.model.dof_names)})
        return out


def _newton(balance: _Balance, y: np.ndarray, w: float, tangent: np.ndarray | None, anchor: np.ndarray | None,
            tol: float, max_iter: int) -> tuple[np.ndarray, float, int, bool]:
    for it in range(1, max_iter + 1):
        R = balance.residual(y, w)
        J, dw = balance.jacobian(y, w)
        if tangent is None:
            delta = np.linalg.solve(J, -R)
            y = y + delta
            step = np.linalg.norm(delta)
        else:
            A = np.vstack([np.column_stack([J, dw]), tangent])
            rhs = -np.concatenate([R, [tangent @ (np.concatenate([y, [w]]) - anchor)]])
            delta = np.linalg.solve(A, rhs)
            y, w = y + delta[:-1], w + delta[-1]
            step = np.linalg.norm(delta)
        force = np.linalg.norm(balance.linear(w)[1]) + 1e-300
        if np.linalg.norm(balance.residual(y, w)) < 1e-10 * force or step < tol * max(1e-300, np.linalg.norm(y)):
            return y, w, it, True
    return y, w, max_iter, False


def continue_branch(
    model: Model,
    values: Mapping[str, Any],
    f_start_hz: float,
    f_stop_hz: float,
    Z_0: float = 1.0,
    *,
    step: float = 0.01,
    max_step: float = 0.03,
    max_points: int = 5000,
    tol: float = 1e-10,
) -> HBBranch:
    """Follow the harmonic-balance branch from ``f_start_hz`` to ``f_stop_hz`` (pseudo-arclength).

    Parameters
    ----------
    model : Model
        A model with cubic springs (a linear model gives its linear response).
    values : mapping
        Scalar parameter values, including ``k_nl``.
    f_start_hz, f_stop_hz : float
        Frequency range (Hz); the branch starts at the lower end.
    Z_0 : float
        Base displacement amplitude (m).
    step, max_step : float
        Initial and largest arclength step, relative to the scaled unknowns
        (amplitudes by their starting size, frequency by the range).
    max_points : int
        Safety limit on the number of points.

    Returns
    -------
    HBBranch

    Raises
    ------
    AvgloveError
        If the start does not converge, the continuation stalls, turns back
        below half the start frequency, or uses ``max_points`` before ``f_stop_hz``.
    """
    if not (0 < f_start_hz < f_stop_hz):
        raise AvgloveError(f"frequencies ({f_start_hz!r}, {f_stop_hz!r}) Hz: need 0 < start < stop")
    balance = _Balance(model, values, Z_0)
    w0, w1 = 2 * np.pi * f_start_hz, 2 * np.pi * f_stop_hz
    D, F = balance.linear(w0)
    X = np.linalg.solve(D, F)
    y, w, _, ok = _newton(balance, np.concatenate([X.real, X.imag]), w0, None, None, tol, 50)
    if not ok:
        raise AvgloveError(f"harmonic balance did not converge at the start frequency {f_start_hz!r} Hz")
    # scale unknowns so that amplitude and frequency steps are comparable
    y_scale = max(np.max(np.abs(y)), 1e-12)
    w_scale = w1 - w0
    points_y, points_w = [y], [w]
    tangent_prev = None
    h = step
    while len(points_w) < max_points and w < w1:
        J, dw = balance.jacobian(y, w)
        A = np.column_stack([J / 1.0, dw])
        # tangent: null vector of [J, dw] in scaled variables
        S = np.concatenate([np.full(y.size, y_scale), [w_scale]])
        _, _, vt = np.linalg.svd(A * S)
        t = vt[-1] * S
        t = t / np.linalg.norm(t / S)
        if tangent_prev is None:
            if t[-1] < 0:
                t = -t
        elif (t / S) @ (tangent_prev / S) < 0:
            t = -t
        while True:
            anchor = np.concatenate([y, [w]]) + h * t
            guess_y, guess_w = anchor[:-1], anchor[-1]
            ty = (t / S**2)
            yn, wn, iterations, ok = _newton(balance, guess_y, guess_w, ty, anchor, tol, 12)
            if ok:
                break
            h /= 2
            if h < 1e-8:
                raise AvgloveError(f"continuation stalled near {w / (2 * np.pi):.6g} Hz")
        if not wn > 0.5 * w0:
            raise AvgloveError(f"the branch turns back below {f_start_hz!r} Hz (to {wn / (2 * np.pi):.4g} Hz): "
                               "start the range lower or narrow it")
        y, w = yn, wn
        points_y.append(y)
        points_w.append(w)
        tangent_prev = t
        h = min(h * (1.5 if iterations <= 3 else 1.0 if iterations <= 6 else 0.5), max_step)
    if w < w1:
        raise AvgloveError(f"continuation used its {max_points} points and stopped at {w / (2 * np.pi):.6g} Hz "
                           f"before {f_stop_hz!r} Hz: narrow the frequency range")
    Y = np.array(points_y)
    W = np.array(points_w)
    n = model.n_dof
    dW = np.diff(W)
    folds = np.flatnonzero(np.sign(dW[:-1]) * np.sign(dW[1:]) < 0) + 1
    return HBBranch(model=model, omega_rad_s=W, X=Y[:, :n] + 1j * Y[:, n:], Z_0=float(Z_0), folds=folds)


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
    """Integrate the nonlinear equations from ``x = Re(X0)``, ``x' = Re(i omega X0)``; return the fundamental.

    After ``settle_periods`` the complex fundamental amplitude of every DOF is
    measured over ``measure_periods`` by Fourier projection (DOP853).
    """
    system = model.assemble(values)
    cubics = _cubics(model, values)
    n = model.n_dof
    Minv = np.linalg.inv(system.M)
    w = float(omega_rad_s)

    def rhs(t: float, s: np.ndarray) -> np.ndarray:
        x, v = s[:n], s[n:]
        z = Z_0 * np.cos(w * t)
        dz = -Z_0 * w * np.sin(w * t)
        ddz = -Z_0 * w * w * np.cos(w * t)
        force = system.k_base * z + system.c_base * dz + system.m_base * ddz - system.K @ x - system.C @ v
        for c in cubics:
            u = x[c.i] - (x[c.j] if c.j is not None else (z if c.to_base else 0.0))
            g = c.k * u**3
            force[c.i] -= g
            if c.j is not None:
                force[c.j] += g
        return np.concatenate([v, Minv @ force])

    period = 2 * np.pi / w
    t0, t1 = settle_periods * period, (settle_periods + measure_periods) * period
    t_eval = np.linspace(t0, t1, 64 * measure_periods + 1)
    s0 = np.concatenate([X0.real, (1j * w * X0).real])
    sol = solve_ivp(rhs, (0.0, t1), s0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol)
    if not sol.success:  # pragma: no cover
        raise AvgloveError(f"solve_ivp failed: {sol.message}")
    x = sol.y[:n, :-1]
    t = t_eval[:-1]
    phase = np.exp(-1j * w * t)
    return 2 * np.mean(x * phase, axis=1)
