"""Multi-harmonic balance with arclength continuation for models with cubic springs, its stability and its
time-domain check.

For base motion ``z = Z_0 cos(omega t)`` each DOF is sought as the Fourier
series ``x = Re sum_h X_h e^{i h omega t}`` over the odd harmonics
``h = 1, 3, .., H`` (cubic springs, harmonic forcing and no static load keep
the even ones at zero). The balance of harmonic ``h`` is

``(K - (h omega)^2 M + i h omega C) X_h + G_h(X) = delta_h1 Z_0 (k_b + i omega c_b - omega^2 m_b)``,

where ``G_h`` is harmonic ``h`` of the springs' force ``k_nl u(t)^3`` on the
relative motion ``u`` of their ends. ``G`` and its Jacobian come from the
alternating frequency-time scheme: ``u`` is sampled at ``N`` points of a period
(``N`` a power of two above ``4 H``, so that the harmonics up to ``3 H`` of the
cube do not alias onto ``1 .. H``), cubed, and projected back; the Jacobian is
the same projection of ``3 k_nl u^2``, exact and analytic. With ``H = 1`` it is
the classical ``(3/4) k_nl |U|^2 U``.

- :func:`continue_branch` follows ``(X, omega)`` with pseudo-arclength
  continuation (tangent predictor, Newton corrector on the augmented system,
  adaptive step) until the branch leaves the frequency range, so it is
  followed through folds, where the amplitude has several values at one
  frequency.
- :func:`balance_response` covers a whole range: it chooses ``H`` by a
  convergence check unless given, follows the branch up from the bottom of
  the range and down from its top, keeps both where they are different
  solutions (a fold outside the range), and marks each point stable or not.
- :func:`floquet_multipliers`: stability of a balanced solution from the
  monodromy matrix of the equations linearised about it (a product of matrix
  exponentials over the period); stable when every multiplier lies inside the
  unit circle.
- :func:`periodic_steady_state` integrates the full nonlinear equations
  (:func:`scipy.integrate.solve_ivp`, DOP853) from a balanced state and
  returns the harmonics of the settled response, measured over two
  consecutive windows so that a response still drifting is seen.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from ..core.model import BASE, Model
from ..errors import AvgloveError
from ..limits import MAX_FORCED_HARMONIC, MAX_HARMONIC
from ..results import TabularResult

__all__ = [
    "HBBranch",
    "BalancedResponse",
    "PeriodicState",
    "continue_branch",
    "balance_response",
    "floquet_multipliers",
    "periodic_steady_state",
    "time_steady_state",
    "hb_residual",
    "MAX_HARMONIC",
    "ForcedBalance",
    "forced_balance",
    "MAX_FORCED_HARMONIC",
]


_FLOQUET_STEPS = 64
_PEAK_SAMPLES = 256


def _check_harmonics(harmonics: int) -> int:
    if (
        isinstance(harmonics, bool)
        or not isinstance(harmonics, (int, np.integer))
        or not 1 <= harmonics <= MAX_HARMONIC
        or harmonics % 2 == 0
    ):
        raise AvgloveError(
            f"harmonics = {harmonics!r} is not allowed: need an odd integer from 1 to {MAX_HARMONIC}"
        )
    return int(harmonics)


class _Balance:
    """Residual and Jacobian of the harmonic balance in real unknowns ``[Re X_h, Im X_h]`` (h = 1, 3, .., H)."""

    def __init__(self, model: Model, values: Mapping[str, Any], Z_0: float, harmonics: int = 1) -> None:
        used = set(model.symbols) | {s for link in model.nonlinear_links for s in link.k_nl}
        if any(np.ndim(values[s]) for s in used):
            raise AvgloveError("harmonic balance needs one design (scalar parameter values)")
        self.model = model
        self.system = model.assemble(values)
        self.n = model.n_dof
        self.Z_0 = float(Z_0)
        self.H = _check_harmonics(harmonics)
        self.h = np.arange(1, self.H + 1, 2)
        names = model.dof_names
        links = model.nonlinear_links
        self.B = np.zeros((len(links), self.n))  # incidence: u_c = B_c x - base_c z
        self.base = np.zeros(len(links))
        self.k = np.zeros(len(links))
        for c, link in enumerate(links):
            self.k[c] = float(sum(float(values[s]) for s in link.k_nl))
            for end, sign in ((link.a, 1.0), (link.b, -1.0)):
                if end in names:
                    self.B[c, names.index(end)] = sign
                elif end == BASE:
                    self.base[c] = sign
        samples = 8
        while samples <= 4 * self.H:
            samples *= 2
        theta = 2 * np.pi * np.arange(samples) / samples
        ht = np.outer(theta, self.h)
        self.Gamma = np.hstack([np.cos(ht), -np.sin(ht)])  # (N, 2 nh): u(theta) = Gamma @ [Re U; Im U]
        self.P = 2.0 / samples * self.Gamma.T  # the projection back onto the harmonics

    @property
    def size(self) -> int:
        return 2 * self.h.size * self.n

    def harmonics_of(self, y: np.ndarray) -> np.ndarray:
        """The complex amplitudes ``(nh, n)`` of a real unknown vector (or ``(..., nh, n)`` of ``(..., size)``)."""
        Y = np.asarray(y).reshape(np.shape(y)[:-1] + (2, self.h.size, self.n))
        return Y[..., 0, :, :] + 1j * Y[..., 1, :, :]

    def unknowns(self, X_h: np.ndarray) -> np.ndarray:
        """The real unknown vector of complex amplitudes ``(nh', n)``, padded or cut to this balance's harmonics."""
        X = np.zeros((self.h.size, self.n), dtype=complex)
        m = min(self.h.size, X_h.shape[0])
        X[:m] = X_h[:m]
        return np.concatenate([X.real.ravel(), X.imag.ravel()])

    def forcing(self, w: float) -> np.ndarray:
        s = self.system
        return self.Z_0 * (s.k_base + 1j * w * s.c_base - w**2 * s.m_base)

    def _dynamic(self, w: float) -> np.ndarray:
        s = self.system
        hw = (self.h * w)[:, None, None]
        return s.K[None] - hw**2 * s.M[None] + 1j * hw * s.C[None]

    def relative(self, X: np.ndarray) -> np.ndarray:
        """Harmonics ``(..., nh, n_cubic)`` of each cubic spring's relative motion."""
        U = X @ self.B.T
        U[..., 0, :] -= self.Z_0 * self.base
        return U

    def _spring_samples(self, X: np.ndarray) -> np.ndarray:
        U = self.relative(X)
        return self.Gamma @ np.concatenate([U.real, U.imag])  # (N, n_cubic)

    def residual(self, y: np.ndarray, w: float) -> np.ndarray:
        X = self.harmonics_of(y)
        R = np.einsum("hij,hj->hi", self._dynamic(w), X)
        R[0] -= self.forcing(w)
        if self.k.size:
            u = self._spring_samples(X)
            Fs = self.P @ (self.k * u**3)
            nh = self.h.size
            R += (Fs[:nh] + 1j * Fs[nh:]) @ self.B
        return np.concatenate([R.real.ravel(), R.imag.ravel()])

    def jacobian(self, y: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
        """``dR/dy`` (size, size) and ``dR/domega`` (size,), both analytic."""
        nh, n = self.h.size, self.n
        D = self._dynamic(w)
        J = np.zeros((2, nh, n, 2, nh, n))
        a = np.arange(nh)
        J[0, a, :, 0, a, :] = D.real
        J[0, a, :, 1, a, :] = -D.imag
        J[1, a, :, 0, a, :] = D.imag
        J[1, a, :, 1, a, :] = D.real
        J = J.reshape(2 * nh * n, 2 * nh * n)
        X = self.harmonics_of(y)
        if self.k.size:
            u = self._spring_samples(X)
            Jc = np.einsum("qs,sc,sr->cqr", self.P, 3 * self.k * u**2, self.Gamma)
            J += np.einsum("cqr,ci,cj->qirj", Jc, self.B, self.B).reshape(J.shape)
        s = self.system
        h = self.h[:, None, None]
        dD = -2 * h**2 * w * s.M[None] + 1j * h * s.C[None]
        dR = np.einsum("hij,hj->hi", dD, X)
        dR[0] -= self.Z_0 * (1j * s.c_base - 2 * w * s.m_base)
        return J, np.concatenate([dR.real.ravel(), dR.imag.ravel()])

    def converged(self, y: np.ndarray, w: float, step: float, tol: float) -> bool:
        force = np.linalg.norm(self.forcing(w)) + 1e-300
        return bool(
            np.linalg.norm(self.residual(y, w)) < 1e-10 * force or step < tol * max(1e-300, np.linalg.norm(y))
        )


def hb_residual(
    model: Model, values: Mapping[str, Any], X: np.ndarray, omega_rad_s: float, Z_0: float
) -> np.ndarray:
    """The complex harmonic-balance residual of a solution (for checks).

    Parameters
    ----------
    model, values : Model, mapping
        The model and its scalar parameter values.
    X : ndarray, complex, shape (n,) or (nh, n)
        The fundamental, or the odd harmonics ``h = 1, 3, ..`` (m).
    omega_rad_s : float
        The frequency (rad/s).
    Z_0 : float
        Base displacement amplitude (m).

    Returns
    -------
    ndarray, complex
        The residual force (N), the shape of ``X``; zero at a solution.

    Examples
    --------
    Without a cubic spring, the linear solution balances:

    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, GLOVED, harmonic_response
    >>> X = harmonic_response(GLOVED.assemble(GEL_GLOVE), [50.0]).X[0]
    >>> bool(np.max(np.abs(hb_residual(GLOVED, GEL_GLOVE.as_dict(), X, 2 * np.pi * 50.0, 1.0))) < 1e-9)
    True
    """
    X = np.asarray(X, dtype=complex)
    harmonics = 2 * X.shape[0] - 1 if X.ndim == 2 else 1
    balance = _Balance(model, values, Z_0, harmonics)
    r = balance.harmonics_of(balance.residual(balance.unknowns(np.atleast_2d(X)), omega_rad_s))
    return r if X.ndim == 2 else r[0]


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


def floquet_multipliers(
    model: Model,
    values: Mapping[str, Any],
    X_h: np.ndarray,
    omega_rad_s: Any,
    Z_0: float,
    *,
    steps: int = _FLOQUET_STEPS,
) -> np.ndarray:
    """Floquet multipliers of balanced periodic solutions.

    The equations linearised about the solution, ``M p'' + C p' + (K + sum
    3 k_nl u(t)^2 b b^T) p = 0``, are carried over one period as a product
    of ``steps`` matrix exponentials, fourth-order Magnus steps from the state
    matrix at two Gauss points each (unconditionally stable for the stiff
    modes).
    The solution is asymptotically stable when every multiplier (eigenvalue
    of that monodromy matrix) lies inside the unit circle; one leaving it
    through +1 is a fold, through -1 a period doubling, as a complex pair a
    Neimark-Sacker bifurcation.

    Parameters
    ----------
    model, values : Model, mapping
        The model and its scalar parameter values.
    X_h : ndarray, complex, shape (P, nh, n) or (nh, n)
        The odd harmonics ``1, 3, ..`` of each solution (m).
    omega_rad_s : float or ndarray, shape (P,)
        Their frequencies (rad/s).
    Z_0 : float
        Base displacement amplitude (m).
    steps : int
        Exponentials per period.

    Returns
    -------
    ndarray, complex, shape (P, 2 n) or (2 n,)

    Examples
    --------
    A linear 1-DOF oscillator's multipliers are ``exp(s T)`` of its two poles ``s``:

    >>> import numpy as np
    >>> from avglove.core.model import BASE, Dof, Model, SpringDamper
    >>> one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    >>> values = {"m": 1.0, "k": 100.0, "c": 0.4}
    >>> mu = floquet_multipliers(one, values, np.zeros((1, 1)), 5.0, 1e-3)
    >>> poles = np.roots([1.0, 0.4, 100.0])
    >>> bool(np.allclose(np.sort(np.abs(mu)), np.sort(np.abs(np.exp(poles * 2 * np.pi / 5.0))), rtol=1e-6))
    True
    """
    X_h = np.asarray(X_h, dtype=complex)
    single = X_h.ndim == 2
    X_h = X_h[None] if single else X_h
    w = np.broadcast_to(np.asarray(omega_rad_s, dtype=float), X_h.shape[:1])
    out = _floquet(_Balance(model, values, Z_0, 2 * X_h.shape[1] - 1), X_h, w, steps)
    return out[0] if single else out


def _floquet(balance: _Balance, X_h: np.ndarray, w: np.ndarray, steps: int = _FLOQUET_STEPS) -> np.ndarray:
    """:func:`floquet_multipliers` of solutions ``(P, nh, n)`` at ``w`` ``(P,)`` of this balance's harmonics."""
    s = balance.system
    n = balance.n
    h_step = 2 * np.pi / steps
    gauss = np.array([0.5 - np.sqrt(3) / 6, 0.5 + np.sqrt(3) / 6])
    theta = h_step * (np.arange(steps)[:, None] + gauss).ravel()  # two Gauss points per step
    basis = np.exp(1j * np.outer(balance.h, theta))  # (nh, 2 steps)
    Minv = np.linalg.inv(s.M)
    out = np.empty((X_h.shape[0], 2 * n), dtype=complex)
    chunk = max(1, 20_000 // steps)
    for start in range(0, X_h.shape[0], chunk):
        part = slice(start, start + chunk)
        U = balance.relative(X_h[part])  # (p, nh, c)
        u = np.real(np.einsum("phc,hs->psc", U, basis))  # (p, 2 steps, c)
        K_t = s.K + np.einsum("psc,ci,cj->psij", 3 * balance.k * u**2, balance.B, balance.B)
        A = np.zeros(K_t.shape[:2] + (2 * n, 2 * n))
        A[..., :n, n:] = np.eye(n)
        A[..., n:, :n] = -Minv @ K_t
        A[..., n:, n:] = -Minv @ s.C
        A = (A / w[part, None, None, None]).reshape(A.shape[0], steps, 2, 2 * n, 2 * n)
        A1, A2 = A[:, :, 0], A[:, :, 1]
        # fourth-order Magnus step: h (A1 + A2) / 2 + sqrt(3) h^2 / 12 [A2, A1]
        E = expm(h_step / 2 * (A1 + A2) + np.sqrt(3) / 12 * h_step**2 * (A2 @ A1 - A1 @ A2))
        Phi = E[:, 0]
        for k in range(1, steps):
            Phi = E[:, k] @ Phi
        out[part] = np.linalg.eigvals(Phi)
    return out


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
