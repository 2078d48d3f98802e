"""Stability of a balanced periodic solution: Floquet multipliers of the monodromy matrix."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.linalg import expm

from ...core.model import Model
from .harmonics import _Balance

__all__ = ["floquet_multipliers"]


_FLOQUET_STEPS = 64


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
