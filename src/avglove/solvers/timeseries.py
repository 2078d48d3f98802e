"""Time simulation of an assembled model under an arbitrary sampled base motion.

The equations ``M x'' + C x' + K x = m_b z'' + c_b z' + k_b z`` are put in a
state space whose input is ``z`` itself, with no derivative of the input:
with ``x = y + beta_0 z`` (``beta_0 = M^-1 m_b``) and ``y' = q + beta_1 z``
(``beta_1 = M^-1 (c_b - C beta_0)``),

.. math::

    \\begin{bmatrix} y \\\\ q \\end{bmatrix}' =
    \\begin{bmatrix} 0 & I \\\\ -M^{-1}K & -M^{-1}C \\end{bmatrix}
    \\begin{bmatrix} y \\\\ q \\end{bmatrix} +
    \\begin{bmatrix} \\beta_1 \\\\ M^{-1}(k_b - K\\beta_0 - C\\beta_1) \\end{bmatrix} z,
    \\qquad x = y + \\beta_0 z.

Because the system is linear and time-invariant, the same state space maps a
base *velocity* to DOF velocities and a base *acceleration* to DOF
accelerations (differentiation commutes with it), so a measured acceleration
record is simulated directly, from rest, without integrating or
differentiating it.

Discretization is exact for the chosen hold, as in :func:`scipy.signal.lsim`:
the matrix exponential of the augmented matrix gives ``A_d`` and the input
matrices of a zero-order hold (input constant over a sample) or first-order
hold (input linear between samples, the default). The recursion is run in
the modal coordinates of ``A_d``, one :func:`scipy.signal.lfilter` per mode,
so a million samples take milliseconds. :func:`simulate_ivp` integrates the
same equations with :func:`scipy.integrate.solve_ivp` as the cross-check.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import linalg, signal
from scipy.integrate import solve_ivp

from ..core.checks import as_positive_float
from ..core.model import LinearSystem, Model
from ..errors import AvgloveError
from ..results import TabularResult
from .time import check_ivp_method

__all__ = [
    "StateSpace",
    "state_space",
    "TimeResponse",
    "simulate",
    "simulate_ivp",
    "as_uniform_time",
]

_KINDS = ("displacement", "velocity", "acceleration")
_HOLDS = ("foh", "zoh")


@dataclass(frozen=True, eq=False)
class StateSpace:
    """Base-input state space ``s' = A s + B u``, DOF motion ``x = C s + D u``.

    ``A`` is (2n, 2n); ``B`` (2n,); ``C`` (n, 2n); ``D`` (n,).

    Attributes
    ----------
    model : Model
        The model.
    A, B, C, D : ndarray
        The matrices.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, UNGLOVED
    >>> ss = state_space(UNGLOVED.assemble(GEL_GLOVE))
    >>> ss.A.shape, ss.D.shape
    ((8, 8), (4,))
    """

    model: Model
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray


def state_space(system: LinearSystem) -> StateSpace:
    """Return the base-input state space of an unbatched system (see the module docstring).

    Parameters
    ----------
    system : LinearSystem
        An unbatched assembled system.

    Returns
    -------
    StateSpace
        Its matrices.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> ss = state_space(GLOVED.assemble(GEL_GLOVE))
    >>> ss.A.shape, ss.B.shape, ss.C.shape
    ((12, 12), (12,), (6, 12))
    """
    if system.batch_shape != ():
        raise AvgloveError(f"a time simulation needs one design; got a batch of shape {system.batch_shape}")
    n = system.n_dof
    M, C, K = system.M, system.C, system.K
    beta0 = np.linalg.solve(M, system.m_base)
    beta1 = np.linalg.solve(M, system.c_base - C @ beta0)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    B = np.concatenate([beta1, np.linalg.solve(M, system.k_base - K @ beta0 - C @ beta1)])
    Cout = np.hstack([np.eye(n), np.zeros((n, n))])
    return StateSpace(model=system.model, A=A, B=B, C=Cout, D=beta0)


@dataclass(frozen=True, eq=False)
class TimeResponse(TabularResult):
    """Sampled response of every DOF to a sampled base motion.

    Attributes
    ----------
    model : Model
    t_s : ndarray, shape (T,)
        Sample times (s).
    base : ndarray, shape (T,)
        The base motion samples (input).
    x : ndarray, shape (T, n)
        DOF motion of the same kind as the input.
    kind : str
        ``"displacement"`` (m), ``"velocity"`` (m/s) or ``"acceleration"`` (m/s^2).
    method : str
        ``"foh"``, ``"zoh"`` or the ``solve_ivp`` method.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> r = simulate(GLOVED.assemble(GEL_GLOVE), np.zeros(64), fs_hz=1024.0)
    >>> r.x.shape, r.kind
    ((64, 6), 'acceleration')
    """

    model: Model
    t_s: np.ndarray
    base: np.ndarray
    x: np.ndarray
    kind: str
    method: str

    @property
    def fs_hz(self) -> float:
        """Sample rate (Hz)."""
        return float(1.0 / (self.t_s[1] - self.t_s[0]))

    def dof(self, name: str) -> np.ndarray:
        """Samples of one DOF or named output (``"palm"``, ``"finger"``)."""
        return self.x[:, self.model.index(name)]

    def columns(self) -> dict[str, np.ndarray]:
        out = {"t_s": self.t_s, "base": self.base}
        out.update({name: self.x[:, i] for i, name in enumerate(self.model.dof_names)})
        return out


def as_uniform_time(t_s: Any = None, fs_hz: Any = None, n: int | None = None) -> np.ndarray:
    """Return uniformly spaced sample times from ``t_s`` or from ``fs_hz`` and ``n``.

    Parameters
    ----------
    t_s : array_like, optional
        Sample times (s).
    fs_hz : float, optional
        Sample rate (Hz), with ``n``.
    n : int, optional
        Number of samples.

    Returns
    -------
    ndarray
        The times (s), from 0 when built from ``fs_hz``.

    Raises
    ------
    AvgloveError
        If the times are not finite, not increasing or not uniformly spaced
        (to 1e-6 of a step), or neither form is given.

    Examples
    --------
    >>> as_uniform_time(fs_hz=4.0, n=3)
    array([0.  , 0.25, 0.5 ])
    """
    if t_s is None:
        if fs_hz is None or n is None:
            raise AvgloveError("give the sample times t_s, or the sample rate fs_hz")
        fs = as_positive_float(fs_hz, "fs_hz")
        return np.arange(int(n)) / fs
    t = np.asarray(t_s, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise AvgloveError(f"time must be a 1-D list of at least 2 samples; got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise AvgloveError("time has NaN or infinite samples")
    steps = np.diff(t)
    if np.any(steps <= 0):
        i = int(np.argmax(steps <= 0))
        raise AvgloveError(
            f"time is not increasing: t[{i + 1}] = {float(t[i + 1]):.10g} after t[{i}] = {float(t[i]):.10g}"
        )
    dt = (t[-1] - t[0]) / (t.size - 1)
    if np.max(np.abs(steps - dt)) > 1e-6 * dt:
        i = int(np.argmax(np.abs(steps - dt)))
        raise AvgloveError(
            f"time is not uniformly spaced: step {i} is {float(steps[i]):.10g} s, the mean step is {float(dt):.10g} s"
        )
    return t


def _check_kind(kind: str) -> None:
    if kind not in _KINDS:
        raise AvgloveError(f"kind = {kind!r} is not allowed; allowed: {', '.join(_KINDS)}")


def _record(u: Any, t_s: Any, fs_hz: Any) -> tuple[np.ndarray, np.ndarray]:
    samples = _check_samples(u, "base motion")
    t = as_uniform_time(t_s, fs_hz, samples.size)
    if t.size != samples.size:
        raise AvgloveError(f"base motion has {samples.size} samples but time has {t.size}")
    return samples, t


def _check_samples(u: Any, name: str) -> np.ndarray:
    values = np.asarray(u, dtype=float)
    if values.ndim != 1 or values.size < 2:
        raise AvgloveError(f"{name} must be a 1-D record of at least 2 samples; got shape {values.shape}")
    if not np.all(np.isfinite(values)):
        i = int(np.argmax(~np.isfinite(values)))
        raise AvgloveError(f"{name} has a NaN or infinite sample at index {i}: {float(values[i])}")
    return values


def _discretize(ss: StateSpace, dt: float, hold: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``A_d, B_0, B_1`` with ``s[k+1] = A_d s[k] + B_0 u[k] + B_1 u[k+1]`` (exact for the hold)."""
    n = ss.A.shape[0]
    if hold == "zoh":
        block = np.zeros((n + 1, n + 1))
        block[:n, :n] = ss.A * dt
        block[:n, n] = ss.B * dt
        E = linalg.expm(block)
        return E[:n, :n], E[:n, n], np.zeros(n)
    block = np.zeros((n + 2, n + 2))
    block[:n, :n] = ss.A * dt
    block[:n, n] = ss.B * dt
    block[n, n + 1] = 1.0
    E = linalg.expm(block)
    B1 = E[:n, n + 1]
    return E[:n, :n], E[:n, n] - B1, B1


def _propagate(
    Ad: np.ndarray, B0: np.ndarray, B1: np.ndarray, u: np.ndarray, s0: np.ndarray, C: np.ndarray
) -> np.ndarray:
    """Run ``s[k+1] = A_d s[k] + B_0 u[k] + B_1 u[k+1]`` from ``s0``; return ``C s``, shape (T, p).

    In modal coordinates of ``A_d`` each mode is a first-order filter
    (:func:`scipy.signal.lfilter`); of a complex-conjugate pair only one is run
    and counted twice (``A_d`` is real). A defective ``A_d`` falls back to the
    plain recursion.
    """
    eigenvalues, V = np.linalg.eig(Ad)
    if np.linalg.cond(V) < 1e8:
        keep = eigenvalues.imag >= 0
        weight = np.where(eigenvalues.imag > 0, 2.0, 1.0)[keep]
        Vinv = np.linalg.inv(V)[keep]
        g0, g1, m0 = Vinv @ B0, Vinv @ B1, Vinv @ s0
        modes = np.empty((int(keep.sum()), u.size), dtype=complex)
        for i, lam in enumerate(eigenvalues[keep]):
            zi = np.array([m0[i] - g1[i] * u[0]])
            modes[i], _ = signal.lfilter([g1[i], g0[i]], [1.0, -lam], u, zi=zi)
        return ((C @ V[:, keep]) * weight @ modes).real.T
    states = np.empty((u.size, s0.size))
    states[0] = s0
    for k in range(u.size - 1):
        states[k + 1] = Ad @ states[k] + B0 * u[k] + B1 * u[k + 1]
    return states @ C.T


def simulate(
    system: LinearSystem,
    u: Any,
    *,
    t_s: Any = None,
    fs_hz: float | None = None,
    kind: str = "acceleration",
    hold: str = "foh",
) -> TimeResponse:
    """Simulate every DOF under a sampled base motion, from rest, by exact discretization.

    Parameters
    ----------
    system : LinearSystem
        An unbatched assembled model.
    u : array_like, shape (T,)
        Base motion samples: displacement (m), velocity (m/s) or acceleration (m/s^2).
    t_s : array_like, shape (T,), optional
        Uniform sample times (s); or give ``fs_hz``.
    fs_hz : float, optional
        Sample rate (Hz) when ``t_s`` is not given.
    kind : {"acceleration", "velocity", "displacement"}
        What ``u`` is; the response is the same kind.
    hold : {"foh", "zoh"}
        Input between samples: linear (first-order hold) or constant.

    Returns
    -------
    TimeResponse

    Examples
    --------
    A constant base displacement is reached statically by the handle:

    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, UNGLOVED
    >>> r = simulate(UNGLOVED.assemble(GEL_GLOVE), np.ones(20001), fs_hz=1000.0, kind="displacement")
    >>> r.x.shape
    (20001, 4)
    """
    _check_kind(kind)
    if hold not in _HOLDS:
        raise AvgloveError(f"hold = {hold!r} is not allowed; allowed: 'foh', 'zoh'")
    samples, t = _record(u, t_s, fs_hz)
    ss = state_space(system)
    dt = float((t[-1] - t[0]) / (t.size - 1))
    Ad, B0, B1 = _discretize(ss, dt, hold)
    x = _propagate(Ad, B0, B1, samples, np.zeros(ss.A.shape[0]), ss.C) + np.outer(samples, ss.D)
    return TimeResponse(model=system.model, t_s=t, base=samples, x=x, kind=kind, method=hold)


def simulate_ivp(
    system: LinearSystem,
    u: Any,
    *,
    t_s: Any = None,
    fs_hz: float | None = None,
    kind: str = "acceleration",
    method: str = "RK45",
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> TimeResponse:
    """Integrate the same state space with :func:`scipy.integrate.solve_ivp` (the cross-check).

    The input is linear between samples (as ``hold="foh"``); each sample
    interval is integrated on its own so the integrator never steps across a
    kink of the input. Slow: use it on short records.

    Parameters
    ----------
    system : LinearSystem
        An unbatched assembled system.
    u : array_like, shape (T,)
        The base motion samples.
    t_s : array_like, optional
        Their times (s); or ``fs_hz``.
    fs_hz : float, optional
        Their sample rate (Hz).
    kind : {"acceleration", "velocity", "displacement"}
        What ``u`` is; the response is the same kind.
    method : str, default "RK45"
        The :func:`scipy.integrate.solve_ivp` method.
    rtol, atol : float
        Its tolerances.

    Returns
    -------
    TimeResponse
        Every DOF's motion at the sample times.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, UNGLOVED
    >>> system = UNGLOVED.assemble(GEL_GLOVE)
    >>> u = np.sin(2 * np.pi * 20.0 * np.arange(32) / 1024.0)
    >>> exact, ivp = simulate(system, u, fs_hz=1024.0), simulate_ivp(system, u, fs_hz=1024.0)
    >>> bool(np.max(np.abs(exact.x - ivp.x)) < 1e-8 * np.max(np.abs(exact.x)))
    True
    """
    _check_kind(kind)
    check_ivp_method(method)
    samples, t = _record(u, t_s, fs_hz)
    ss = state_space(system)
    A, B = ss.A, ss.B

    states = np.zeros((t.size, A.shape[0]))
    for k in range(t.size - 1):
        t0, t1, u0, u1 = t[k], t[k + 1], samples[k], samples[k + 1]
        slope = (u1 - u0) / (t1 - t0)

        def rhs(
            time: float, s: np.ndarray, t0: float = t0, u0: float = u0, slope: float = slope
        ) -> np.ndarray:
            return A @ s + B * (u0 + slope * (time - t0))

        step = solve_ivp(rhs, (t0, t1), states[k], method=method, rtol=rtol, atol=atol)
        states[k + 1] = step.y[:, -1]
    x = states @ ss.C.T + np.outer(samples, ss.D)
    return TimeResponse(model=system.model, t_s=t, base=samples, x=x, kind=kind, method=method)
