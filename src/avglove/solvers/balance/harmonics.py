"""The multi-harmonic balance of a model with cubic springs: its residual and Jacobian by the
alternating frequency-time scheme (odd harmonics 1, 3, .., H)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ...core.model import BASE, Model
from ...errors import AvgloveError
from ...limits import MAX_HARMONIC

__all__ = ["hb_residual", "MAX_HARMONIC"]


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
