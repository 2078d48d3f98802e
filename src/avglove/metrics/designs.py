"""Batched design evaluation: ``T_pw`` and ``T_fw`` for an (N, k) array of designs, near the machine's limit.

This is the function the optimizer, the sweeps and the robust studies call.
It uses the structure-aware kernel (:mod:`avglove.solvers.kernel`): the
gloved model's sparse elimination sequence, run compiled (numba) or on whole
arrays (numpy), in chunks of designs so that memory stays bounded for any N.
The ungloved reference is solved once when no design variable is a hand-arm
parameter.

On the 2-core development machine, 100,000 designs x 9 bands take about
0.025 s with numba (the arithmetic floor is near 0.02 s) and 0.5 s with the
numpy executor; both agree with ``numpy.linalg.solve`` on the dense
``(N, F, 6, 6)`` systems to about 1e-13 (``benchmarks/bench_kernel.py``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.handarm import GLOVED, UNGLOVED
from ..core.model import Model
from ..core.parameters import GEL_GLOVE, as_values, parameter_kind
from ..errors import ParameterError, SingularSystemError
from ..solvers.harmonic import harmonic_response
from ..solvers.kernel import Program, compile_program, solve_outputs
from ..thesis import thesis_values
from .transmissibility import SITES
from .weighting import band_centre_hz, band_numbers, wh_weighting

__all__ = ["DesignEvaluation", "evaluate_designs", "site_responses", "program_for"]

_PROGRAMS: dict[int, tuple[Model, Program]] = {}


def program_for(model: Model) -> Program:
    """The compiled elimination sequence of ``model`` for the palm and finger outputs (memoised).

    Parameters
    ----------
    model : Model
        A linear model with the DOFs of the palm and finger outputs.

    Returns
    -------
    Program
        The elimination sequence (:func:`~avglove.solvers.kernel.compile_program`), compiled once per model.

    Examples
    --------
    >>> from avglove import GLOVED
    >>> program_for(GLOVED) is program_for(GLOVED)
    True
    """
    entry = _PROGRAMS.get(id(model))
    if entry is None or entry[0] is not model:
        entry = (model, compile_program(model, SITES))
        _PROGRAMS[id(model)] = entry
    return entry[1]


@dataclass(frozen=True, eq=False)
class DesignEvaluation:
    """Objectives of N designs over a band range.

    Attributes
    ----------
    names : tuple of str
        The design variables (columns of X).
    bands : ndarray of int
    frequency_hz : ndarray
        Band centre frequencies (Hz).
    T_pw, T_fw : ndarray, shape (N,)
        Relative W_h-weighted palm and finger transmissibility.
    palm, finger : ndarray, complex, shape (N, F), or None
        The gloved complex responses per unit base displacement, when asked for.

    Examples
    --------
    >>> import numpy as np
    >>> e = evaluate_designs(np.array([[3e5], [5e5]]), ["k_6"], "high")
    >>> e.T_pw.shape, e.bands[[0, -1]].tolist()
    ((2,), [23, 31])
    """

    names: tuple[str, ...]
    bands: np.ndarray
    frequency_hz: np.ndarray
    T_pw: np.ndarray
    T_fw: np.ndarray
    palm: np.ndarray | None = None
    finger: np.ndarray | None = None

    @property
    def F(self) -> np.ndarray:
        """``[T_pw, T_fw]`` per design, shape (N, 2)."""
        return np.column_stack([self.T_pw, self.T_fw])


def _design_values(
    X: Any, names: Sequence[str], base: Mapping[str, Any], extra: Mapping[str, tuple[float, str]]
) -> tuple[dict[str, Any], int]:
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or X.shape[1] != len(names):
        raise ParameterError(
            f"X must have shape (N, {len(names)}) for variables {list(names)}; got {X.shape}"
        )
    if len(set(names)) != len(names):
        raise ParameterError(f"names repeat a variable: {list(names)}")
    values: dict[str, Any] = as_values(base)
    values.update({name: value for name, (value, _) in extra.items()})
    for j, name in enumerate(names):
        kind = extra[name][1] if name in extra else parameter_kind(name)
        column = X[:, j]
        bad = ~np.isfinite(column) | ((column <= 0) if kind == "mass" else (column < 0))
        if np.any(bad):
            i = int(np.argmax(bad))
            allowed = "> 0" if kind == "mass" else ">= 0"
            raise ParameterError(
                f"{name} = {float(column[i])!r} in row {i} is not allowed: a {kind} must be finite and {allowed}"
            )
        values[name] = column
    return values, X.shape[0]


def site_responses(
    values: Mapping[str, Any],
    n_designs: int,
    f_hz: Any,
    model: Model = GLOVED,
    *,
    backend: str = "auto",
    chunk_size: int = 20000,
) -> dict[str, np.ndarray]:
    """Complex palm and finger responses (N, F) per unit base displacement, by the kernel.

    Parameters
    ----------
    values : mapping of str to float or ndarray
        Parameter values; an array holds one value per design (length ``n_designs``).
    n_designs : int
        The number of designs N.
    f_hz : array_like
        Frequencies (Hz), F of them.
    model : Model, default GLOVED
        The model solved.
    backend : {"auto", "numpy", "numba"}
        ``"auto"`` uses numba when it is installed.
    chunk_size : int, default 20000
        Designs per chunk: memory stays bounded for any N.

    Returns
    -------
    dict of str to ndarray
        ``{"palm", "finger"}``: complex, shape (N, F), per unit base displacement.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE
    >>> out = site_responses(GEL_GLOVE.as_dict(), 1, [10.0, 100.0])
    >>> out["palm"].shape, bool(np.all(np.isfinite(out["finger"])))
    ((1, 2), True)
    """
    omega = 2 * np.pi * np.asarray(f_hz, dtype=float)
    x = solve_outputs(program_for(model), values, n_designs, omega, backend=backend, chunk_size=chunk_size)
    return {site: x[..., k] for k, site in enumerate(SITES)}


def evaluate_designs(
    X: Any,
    names: Sequence[str] | None = None,
    bands: Any = "medium",
    *,
    base: Mapping[str, Any] = GEL_GLOVE,
    model: Model = GLOVED,
    reference: Model = UNGLOVED,
    extra: Mapping[str, tuple[float, str]] | None = None,
    responses: bool = False,
    backend: str = "auto",
    chunk_size: int = 20000,
    check_finite: bool = True,
) -> DesignEvaluation:
    """Evaluate ``T_pw`` and ``T_fw`` for every row of ``X`` over a band range.

    Parameters
    ----------
    X : array_like, shape (N, k)
        One design per row, in the units of the variables.
    names : sequence of str, optional
        The k variables; default the nine of Sec. 5.2 (``m_g3, k_4, ..., c_7``).
    bands : str or (int, int), default "medium"
        A named range or first and last band numbers.
    base : Parameters or mapping
        Every parameter that is not a variable (default the gel glove; on another hand, its
        :meth:`~avglove.core.hands.Hand.values_for`).
    model : Model
        The model evaluated (default the 6-DOF gloved model).
    reference : Model
        The bare hand the ratios divide by (default the 4-DOF ungloved model, also for a model with an
        absorber, so that an absorber's benefit counts; on another hand, its ``ungloved``).
    extra : mapping of str to (float, kind), optional
        Symbols of ``model`` that are not hand-arm/glove parameters (an
        absorber's ``m_a, k_a, c_a, b_a``): their fixed value and kind
        (``"mass"``, ``"stiffness"`` or ``"damping"``); they may be variables.
    responses : bool, default False
        Also return the gloved complex palm and finger responses (N, F).
    backend : {"auto", "numpy", "numba"}
        ``"auto"`` uses numba when it is installed.
    chunk_size : int, default 20000
        Designs per chunk: memory stays bounded for any N.
    check_finite : bool, default True
        Raise where a response is not finite; ``False`` returns NaN or inf there.

    Returns
    -------
    DesignEvaluation

    Raises
    ------
    ParameterError
        For a wrong shape, an unknown variable or a value outside its range.
    SingularSystemError
        If a response is not finite.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.thesis import table_set
    >>> params, objectives = table_set("high", "set2")
    >>> e = evaluate_designs(np.array([list(params.values())]), list(params), "high")
    >>> round(float(e.T_pw[0]), 4), objectives["T_pw"]
    (0.3136, 0.3135)
    """
    names = tuple(thesis_values()["optimization"]["variables"] if names is None else names)
    values, n = _design_values(X, names, base, dict(extra or {}))
    numbers = band_numbers(bands)
    f = band_centre_hz(numbers)
    omega = 2 * np.pi * f
    gain = (omega**2 * wh_weighting(f)) ** 2
    program = program_for(model)
    if responses:
        x = solve_outputs(program, values, n, omega, backend=backend, chunk_size=chunk_size)
        gloved = np.einsum("nfo,f->no", x.real**2 + x.imag**2, gain)
    else:
        x = None
        gloved = solve_outputs(program, values, n, omega, gain=gain, backend=backend, chunk_size=chunk_size)
    if set(names) & reference.symbols:
        bare = solve_outputs(
            program_for(reference), values, n, omega, gain=gain, backend=backend, chunk_size=chunk_size
        )
    else:
        h = harmonic_response(reference.assemble(base), f)
        bare = np.array([[np.sum(gain * np.abs(h.dof(s)) ** 2) for s in SITES]])
    with np.errstate(all="ignore"):
        T = np.sqrt(gloved / bare)
    if check_finite and not np.all(np.isfinite(T)):
        i = int(np.argmax(~np.all(np.isfinite(T), axis=1)))
        raise SingularSystemError(f"design row {i} gives a non-finite response (a singular system)")
    return DesignEvaluation(
        names=names,
        bands=numbers,
        frequency_hz=f,
        T_pw=T[:, 0],
        T_fw=T[:, 1],
        palm=None if x is None else x[..., 0],
        finger=None if x is None else x[..., 1],
    )
