"""Base-motion signals: band-limited Gaussian random acceleration (Sec. 3.2)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .core.checks import as_positive_float
from .errors import AvgloveError
from .thesis import thesis_values

__all__ = ["RandomExcitation", "band_limited_noise", "DEFAULT_PSD"]

DEFAULT_PSD = float(thesis_values()["random_excitation_psd_m2_s4_per_hz"])
"""The thesis's flat PSD of the random base acceleration, 3.0 (m/s^2)^2/Hz."""


@dataclass(frozen=True, eq=False)
class RandomExcitation:
    """A sampled random base acceleration.

    Attributes
    ----------
    t_s : ndarray
        Sample times (s).
    acceleration_m_s2 : ndarray
        The samples (m/s^2).
    fs_hz : float
    psd : float
        One-sided PSD in the band ((m/s^2)^2/Hz).
    band_hz : (float, float)

    Examples
    --------
    >>> import numpy as np
    >>> e = band_limited_noise(1.0, 4096.0, rng=np.random.default_rng(1))
    >>> e.t_s.size, e.band_hz
    (4096, (4.0, 1250.0))
    """

    t_s: np.ndarray
    acceleration_m_s2: np.ndarray
    fs_hz: float
    psd: float
    band_hz: tuple[float, float]

    @property
    def rms_m_s2(self) -> float:
        """The expected r.m.s. value ``sqrt(psd (f_hi - f_lo))``."""
        return float(np.sqrt(self.psd * (self.band_hz[1] - self.band_hz[0])))


def band_limited_noise(
    duration_s: float,
    fs_hz: float,
    psd: float = DEFAULT_PSD,
    band_hz: tuple[float, float] = (4.0, 1250.0),
    *,
    rng: np.random.Generator,
) -> RandomExcitation:
    """Gaussian random acceleration with a flat one-sided PSD inside a band, zero outside.

    White Gaussian samples of variance ``psd fs / 2`` (one-sided PSD ``psd``)
    are band-limited by zeroing their FFT outside ``band_hz``.

    Parameters
    ----------
    duration_s : float
        Record length (s).
    fs_hz : float
        Sample rate (Hz); the band must lie below the Nyquist frequency ``fs/2``.
    psd : float, default 3.0
        One-sided PSD in the band, (m/s^2)^2/Hz.
    band_hz : (float, float), default (4, 1250)
        Lower and upper band edges (Hz).
    rng : numpy.random.Generator
        The source of randomness (seeded by the caller).

    Returns
    -------
    RandomExcitation
        The samples, their times and the settings.

    Examples
    --------
    >>> import numpy as np
    >>> e = band_limited_noise(20.0, 4000.0, rng=np.random.default_rng(1))
    >>> bool(abs(e.acceleration_m_s2.std() / e.rms_m_s2 - 1) < 0.02)
    True
    """
    if not isinstance(rng, np.random.Generator):
        raise AvgloveError(f"rng = {rng!r} is not a numpy.random.Generator")
    duration = as_positive_float(duration_s, "duration_s")
    fs = as_positive_float(fs_hz, "fs_hz")
    level = as_positive_float(psd, "psd")
    lo, hi = (float(v) for v in band_hz)
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo < hi):
        raise AvgloveError(f"band = ({lo!r}, {hi!r}) Hz is not allowed: need 0 <= low < high")
    if hi >= fs / 2:
        raise AvgloveError(
            f"fs = {fs!r} Hz cannot resolve the band up to {hi!r} Hz: need fs > {2 * hi!r} Hz (Nyquist)"
        )
    n = int(round(duration * fs))
    if n < 16:
        raise AvgloveError(f"duration = {duration!r} s at fs = {fs!r} Hz gives {n} samples; need at least 16")
    white = rng.normal(0.0, np.sqrt(level * fs / 2.0), n)
    spectrum = np.fft.rfft(white)
    f = np.fft.rfftfreq(n, 1.0 / fs)
    spectrum[(f < lo) | (f > hi)] = 0.0
    samples = np.fft.irfft(spectrum, n)
    return RandomExcitation(np.arange(n) / fs, samples, fs, level, (lo, hi))
