"""Frequency-response estimation from sampled input and output records (H1, coherence)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import signal

from ..errors import AvgloveError

__all__ = ["H1Estimate", "h1_estimate", "segment_length", "MIN_AVERAGES"]

MIN_AVERAGES = 8
"""Fewest Welch segments (50% overlap) accepted for an estimate."""


@dataclass(frozen=True, eq=False)
class H1Estimate:
    """``H1 = G_xy / G_xx`` and the coherence ``|G_xy|^2 / (G_xx G_yy)`` per frequency.

    ``H`` has shape (F,) for one output or (F, p) for several.

    Attributes
    ----------
    frequency_hz : ndarray, shape (F,)
        The estimate's frequencies (Hz).
    H : ndarray, complex
        ``G_xy / G_xx``.
    coherence : ndarray
        ``|G_xy|^2 / (G_xx G_yy)``, from 0 to 1.
    n_averages : int
        The Welch segments averaged.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.random.default_rng(1).standard_normal(8192)
    >>> e = h1_estimate(x, 2 * x, 1024.0, resolution_hz=8.0)
    >>> float(np.round(np.abs(e.H[10]), 12)), e.n_averages
    (2.0, 127)
    """

    frequency_hz: np.ndarray
    H: np.ndarray
    coherence: np.ndarray
    n_averages: int


def segment_length(fs_hz: float, resolution_hz: float) -> int:
    """The Welch segment: the power of two whose resolution ``fs / n`` is at most ``resolution_hz``.

    Parameters
    ----------
    fs_hz : float
        Sample rate (Hz).
    resolution_hz : float
        Largest acceptable frequency spacing (Hz).

    Returns
    -------
    int
        Samples per segment.

    Examples
    --------
    >>> segment_length(4096.0, 1.25)
    4096
    """
    return int(2 ** np.ceil(np.log2(fs_hz / resolution_hz)))


def h1_estimate(x: Any, y: Any, fs_hz: float, resolution_hz: float = 1.25) -> H1Estimate:
    """Estimate the frequency response from input ``x`` to outputs ``y`` (Welch, Hann, 50% overlap).

    Parameters
    ----------
    x : array_like, shape (T,)
        Input samples.
    y : array_like, shape (T,) or (T, p)
        Output samples.
    fs_hz : float
        Sample rate (Hz).
    resolution_hz : float, default 1.25
        Largest acceptable frequency spacing; the segment is the next power of two.

    Returns
    -------
    H1Estimate
        The estimate, its coherence and the averages.

    Raises
    ------
    AvgloveError
        If the record is too short for the resolution (fewer than
        :data:`MIN_AVERAGES` segments).

    Examples
    --------
    A pure gain of 2 is estimated exactly, with coherence 1:

    >>> import numpy as np
    >>> x = np.random.default_rng(0).normal(size=40000)
    >>> e = h1_estimate(x, 2 * x, 1000.0, resolution_hz=2.0)
    >>> bool(np.allclose(e.H, 2)), bool(np.allclose(e.coherence, 1))
    (True, True)
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    nperseg = segment_length(fs_hz, resolution_hz)
    n_avg = 2 * x.size // nperseg - 1
    if n_avg < MIN_AVERAGES:
        need = (MIN_AVERAGES + 1) * nperseg / 2 / fs_hz
        raise AvgloveError(
            f"a record of {x.size / fs_hz:.6g} s at {fs_hz:.6g} Hz is too short for {resolution_hz:.6g} Hz "
            f"resolution: need at least {need:.6g} s ({MIN_AVERAGES} averages of {nperseg} samples)"
        )
    kw = dict(fs=fs_hz, window="hann", nperseg=nperseg, noverlap=nperseg // 2, detrend=False, axis=0)
    f, Gxx = signal.welch(x, **kw)
    yy = y if y.ndim == 2 else y[:, None]
    _, Gxy = signal.csd(x[:, None], yy, **kw)
    _, Gyy = signal.welch(yy, **kw)
    with np.errstate(divide="ignore", invalid="ignore"):
        H = Gxy / Gxx[:, None]
        coherence = np.abs(Gxy) ** 2 / (Gxx[:, None] * Gyy)
    coherence = np.nan_to_num(coherence, nan=0.0)
    if y.ndim == 1:
        H, coherence = H[:, 0], coherence[:, 0]
    return H1Estimate(frequency_hz=f, H=H, coherence=coherence, n_averages=n_avg)
