"""Attractors of a model with cubic springs under harmonic base motion: time integration from many starts.

The harmonic balance finds the period-1 solutions of odd harmonics, and
Floquet multipliers say which are stable; it cannot see a response that
repeats only every ``k`` forcing periods (a subharmonic), one that breaks the
symmetry (even harmonics), one that never repeats, nor a solution curve that
no continuation reaches. :func:`settled_orbits` looks for them the way a
hand on the wheel meets them: it integrates the full nonlinear equations
from given states until the response repeats, and returns each end state as
an :class:`Orbit` (its period in forcing periods and its Fourier components
at the multiples of ``f / k``).

The integration is the classical fourth-order Runge-Kutta scheme with a fixed
step, an integer number of steps per forcing period, compiled by numba and run
in parallel over the starts. The step is the smaller of a period over
:data:`MIN_STEPS_PER_PERIOD` and ``STEP_REACH / |lambda|_max``, ``lambda_max`` the fastest
eigenvalue of the state matrix stiffened by the cubic springs' tangent at the
largest stretch the starts reach (well inside RK4's stability region, where
the damped fast modes decay as they should). Because the scheme is a fixed
map from one period to the next, a periodic orbit of the integrated
equations repeats exactly: a start is settled with period ``k`` when the
states at the ends of its last ``2 k`` periods repeat after ``k`` periods to
within :data:`SETTLE_TOL` of the state's scale (displacements by the given
amplitude scale of each DOF, velocities by ``omega`` times it), for the
smallest ``k`` up to ``max_period`` whose states fewer periods apart differ by more than
:data:`SEPARATION` (a transient whose multiplier is near a root of unity repeats early). A start that has not settled within
``budget_s`` seconds of simulated time (at least :data:`MIN_BUDGET_PERIODS`
forcing periods) is reported as not periodic, its components measured over
the :data:`RECORD_PERIODS` periods that follow.

Against DOP853 (:func:`scipy.integrate.solve_ivp`, ``rtol = 1e-10``) from the
same settled state, the components agree to about 1e-6 of the largest
(tested).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...core.model import BASE, Model
from ...errors import AvgloveError
from ..kernel import HAVE_NUMBA, compile_cached

__all__ = [
    "Orbit",
    "settled_orbits",
    "SETTLE_TOL",
    "MAX_PERIOD",
    "MIN_STEPS_PER_PERIOD",
    "BUDGET_S",
    "MIN_BUDGET_PERIODS",
    "RECORD_PERIODS",
    "SEPARATION",
    "STEP_REACH",
]

SETTLE_TOL = 1e-8
"""Relative repeat of the period-end states after which a start counts as settled."""
MAX_PERIOD = 8
"""The longest period sought, in forcing periods (a 1/k subharmonic for k up to this)."""
MIN_STEPS_PER_PERIOD = 64
"""The fewest Runge-Kutta steps per forcing period."""
STEP_REACH = 0.5
"""The largest ``|lambda| dt`` of the fastest eigenvalue: the step's bound from the stiffest mode."""
BUDGET_S = 30.0
"""Simulated time (s) a start may take to settle before it is called not periodic."""
MIN_BUDGET_PERIODS = 400
"""The fewest forcing periods a start may take to settle, whatever the frequency."""
SEPARATION = 1e-4
"""How far apart (relative to the state's scale) the states of a period-k orbit ``j < k`` periods apart must be:
a start whose states repeat after ``k`` periods but nearly after fewer is still settling."""
RECORD_PERIODS = 32
"""Forcing periods over which an unsettled (not periodic) end state's spectrum is measured."""


@dataclass(frozen=True, eq=False)
class Orbit:
    """A settled end state of a time integration under ``z = Z_0 cos(omega t)``.

    Attributes
    ----------
    period : int
        Forcing periods per repeat: 1 for a period-1 response, ``k`` for a
        1/k subharmonic, 0 where the response did not repeat within the budget.
    omega_rad_s : float
        The forcing frequency (rad/s).
    components : ndarray, complex, shape (J, n)
        ``X_j`` of ``x(t) = X_0 + Re sum_j X_j exp(i j omega t / q)``, ``j = 1 .. J``,
        with ``q = period`` (``q = RECORD_PERIODS`` when not periodic), over
        ``q`` periods from a state at a whole number of forcing periods (m).
    mean : ndarray, shape (n,)
        ``X_0``, the mean position (m): zero when the response keeps the
        symmetry of the springs.
    periods_to_settle : int
        Forcing periods integrated before the repeat was seen (the budget where not periodic).
    state : ndarray, shape (2 n,)
        The end state ``[x, x']`` at a whole number of forcing periods.

    Examples
    --------
    See :func:`settled_orbits`.
    """

    period: int
    omega_rad_s: float
    components: np.ndarray
    mean: np.ndarray
    periods_to_settle: int
    state: np.ndarray

    @property
    def periodic(self) -> bool:
        """Whether the end state repeated within the budget."""
        return self.period > 0

    @property
    def divisor(self) -> int:
        """``q``: the components lie at ``j f / q``."""
        return self.period if self.period else RECORD_PERIODS

    @property
    def frequency_hz(self) -> np.ndarray:
        """The frequencies of the components (Hz), shape (J,)."""
        j = np.arange(1, self.components.shape[0] + 1)
        return j * self.omega_rad_s / (2 * np.pi * self.divisor)

    def odd_harmonics(self, harmonics: np.ndarray) -> np.ndarray:
        """The components at the forcing's harmonics ``h`` (``(nh, n)``, m) of a period-1 orbit."""
        if self.period != 1:
            raise AvgloveError(f"an orbit of period {self.period} has no harmonics of the forcing alone")
        return self.components[np.asarray(harmonics) - 1]

    def asymmetry(self) -> float:
        """The largest even harmonic or mean of a period-1 orbit, relative to its largest component:
        zero where the response keeps the springs' symmetry, as the odd-harmonic balance assumes."""
        if self.period != 1:
            return float("nan")
        size = max(float(np.max(np.abs(self.components))), 1e-300)
        even = np.abs(self.components[1::2])
        return float(max(np.max(even) if even.size else 0.0, np.max(np.abs(self.mean))) / size)


def _accelerate(x, v, g, z, Ax, Av, MB, Bm, base, kc, out):  # pragma: no cover - compiled
    """``out = Ax x + Av v + g - MB (kc u^3)``, ``u = Bm x - base z``."""
    n = x.size
    for i in range(n):
        s = g[i]
        for j in range(n):
            s += Ax[i, j] * x[j] + Av[i, j] * v[j]
        out[i] = s
    for c in range(kc.size):
        u = -base[c] * z
        for j in range(n):
            u += Bm[c, j] * x[j]
        f = kc[c] * u * u * u
        for i in range(n):
            out[i] -= MB[i, c] * f


def _stage(x, v, kx, kv, h, xt, vt, next_kx):  # pragma: no cover - compiled
    """A Runge-Kutta stage's state ``xt, vt = x + h kx, v + h kv``; its velocity is the next stage's ``kx``."""
    for i in range(x.size):
        xt[i] = x[i] + h * kx[i]
        vt[i] = v[i] + h * kv[i]
        next_kx[i] = vt[i]


def _period(x, v, G, Zq, dt, Ax, Av, MB, Bm, base, kc, record, rows):  # pragma: no cover - compiled
    """Advance ``x, v`` (in place) by one forcing period of RK4 steps; where ``record``, the positions at
    each step's start go to ``rows``."""
    n = x.size
    k1x = np.empty(n)
    k1v = np.empty(n)
    k2x = np.empty(n)
    k2v = np.empty(n)
    k3x = np.empty(n)
    k3v = np.empty(n)
    k4x = np.empty(n)
    k4v = np.empty(n)
    xt = np.empty(n)
    vt = np.empty(n)
    h = 0.5 * dt
    for j in range(G.shape[0]):
        if record:
            for i in range(n):
                rows[j, i] = x[i]
        for i in range(n):
            k1x[i] = v[i]
        _accelerate(x, v, G[j, 0], Zq[j, 0], Ax, Av, MB, Bm, base, kc, k1v)
        _stage(x, v, k1x, k1v, h, xt, vt, k2x)
        _accelerate(xt, vt, G[j, 1], Zq[j, 1], Ax, Av, MB, Bm, base, kc, k2v)
        _stage(x, v, k2x, k2v, h, xt, vt, k3x)
        _accelerate(xt, vt, G[j, 1], Zq[j, 1], Ax, Av, MB, Bm, base, kc, k3v)
        _stage(x, v, k3x, k3v, dt, xt, vt, k4x)
        _accelerate(xt, vt, G[j, 2], Zq[j, 2], Ax, Av, MB, Bm, base, kc, k4v)
        for i in range(n):
            x[i] += dt / 6.0 * (k1x[i] + 2.0 * k2x[i] + 2.0 * k3x[i] + k4x[i])
            v[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i])


def _settle(
    S0, G, Zq, dt, Ax, Av, MB, Bm, base, kc, max_periods, kmax, tol, separation, scale, states, period, used
):  # pragma: no cover - compiled
    """Integrate every start until its period-end states repeat (smallest period up to ``kmax``) or the budget
    ends; the end states, periods (0: not periodic) and periods used go to ``states``, ``period``, ``used``."""
    n_starts, m = S0.shape
    n = m // 2
    ring_size = 2 * kmax
    for s in _prange(n_starts):
        x = S0[s, :n].copy()
        v = S0[s, n:].copy()
        ring = np.zeros((ring_size, m))
        rows = np.empty((1, n))
        found = 0
        p = 0
        while p < max_periods and found == 0:
            _period(x, v, G, Zq, dt, Ax, Av, MB, Bm, base, kc, False, rows)
            slot = p % ring_size
            for i in range(n):
                ring[slot, i] = x[i]
                ring[slot, n + i] = v[i]
            p += 1
            for k in range(1, kmax + 1):
                if p < 2 * k:
                    break
                same = True
                for back in range(k):
                    a = (p - 1 - back) % ring_size
                    b = (p - 1 - back - k) % ring_size
                    for c in range(m):
                        if abs(ring[a, c] - ring[b, c]) > tol * scale[c]:
                            same = False
                            break
                    if not same:
                        break
                if same:
                    # a transient whose Floquet multiplier is near a k-th root of unity repeats after k periods
                    # long before it has died out: a period k counts only where every shorter one is distinct
                    distinct = True
                    last = (p - 1) % ring_size
                    for j in range(1, k):
                        gap = 0.0
                        other = (p - 1 - j) % ring_size
                        for c in range(m):
                            gap = max(gap, abs(ring[last, c] - ring[other, c]) / scale[c])
                        if gap <= separation:
                            distinct = False
                            break
                    if distinct:
                        found = k
                    break
        for i in range(n):
            states[s, i] = x[i]
            states[s, n + i] = v[i]
        period[s] = found
        used[s] = p


def _record(S0, periods, G, Zq, dt, Ax, Av, MB, Bm, base, kc, samples):  # pragma: no cover - compiled
    """The positions at every step of ``periods[s]`` forcing periods from each start, into ``samples``."""
    n_starts, m = S0.shape
    n = m // 2
    P = G.shape[0]
    for s in _prange(n_starts):
        x = S0[s, :n].copy()
        v = S0[s, n:].copy()
        for p in range(periods[s]):
            _period(x, v, G, Zq, dt, Ax, Av, MB, Bm, base, kc, True, samples[s, p * P : (p + 1) * P])


if HAVE_NUMBA:  # pragma: no branch
    import numba as _numba

    _prange = _numba.prange
    _accelerate = compile_cached(_accelerate, inline="always")
    _stage = compile_cached(_stage, inline="always")
    _period = compile_cached(_period, nogil=True)
    _settle = compile_cached(_settle)
    _record = compile_cached(_record)
else:  # pragma: no cover - numba is a dependency; the same code runs uncompiled (slowly) without it
    _prange = range


@dataclass(frozen=True)
class _Equations:
    """The first-order form of one model at one level and frequency, as the compiled kernels take it."""

    Ax: np.ndarray
    Av: np.ndarray
    MB: np.ndarray
    Bm: np.ndarray
    base: np.ndarray
    kc: np.ndarray
    G: np.ndarray
    Zq: np.ndarray
    dt: float

    @property
    def steps(self) -> int:
        return self.G.shape[0]


def _equations(
    model: Model, values: Mapping[str, Any], omega: float, Z_0: float, stretch: float
) -> _Equations:
    """The kernels' matrices, with the step chosen for the stiffness at a cubic stretch of ``stretch`` (m)."""
    system = model.assemble(values)
    n = model.n_dof
    Minv = np.linalg.inv(system.M)
    links = model.nonlinear_links
    names = model.dof_names
    Bm = np.zeros((len(links), n))
    base = np.zeros(len(links))
    kc = np.zeros(len(links))
    for c, link in enumerate(links):
        kc[c] = float(sum(float(values[s]) for s in link.k_nl))
        for end, sign in ((link.a, 1.0), (link.b, -1.0)):
            if end in names:
                Bm[c, names.index(end)] = sign
            elif end == BASE:
                base[c] = sign
    stiff = system.K + (Bm.T * (3 * kc * stretch**2)) @ Bm
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ stiff, -Minv @ system.C]])
    fastest = float(np.max(np.abs(np.linalg.eigvals(A))))
    period = 2 * np.pi / omega
    steps = max(MIN_STEPS_PER_PERIOD, int(np.ceil(period * fastest / STEP_REACH)))
    dt = period / steps
    t = (np.arange(steps)[:, None] + np.array([0.0, 0.5, 1.0])[None, :]) * dt  # (P, 3) stage times
    z = Z_0 * np.cos(omega * t)
    dz = -Z_0 * omega * np.sin(omega * t)
    force = (
        z[..., None] * system.k_base + dz[..., None] * system.c_base - omega**2 * z[..., None] * system.m_base
    )
    return _Equations(
        Ax=-Minv @ system.K,
        Av=-Minv @ system.C,
        MB=Minv @ Bm.T,
        Bm=Bm,
        base=base,
        kc=kc,
        G=np.ascontiguousarray(force @ Minv.T),
        Zq=np.ascontiguousarray(z),
        dt=float(dt),
    )


def settled_orbits(
    model: Model,
    values: Mapping[str, Any],
    omega_rad_s: float,
    Z_0: float,
    starts: np.ndarray,
    scale_m: np.ndarray,
    *,
    max_period: int = MAX_PERIOD,
    budget_s: float = BUDGET_S,
    tol: float = SETTLE_TOL,
) -> list[Orbit]:
    """Integrate the nonlinear equations from each start until the response repeats; its settled orbit.

    Parameters
    ----------
    model, values : Model, mapping
        A model (with cubic springs or not) and its scalar parameter values.
    omega_rad_s : float
        The forcing frequency (rad/s) of ``z = Z_0 cos(omega t)``.
    Z_0 : float
        Base displacement amplitude (m).
    starts : ndarray, shape (S, 2 n)
        The initial states ``[x, x']`` at ``t = 0`` (m, m/s).
    scale_m : ndarray, shape (n,)
        The amplitude scale of each DOF (m), against which a repeat is judged (velocities by
        ``omega`` times it); each is raised to at least 1e-6 of the largest.
    max_period : int
        The longest period sought, in forcing periods.
    budget_s : float
        Simulated time a start may take to settle (s), at least :data:`MIN_BUDGET_PERIODS` periods.
    tol : float
        Relative repeat that counts as settled.

    Returns
    -------
    list of Orbit
        One per start, in order.

    Examples
    --------
    A linear oscillator from rest settles on its one periodic response, whatever the start:

    >>> import numpy as np
    >>> from avglove.core.model import BASE, Dof, Model, SpringDamper
    >>> one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    >>> values = {"m": 1.0, "k": 100.0, "c": 4.0}
    >>> orbits = settled_orbits(one, values, 5.0, 1.0, np.array([[0.0, 0.0], [3.0, -1.0]]), np.ones(1))
    >>> X = (100.0 + 20j) / (100.0 - 25.0 + 20j)  # (k + i w c) / (k - m w^2 + i w c)
    >>> [(o.period, bool(abs(o.components[0, 0] / X - 1) < 1e-5)) for o in orbits]
    [(1, True), (1, True)]
    """
    starts = np.ascontiguousarray(np.atleast_2d(np.asarray(starts, dtype=float)))
    n = model.n_dof
    if starts.shape[1] != 2 * n or not np.all(np.isfinite(starts)):
        raise AvgloveError(f"starts must be finite states of shape (S, {2 * n}); got {starts.shape}")
    if isinstance(max_period, bool) or not isinstance(max_period, (int, np.integer)) or max_period < 1:
        raise AvgloveError(f"max_period = {max_period!r} is not allowed: need a whole number >= 1")
    omega = float(omega_rad_s)
    scale = np.maximum(np.asarray(scale_m, dtype=float), 1e-6 * float(np.max(scale_m)))
    reach = np.max(np.abs(starts[:, :n]), axis=0) if len(starts) else np.zeros(n)
    eq = _equations(model, values, omega, Z_0, _largest_stretch(model, np.maximum(scale, reach), Z_0))
    max_periods = max(MIN_BUDGET_PERIODS, int(np.ceil(budget_s * omega / (2 * np.pi))))
    S = len(starts)
    states = np.empty((S, 2 * n))
    period = np.zeros(S, dtype=np.int64)
    used = np.zeros(S, dtype=np.int64)
    arrays = (eq.G, eq.Zq, eq.dt, eq.Ax, eq.Av, eq.MB, eq.Bm, eq.base, eq.kc)
    _settle(
        starts,
        *arrays,
        max_periods,
        int(max_period),
        float(tol),
        SEPARATION,
        np.concatenate([scale, omega * scale]),
        states,
        period,
        used,
    )
    q = np.where(period > 0, period, RECORD_PERIODS)
    samples = np.empty((S, int(np.max(q, initial=1)) * eq.steps, n))
    _record(states, q.astype(np.int64), *arrays, samples)
    orbits = []
    for s in range(S):
        N = int(q[s]) * eq.steps
        spectrum = np.fft.rfft(samples[s, :N], axis=0) / N
        J = spectrum.shape[0] - 2  # every component below the Nyquist frequency
        orbits.append(
            Orbit(
                period=int(period[s]),
                omega_rad_s=omega,
                components=2 * spectrum[1 : J + 1],
                mean=spectrum[0].real.copy(),
                periods_to_settle=int(used[s]),
                state=states[s].copy(),
            )
        )
    return orbits


def _largest_stretch(model: Model, amplitude: np.ndarray, Z_0: float) -> float:
    """A bound on the cubic springs' stretch when each DOF moves up to ``amplitude`` (m)."""
    names = model.dof_names
    largest = 0.0
    for link in model.nonlinear_links:
        ends = [
            float(amplitude[names.index(e)]) if e in names else (Z_0 if e == BASE else 0.0)
            for e in (link.a, link.b)
        ]
        largest = max(largest, sum(ends))
    return largest
