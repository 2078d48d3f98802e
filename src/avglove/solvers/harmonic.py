"""Harmonic steady state of a base-excited (or force-driven) linear system (Sec. 3.3).

For base motion ``z(t) = Z_0 cos(omega t)`` the steady state is
``x(t) = A cos(omega t) + B sin(omega t)`` (Eqs. 3.15-3.16). Equating the
cosine and sine terms of Eqs. 3.17-3.18 gives the real ``2n`` system of the
method of undetermined coefficients,

.. math::

    \\begin{bmatrix} K - \\omega^2 M & \\omega C \\\\ -\\omega C & K - \\omega^2 M \\end{bmatrix}
    \\begin{bmatrix} A \\\\ B \\end{bmatrix}
    = Z_0 \\begin{bmatrix} k_b - \\omega^2 m_b \\\\ -\\omega c_b \\end{bmatrix},

which is the complex system ``(K - omega^2 M + i omega C) X = Z_0 (k_b + i omega c_b
- omega^2 m_b)`` with ``X = A - i B``. Both are solved batched over designs and
frequencies in one LAPACK call; ``method="complex"`` (default) is the faster.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.checks import as_frequencies_hz
from ..core.model import LinearSystem, Model
from ..errors import AvgloveError, SingularSystemError
from ..results import TabularResult, flat_table

__all__ = ["HarmonicResponse", "harmonic_response", "check_nonsingular"]

_METHODS = ("complex", "real")


@dataclass(frozen=True, eq=False)
class HarmonicResponse(TabularResult):
    """Steady-state response to ``z(t) = Z_0 cos(omega t)``.

    Attributes
    ----------
    model : Model
        The model that was solved.
    frequency_hz : ndarray, shape (F,)
        Excitation frequencies (Hz).
    X : ndarray, complex, shape batch + (F, n)
        Complex displacement amplitudes (m): ``x(t) = Re(X e^{i omega t})``.
    Z_0 : float
        Base displacement amplitude (m).

    Examples
    --------
    >>> from avglove import GEL_GLOVE, GLOVED, harmonic_response
    >>> r = harmonic_response(GLOVED.assemble(GEL_GLOVE), [1.0, 100.0])
    >>> r.X.shape, r.dof("palm").shape
    ((2, 6), (2,))
    """

    model: Model
    frequency_hz: np.ndarray
    X: np.ndarray
    Z_0: float

    @property
    def omega_rad_s(self) -> np.ndarray:
        """Angular frequencies (rad/s)."""
        return 2 * np.pi * self.frequency_hz

    @property
    def A(self) -> np.ndarray:
        """Cosine coefficients of Eq. 3.15/3.16 (m), shape batch + (F, n)."""
        return self.X.real

    @property
    def B(self) -> np.ndarray:
        """Sine coefficients of Eq. 3.15/3.16 (m), shape batch + (F, n)."""
        return -self.X.imag

    @property
    def amplitude(self) -> np.ndarray:
        """Displacement amplitudes ``sqrt(A^2 + B^2)`` (m), shape batch + (F, n)."""
        return np.abs(self.X)

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Leading batch axes (designs)."""
        return self.X.shape[:-2]

    def dof(self, name: str) -> np.ndarray:
        """Complex amplitude of one DOF or named output, shape batch + (F,)."""
        return self.X[..., self.model.index(name)]

    def displacement(self, t_s: Any) -> np.ndarray:
        """Evaluate ``x(t) = A cos(omega t) + B sin(omega t)``; shape batch + (F, n, T)."""
        t = np.asarray(t_s, dtype=float)
        phase = self.omega_rad_s[:, None, None] * t
        return self.A[..., None] * np.cos(phase) + self.B[..., None] * np.sin(phase)

    def velocity(self, t_s: Any) -> np.ndarray:
        """Evaluate ``x'(t)``; shape batch + (F, n, T)."""
        t = np.asarray(t_s, dtype=float)
        w = self.omega_rad_s[:, None, None]
        phase = w * t
        return w * (-self.A[..., None] * np.sin(phase) + self.B[..., None] * np.cos(phase))

    def columns(self) -> dict[str, np.ndarray]:
        """Flat columns: A, B and amplitude of each DOF per frequency (and design)."""
        fields: dict[str, np.ndarray] = {}
        for i, name in enumerate(self.model.dof_names):
            fields[f"{name}_A"] = self.A[..., i]
            fields[f"{name}_B"] = self.B[..., i]
            fields[f"{name}_amplitude"] = self.amplitude[..., i]
        return flat_table(self.frequency_hz, self.batch_shape, fields)


def check_nonsingular(D: np.ndarray, frequency_hz: np.ndarray, model_name: str) -> None:
    """Raise :class:`SingularSystemError` where ``D`` (batch + (F, n, n)) is singular.

    A matrix counts as singular when its reciprocal 2-norm condition number
    ``s_min / s_max`` is below ``n * eps``: the solve would lose every digit.

    Parameters
    ----------
    D : ndarray, complex, shape batch + (F, n, n)
        Dynamic stiffness matrices.
    frequency_hz : ndarray, shape (F,)
        Their frequencies (Hz), named in the message.
    model_name : str
        The model, named in the message.

    Examples
    --------
    >>> import numpy as np
    >>> check_nonsingular(np.eye(2)[None], np.array([10.0]), "demo")
    >>> check_nonsingular(np.zeros((1, 2, 2)), np.array([10.0]), "demo")
    Traceback (most recent call last):
    ...
    avglove.errors.SingularSystemError: the demo model is singular at f = 10.0 Hz (rcond = 0): add damping or avoid that frequency
    """
    s = np.linalg.svd(D, compute_uv=False)
    rcond = s[..., -1] / np.where(s[..., 0] > 0, s[..., 0], 1.0)
    bad = rcond < D.shape[-1] * np.finfo(float).eps
    if np.any(bad):
        where = np.argwhere(bad)[0]
        f = float(frequency_hz[where[-1]])
        design = f" for design {tuple(int(i) for i in where[:-1])}" if len(where) > 1 else ""
        raise SingularSystemError(
            f"the {model_name} model is singular at f = {f!r} Hz{design} "
            f"(rcond = {rcond[tuple(where)]:.3g}): add damping or avoid that frequency"
        )


def harmonic_response(
    system: LinearSystem,
    f_hz: Any,
    Z_0: float | None = None,
    *,
    force: Mapping[str, Any] | None = None,
    method: str = "complex",
    check_singular: bool = True,
) -> HarmonicResponse:
    """Solve the harmonic steady state for every design and frequency at once.

    The excitation is the base motion ``z = Re(Z_0 e^{i omega t})``, forces
    ``Re(F_j e^{i omega t})`` on named DOFs (a tool body driven by its own
    mechanism), or both: the right-hand side is ``Z_0 (k_b + i omega c_b -
    omega^2 m_b) + sum_j F_j e_j``.

    Parameters
    ----------
    system : LinearSystem
        Assembled equations of motion (see :meth:`Model.assemble`).
    f_hz : array_like, shape (F,)
        Excitation frequencies (Hz), finite and >= 0.
    Z_0 : float, optional
        Base displacement amplitude (m); 1.0 without ``force``, 0 with it.
    force : mapping of str to array_like, optional
        Complex force amplitudes (N) by DOF or output name; each value is a
        scalar or broadcasts to ``batch + (F,)`` (one amplitude per frequency:
        the harmonics of a periodic force).
    method : {"complex", "real"}, default "complex"
        ``"complex"`` solves the ``n`` complex equations; ``"real"`` solves the
        ``2n`` real equations for ``A`` and ``B`` of Eq. 3.17 directly. They
        agree to rounding.
    check_singular : bool, default True
        Raise :class:`SingularSystemError` when the dynamic stiffness is
        singular at a requested frequency (costs one batched SVD).

    Returns
    -------
    HarmonicResponse

    Examples
    --------
    >>> from avglove import GEL_GLOVE, GLOVED, harmonic_response
    >>> r = harmonic_response(GLOVED.assemble(GEL_GLOVE), [10.0, 100.0])
    >>> r.X.shape
    (2, 6)
    >>> bool(abs(r.dof("palm")[0]) > 0)
    True

    A force of 1 N on a 1 kg mass on a 100 N/m spring, at 1 Hz:

    >>> from avglove import GROUND, Dof, Model, SpringDamper
    >>> one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(GROUND, "x", k="k")])
    >>> x = harmonic_response(one.assemble({"m": 1.0, "k": 100.0}), [1.0], force={"x": 1.0}).X
    >>> bool(np.isclose(x[0, 0], 1 / (100 - (2 * np.pi) ** 2)))
    True
    """
    if method not in _METHODS:
        raise AvgloveError(f"method = {method!r} is not allowed; allowed: 'complex', 'real'")
    f = as_frequencies_hz(f_hz)
    Z_0 = (0.0 if force else 1.0) if Z_0 is None else Z_0
    if not np.isfinite(Z_0):
        raise AvgloveError(f"Z_0 = {Z_0!r} is not finite")
    w = 2 * np.pi * f
    D = system.dynamic_stiffness(w)
    F = (
        Z_0 * system.base_force(w)
        if Z_0
        else np.zeros(system.batch_shape + f.shape + (system.n_dof,), complex)
    )
    for name, amplitude in (force or {}).items():
        value = np.asarray(amplitude, dtype=complex)
        if not np.all(np.isfinite(value)):
            raise AvgloveError(f"force on {name!r} is not finite")
        unit = np.zeros(system.n_dof)
        unit[system.model.index(name)] = 1.0
        F = F + value[..., None] * unit
    if check_singular:
        check_nonsingular(D, f, system.model.name)
    try:
        if method == "complex":
            X = np.linalg.solve(D, F[..., None])[..., 0]
        else:
            X = _solve_real(D, F)
    except np.linalg.LinAlgError:
        check_nonsingular(D, f, system.model.name)
        raise
    return HarmonicResponse(model=system.model, frequency_hz=f, X=X, Z_0=float(Z_0))


def _solve_real(D: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Solve Eq. 3.17 for ``[A; B]`` and return ``X = A - i B``."""
    S, wC = D.real, D.imag  # K - w^2 M, and w C
    top = np.concatenate([S, wC], axis=-1)
    bottom = np.concatenate([-wC, S], axis=-1)
    lhs = np.concatenate([top, bottom], axis=-2)
    rhs = np.concatenate([F.real, -F.imag], axis=-1)  # [F_c; F_s], with F = F_c - i F_s
    AB = np.linalg.solve(lhs, rhs[..., None])[..., 0]
    n = D.shape[-1]
    return AB[..., :n] - 1j * AB[..., n:]
