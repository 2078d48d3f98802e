"""Input checks shared by the solvers and metrics."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import AvgloveError, FrequencyError
from ..limits import MAX_FREQUENCY_HZ

__all__ = ["as_frequencies_hz", "as_positive_float", "MAX_FREQUENCY_HZ"]


def as_frequencies_hz(f_hz: Any, name: str = "f_hz") -> np.ndarray:
    """Return ``f_hz`` as a 1-D float array of finite frequencies from 0 to :data:`MAX_FREQUENCY_HZ`.

    Parameters
    ----------
    f_hz : array_like
        Frequencies (Hz).
    name : str, default "f_hz"
        The argument's name, as messages give it.

    Returns
    -------
    ndarray
        The frequencies, 1-D, as floats.

    Raises
    ------
    FrequencyError
        If the values are not numbers, not finite, negative, empty or not 1-D.

    Examples
    --------
    >>> as_frequencies_hz([10, 100.0])
    array([ 10., 100.])
    >>> as_frequencies_hz([-1.0], "--freq")
    Traceback (most recent call last):
    ...
    avglove.errors.FrequencyError: --freq = -1.0 is not allowed: frequencies must be from 0 to 100000 Hz
    """
    try:
        array = np.asarray(f_hz, dtype=float)
    except (TypeError, ValueError):
        raise FrequencyError(f"{name} = {f_hz!r} is not a number or a list of numbers") from None
    array = np.atleast_1d(array)
    if array.ndim != 1 or array.size == 0:
        raise FrequencyError(f"{name} must be a non-empty 1-D list of frequencies; got shape {array.shape}")
    bad = ~np.isfinite(array) | (array < 0) | (array > MAX_FREQUENCY_HZ)
    if np.any(bad):
        raise FrequencyError(
            f"{name} = {float(array[bad][0])!r} is not allowed: frequencies must be "
            f"from 0 to {MAX_FREQUENCY_HZ:g} Hz"
        )
    return array


def as_positive_float(value: Any, name: str) -> float:
    """Return ``value`` as a finite float > 0, or raise naming ``name``.

    Parameters
    ----------
    value : object
        The value.
    name : str
        Its name, as messages give it.

    Returns
    -------
    float
        The value as a float.

    Examples
    --------
    >>> as_positive_float("2.5", "Z_0")
    2.5
    >>> as_positive_float(0, "Z_0")
    Traceback (most recent call last):
    ...
    avglove.errors.AvgloveError: Z_0 = 0.0 is not allowed: it must be finite and > 0
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise AvgloveError(f"{name} = {value!r} is not a number") from None
    if not np.isfinite(number) or number <= 0:
        raise AvgloveError(f"{name} = {number!r} is not allowed: it must be finite and > 0")
    return number
