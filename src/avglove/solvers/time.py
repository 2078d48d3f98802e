"""Time integration of the equations of motion: the check of the harmonic solution (Fig. 4.1).

The first-order form of ``M x'' + C x' + K x = m_b z'' + c_b z' + k_b z`` with
state ``y = [x, x']`` is integrated by :func:`scipy.integrate.solve_ivp`, for a
harmonic base motion ``z = Z_0 cos(omega t)``, from the analytical steady state
at ``t = 0`` (so no transient is excited), and compared sample by sample with
the analytical solution ``A cos(omega t) + B sin(omega t)``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..core.checks import as_positive_float
from ..core.model import LinearSystem, Model
from ..errors import AvgloveError
from ..results import TabularResult
from .harmonic import harmonic_response

__all__ = ["TimeDomainCheck", "time_domain_check", "check_ivp_method", "IVP_METHODS", "integrate_forced"]

IVP_METHODS = ("RK45", "DOP853", "Radau", "BDF", "LSODA", "RK23")
"""The :func:`scipy.integrate.solve_ivp` methods accepted."""


@dataclass(frozen=True, eq=False)
class TimeDomainCheck(TabularResult):
    """Numerical and analytical time histories of a harmonically base-excited system.

    Attributes
    ----------
    model : Model
        The model that was integrated.
    t_s : ndarray, shape (T,)
        Sample times (s).
    numerical, analytical : ndarray, shape (T, n)
        Displacements (m) from ``solve_ivp`` and from the harmonic solution.
    omega_rad_s, Z_0 : float
        The excitation.
    method : str
        The ``solve_ivp`` method.
    rtol, atol : float
        Its tolerances.
    n_steps : int
        Number of right-hand-side evaluations ``solve_ivp`` made.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, GLOVED, time_domain_check
    >>> check = time_domain_check(GLOVED.assemble(GEL_GLOVE), 40.0)
    >>> check.relative_error("palm") < 1e-8
    True
    """

    model: Model
    t_s: np.ndarray
    numerical: np.ndarray
    analytical: np.ndarray
    omega_rad_s: float
    Z_0: float
    method: str
    rtol: float
    atol: float
    n_steps: int

    def dof(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Return (numerical, analytical) time history of one DOF or output."""
        i = self.model.index(name)
        return self.numerical[:, i], self.analytical[:, i]

    def relative_error(self, name: str) -> float:
        """Largest ``|numerical - analytical|`` over time, divided by the amplitude."""
        numerical, analytical = self.dof(name)
        amplitude = np.max(np.abs(analytical))
        return float(np.max(np.abs(numerical - analytical)) / amplitude)

    def columns(self) -> dict[str, np.ndarray]:
        """Flat columns ``t_s, <dof>_numerical, <dof>_analytical`` for every DOF."""
        out: dict[str, np.ndarray] = {"t_s": self.t_s}
        for i, name in enumerate(self.model.dof_names):
            out[f"{name}_numerical"] = self.numerical[:, i]
            out[f"{name}_analytical"] = self.analytical[:, i]
        return out


def check_ivp_method(method: str) -> None:
    """Raise naming ``method`` unless it is one of :data:`IVP_METHODS`.

    Parameters
    ----------
    method : str
        A :func:`scipy.integrate.solve_ivp` method name.

    Examples
    --------
    >>> check_ivp_method("DOP853")
    >>> check_ivp_method("Euler")
    Traceback (most recent call last):
    ...
    avglove.errors.AvgloveError: method = 'Euler' is not allowed; allowed: RK45, DOP853, Radau, BDF, LSODA, RK23
    """
    if method not in IVP_METHODS:
        raise AvgloveError(f"method = {method!r} is not allowed; allowed: {', '.join(IVP_METHODS)}")


def time_domain_check(
    system: LinearSystem,
    omega_rad_s: float = 40.0,
    Z_0: float = 1.0,
    *,
    n_periods: float = 10.0,
    samples_per_period: int = 64,
    method: str = "RK45",
    rtol: float = 1e-10,
    atol: float = 1e-10,
) -> TimeDomainCheck:
    """Integrate the harmonically base-excited system and compare with the harmonic solution.

    Parameters
    ----------
    system : LinearSystem
        An unbatched assembled system (``system.batch_shape == ()``).
    omega_rad_s : float, default 40.0
        Excitation frequency (rad/s); Fig. 4.1 uses 40 rad/s.
    Z_0 : float, default 1.0
        Base displacement amplitude (m).
    n_periods : float, default 10
        Length of the integration in excitation periods.
    samples_per_period : int, default 64
        Output samples per period (the integrator chooses its own steps).
    method : str, default "RK45"
        A :func:`scipy.integrate.solve_ivp` method; ``"RK45"`` is the
        Dormand-Prince pair of MATLAB's ``ode45`` used in the thesis.
    rtol, atol : float, default 1e-10
        Integration tolerances (Sec. 4.1).

    Returns
    -------
    TimeDomainCheck

    Examples
    --------
    >>> from avglove import GEL_GLOVE, UNGLOVED, time_domain_check
    >>> check = time_domain_check(UNGLOVED.assemble(GEL_GLOVE), n_periods=1)
    >>> check.relative_error("palm") < 1e-6
    True
    """
    if system.batch_shape != ():
        raise AvgloveError(f"time_domain_check needs one design; got a batch of shape {system.batch_shape}")
    check_ivp_method(method)
    omega = as_positive_float(omega_rad_s, "omega_rad_s")
    n_periods = as_positive_float(n_periods, "n_periods")
    rtol = as_positive_float(rtol, "rtol")
    atol = as_positive_float(atol, "atol")
    if int(samples_per_period) < 2:
        raise AvgloveError(f"samples_per_period = {samples_per_period!r} must be an integer >= 2")

    steady = harmonic_response(system, [omega / (2 * np.pi)], Z_0)
    n = system.n_dof
    period = 2 * np.pi / omega
    t_end = n_periods * period
    t = np.linspace(0.0, t_end, int(round(n_periods * int(samples_per_period))) + 1)

    Minv = np.linalg.inv(system.M)
    MK, MC = Minv @ system.K, Minv @ system.C
    bk, bc, bm = Minv @ system.k_base, Minv @ system.c_base, Minv @ system.m_base
    jac = np.block([[np.zeros((n, n)), np.eye(n)], [-MK, -MC]])

    def rhs(time: float, y: np.ndarray) -> np.ndarray:
        c, s = np.cos(omega * time), np.sin(omega * time)
        z, dz, ddz = Z_0 * c, -Z_0 * omega * s, -Z_0 * omega**2 * c
        x, v = y[:n], y[n:]
        return np.concatenate([v, bk * z + bc * dz + bm * ddz - MK @ x - MC @ v])

    x0 = steady.A[0]
    v0 = omega * steady.B[0]
    implicit = {"jac": jac} if method in ("Radau", "BDF", "LSODA") else {}
    solution = solve_ivp(
        rhs,
        (0.0, t_end),
        np.concatenate([x0, v0]),
        method=method,
        t_eval=t,
        rtol=rtol,
        atol=atol,
        **implicit,
    )
    if not solution.success:  # pragma: no cover - solve_ivp reports its own reason
        raise AvgloveError(f"solve_ivp failed: {solution.message}")
    analytical = steady.displacement(t)[0].T
    return TimeDomainCheck(
        model=system.model,
        t_s=t,
        numerical=solution.y[:n].T,
        analytical=analytical,
        omega_rad_s=omega,
        Z_0=float(Z_0),
        method=method,
        rtol=rtol,
        atol=atol,
        n_steps=int(solution.nfev),
    )


def integrate_forced(
    system: LinearSystem,
    dof: str,
    force: Callable[[np.ndarray], np.ndarray],
    t_s: np.ndarray,
    x0: np.ndarray,
    v0: np.ndarray,
    *,
    breakpoints: np.ndarray | None = None,
    method: str = "DOP853",
    rtol: float = 1e-11,
    atol: float = 1e-14,
    velocities: bool = False,
) -> np.ndarray:
    """Integrate ``M x'' + C x' + K x = e_dof F(t)`` from ``(x0, v0)`` at ``t_s[0]``; the displacements at ``t_s``.

    The integration restarts at each breakpoint (where the force jumps or kinks, such as the start
    and end of a blow), so that no step straddles one; within a piece the force is read strictly
    inside it (at most ``1e-9`` of the piece's length from its ends), so that a jump at a breakpoint
    is seen from the correct side.

    Parameters
    ----------
    system : LinearSystem
        One design (no batch axes).
    dof : str
        The DOF or output the force acts on.
    force : callable
        ``F(t)`` (N) for an array of times (s).
    t_s : ndarray, shape (T,)
        Increasing output times (s).
    x0, v0 : ndarray, shape (n,)
        The displacements (m) and velocities (m/s) at ``t_s[0]``.
    breakpoints : ndarray, optional
        Times (s) where the force is not smooth.
    method : str, default "DOP853"
        A :func:`scipy.integrate.solve_ivp` method.
    rtol, atol : float
        Its tolerances.
    velocities : bool, default False
        Return the velocities too.

    Returns
    -------
    ndarray, shape (T, n), or (T, 2 n) with ``velocities``
        The displacements (m), then the velocities (m/s).

    Examples
    --------
    A 1 N step on a 1 kg mass on a 100 N/m spring, from rest: ``x = (1 - cos 10 t) / 100``.

    >>> import numpy as np
    >>> from avglove import GROUND, Dof, Model, SpringDamper
    >>> one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(GROUND, "x", k="k")]).assemble({"m": 1.0, "k": 100.0})
    >>> t = np.linspace(0.0, 1.0, 5)
    >>> x = integrate_forced(one, "x", np.ones_like, t, np.zeros(1), np.zeros(1))
    >>> bool(np.allclose(x[:, 0], (1 - np.cos(10 * t)) / 100, atol=1e-12))
    True
    """
    if system.batch_shape != ():
        raise AvgloveError(f"integrate_forced needs one design; got a batch of shape {system.batch_shape}")
    check_ivp_method(method)
    t = np.asarray(t_s, dtype=float)
    n = system.n_dof
    Minv = np.linalg.inv(system.M)
    MK, MC = Minv @ system.K, Minv @ system.C
    push = Minv[:, system.model.index(dof)]

    def rhs(time: float, y: np.ndarray, inside: tuple[float, float]) -> np.ndarray:
        at = min(max(time, inside[0]), inside[1])  # the force's one-sided limits at a piece's ends
        return np.concatenate([y[n:], push * float(force(np.array([at]))[0]) - MK @ y[:n] - MC @ y[n:]])

    edges = np.unique(
        np.concatenate([[t[0], t[-1]], np.asarray(breakpoints if breakpoints is not None else [])])
    )
    edges = edges[(edges >= t[0]) & (edges <= t[-1])]
    width = 2 * n if velocities else n
    out = np.empty((t.size, width))
    state = np.concatenate([np.asarray(x0, dtype=float), np.asarray(v0, dtype=float)])
    for start, stop in zip(edges[:-1], edges[1:], strict=True):
        inside = (t >= start) & (t < stop)
        wanted = np.append(t[inside], stop)  # and the end of the piece, where the next one starts
        margin = 1e-9 * (stop - start)
        solution = solve_ivp(
            rhs,
            (start, stop),
            state,
            method=method,
            t_eval=wanted,
            rtol=rtol,
            atol=atol,
            args=((start + margin, stop - margin),),
        )
        if not solution.success:  # pragma: no cover - solve_ivp reports its own reason
            raise AvgloveError(f"solve_ivp failed: {solution.message}")
        out[inside] = solution.y[:width, :-1].T
        state = solution.y[:, -1]
    out[t == edges[-1]] = state[:width]
    return out
