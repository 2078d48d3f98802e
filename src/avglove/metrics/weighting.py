"""The ISO 5349-1 hand-arm frequency weighting W_h and one-third-octave bands.

W_h is the ISO 8041 band-limited weighting, the product of a two-pole
high-pass (``f_1``, ``Q_1``), a two-pole low-pass (``f_2``, ``Q_2``) and an
acceleration-velocity transition ``K (1 + s/w_3) / (1 + s/(Q_4 w_4) + s^2/w_4^2)``.
Its constants come from the package's copy of the thesis values
(``iso_8041_Wh_filter``). It is built as an analog filter ``(b, a)`` and
evaluated as :func:`scipy.signal.freqs` does (Horner's rule in ``s = i omega``,
numerator over denominator, without importing :mod:`scipy.signal`), so any frequency can be weighted,
including bands 6 and 7 that ISO 5349-1 Table A.2 does not tabulate.

One-third-octave band ``n`` has the exact centre frequency ``10**(n/10)`` Hz
(the convention of the thesis's Eqs. 5.1-5.2); its nominal label (6.3, 8,
10, 12.5 ...) is :func:`nominal_band_centre_hz`.
"""

from __future__ import annotations

import ast
import math
import operator
from functools import lru_cache
from typing import Any

import numpy as np

from ..errors import FrequencyError
from ..limits import RANGES
from ..thesis import thesis_values

__all__ = [
    "RANGES",
    "BAND_LIMITS",
    "wh_constants",
    "wh_filter",
    "wh_weighting",
    "band_centre_hz",
    "nominal_band_centre_hz",
    "band_numbers",
]


BAND_LIMITS = (0, 43)
"""Band numbers allowed in a range: 1 Hz (band 0) to 20 kHz (band 43)."""

_R10 = (1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0)

_OPERATORS = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}


def _evaluate(text: Any) -> float:
    """Evaluate a constant such as ``"10**0.8"`` or ``"100/(2*pi)"`` (numbers, + - * / **, sqrt, pi)."""
    if isinstance(text, (int, float)):
        return float(text)

    def walk(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return walk(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return float(node.value)
        if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
            return _OPERATORS[type(node.op)](walk(node.left), walk(node.right))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            return -walk(node.operand)
        if isinstance(node, ast.Name) and node.id == "pi":
            return math.pi
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "sqrt":
            return math.sqrt(walk(node.args[0]))
        raise ValueError(f"unsupported expression in W_h constants: {text!r}")

    return walk(ast.parse(str(text), mode="eval"))


@lru_cache(maxsize=1)
def wh_constants() -> dict[str, float]:
    """Return the ISO 8041 W_h constants ``f1_hz, f2_hz, Q1, Q2, f3_hz, f4_hz, Q4, K``.

    Examples
    --------
    >>> round(wh_constants()["f1_hz"], 4)
    6.3096
    """
    raw = thesis_values()["iso_8041_Wh_filter"]
    return {name: _evaluate(value) for name, value in raw.items()}


@lru_cache(maxsize=1)
def wh_filter() -> tuple[np.ndarray, np.ndarray]:
    """Return the analog W_h filter as polynomial coefficients ``(b, a)`` in ``s`` (rad/s).

    Examples
    --------
    >>> b, a = wh_filter()
    >>> len(b), len(a)
    (4, 7)
    """
    c = wh_constants()
    w1, w2 = 2 * np.pi * c["f1_hz"], 2 * np.pi * c["f2_hz"]
    w3, w4 = 2 * np.pi * c["f3_hz"], 2 * np.pi * c["f4_hz"]
    high_b, high_a = [1.0, 0.0, 0.0], [1.0, w1 / c["Q1"], w1**2]
    low_b, low_a = [w2**2], [1.0, w2 / c["Q2"], w2**2]
    trans_b = [c["K"] / w3, c["K"]]
    trans_a = [1.0 / w4**2, 1.0 / (c["Q4"] * w4), 1.0]
    b = np.polymul(np.polymul(high_b, low_b), trans_b)
    a = np.polymul(np.polymul(high_a, low_a), trans_a)
    return b, a


def wh_weighting(f_hz: Any) -> np.ndarray:
    """Return the hand-arm weighting factor ``|W_h(f)|`` (dimensionless).

    Parameters
    ----------
    f_hz : array_like
        Frequencies (Hz), any shape.

    Returns
    -------
    ndarray
        ``|H(i 2 pi f)|`` of :func:`wh_filter`, the shape of ``f_hz``.

    Examples
    --------
    >>> round(float(wh_weighting(10 ** 1.6)), 3)   # 40 Hz, Table A.2: 0.411
    0.411
    """
    f = np.asarray(f_hz, dtype=float)
    b, a = wh_filter()
    s = 1j * (2 * np.pi * f.reshape(-1))
    h = np.polyval(b, s) / np.polyval(a, s)  # scipy.signal.freqs's evaluation, to the last bit
    return np.abs(h).reshape(f.shape)


def band_centre_hz(n: Any) -> np.ndarray:
    """Exact one-third-octave centre frequency ``10**(n/10)`` Hz of band number ``n``.

    Parameters
    ----------
    n : int or array_like
        Band numbers (band 20 is 100 Hz).

    Returns
    -------
    ndarray
        Centre frequencies (Hz), the shape of ``n``.

    Examples
    --------
    >>> float(band_centre_hz(20))
    100.0
    """
    return 10.0 ** (np.asarray(n, dtype=float) / 10.0)


def nominal_band_centre_hz(n: Any) -> np.ndarray:
    """Nominal (preferred-number) centre frequency of band ``n``: 6.3, 8, 10, 12.5 ... Hz.

    Parameters
    ----------
    n : int or array_like
        Band numbers.

    Returns
    -------
    ndarray
        The nominal centres (Hz) that standards and measurements print, the shape of ``n``.

    Examples
    --------
    >>> nominal_band_centre_hz([8, 9, 31]).tolist()
    [6.3, 8.0, 1250.0]
    """
    bands = np.asarray(n, dtype=int)
    mantissa = np.asarray(_R10)[np.mod(bands, 10)]
    return np.round(mantissa * 10.0 ** np.floor_divide(bands, 10), 10)


def band_numbers(bands: Any) -> np.ndarray:
    """Return the inclusive band numbers of a range name or ``(first, last)`` pair.

    Parameters
    ----------
    bands : {"low", "medium", "high"} or (int, int)
        A named range of :data:`RANGES` or first and last band numbers,
        within :data:`BAND_LIMITS`.

    Returns
    -------
    ndarray of int
        The band numbers, first to last.

    Raises
    ------
    FrequencyError
        For an unknown name, non-integer bands, reversed or out-of-limit bands.

    Examples
    --------
    >>> band_numbers("low").tolist()
    [6, 7, 8, 9, 10, 11, 12, 13, 14]
    """
    if isinstance(bands, str):
        if bands not in RANGES:
            raise FrequencyError(f"range = {bands!r} is not a named range; allowed: {', '.join(RANGES)}")
        lo, hi = RANGES[bands]
    else:
        try:
            lo, hi = bands
            if float(lo) != int(lo) or float(hi) != int(hi):
                raise ValueError
            lo, hi = int(lo), int(hi)
        except (TypeError, ValueError):
            raise FrequencyError(
                f"bands = {bands!r} is not allowed: give a range name or two integer band numbers"
            ) from None
        if not (BAND_LIMITS[0] <= lo <= hi <= BAND_LIMITS[1]):
            raise FrequencyError(
                f"bands = ({lo}, {hi}) is not allowed: need {BAND_LIMITS[0]} <= first <= last <= {BAND_LIMITS[1]}"
            )
    return np.arange(lo, hi + 1)
