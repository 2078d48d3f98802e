"""What drives a model: random base motion (Sec. 3.2) and a tool's operating forces.

Base motion: band-limited Gaussian random acceleration (:func:`band_limited_noise`).

Operating forces of a hand-held tool, each as its harmonics (:class:`ForceHarmonics`),
``F(t) = F_mean + sum_k Re(F_k e^{i 2 pi f_k t})``:

- :class:`RotatingUnbalance`: an unbalance ``m e`` (kg m) turning at ``f``: one harmonic
  of amplitude ``m e (2 pi f)^2`` along the axis considered;
- :class:`PulseTrain`: a percussive mechanism's blows at ``f_b``, each a half-sine or a
  rectangle of peak ``P`` and length ``tau``, or one measured period
  (:class:`PulseRecord`); its Fourier series to ``H`` harmonics, in closed form, with
  the r.m.s. of the harmonics left out computed exactly (Parseval);
- :func:`force_spectrum`: measured tones (frequency, amplitude).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .core.checks import as_positive_float
from .errors import AvgloveError
from .limits import DEFAULT_PSD, MAX_FORCE_N

__all__ = [
    "RandomExcitation",
    "band_limited_noise",
    "DEFAULT_PSD",
    "ForceHarmonics",
    "RotatingUnbalance",
    "PulseTrain",
    "PulseRecord",
    "PULSE_SHAPES",
    "force_spectrum",
]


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


PULSE_SHAPES = ("half-sine", "rectangle")
"""The closed-form blow shapes of :class:`PulseTrain`."""


@dataclass(frozen=True, eq=False)
class ForceHarmonics:
    """A periodic or multi-tone force as its harmonics: ``F(t) = mean_n + sum_k Re(amplitude_n[k] e^{i omega_k t})``.

    Attributes
    ----------
    f_hz : ndarray, shape (K,)
        The harmonics' frequencies (Hz), > 0.
    amplitude_n : ndarray, complex, shape (K,)
        Their complex amplitudes (N): peak values, with phase.
    mean_n : float
        The mean force (N); it deflects the hand statically and adds no vibration.
    truncated_rms_n : float
        The r.m.s. (N) of the harmonics left out (0 where every tone is kept).
    description : str
        What the force is, in words.

    Examples
    --------
    >>> h = RotatingUnbalance(unbalance_kg_m=1e-3, rotation_hz=50.0).harmonics()
    >>> h.f_hz, round(float(abs(h.amplitude_n[0])), 2), bool(h.rms_n == abs(h.amplitude_n[0]) / 2**0.5)
    (array([50.]), 98.7, True)
    """

    f_hz: np.ndarray
    amplitude_n: np.ndarray
    mean_n: float
    truncated_rms_n: float
    description: str

    def __post_init__(self) -> None:
        if not np.any(np.abs(np.asarray(self.amplitude_n)) > 0):
            raise AvgloveError(
                "the force is 0 at every frequency (a constant or all-zero record): nothing drives the tool; "
                "give a force that varies"
            )

    @property
    def rms_n(self) -> float:
        """The r.m.s. (N) of the harmonics kept, about the mean: ``sqrt(sum |F_k|^2 / 2)``."""
        return float(np.sqrt(np.sum(np.abs(self.amplitude_n) ** 2) / 2))

    @property
    def n_harmonics(self) -> int:
        """The number of harmonics (tones) kept."""
        return int(self.f_hz.size)


@dataclass(frozen=True)
class RotatingUnbalance:
    """A rotating unbalance ``m e`` (kg m) at ``rotation_hz``: the force ``m e omega^2 cos(omega t)`` on one axis.

    Attributes
    ----------
    unbalance_kg_m : float
        The unbalance ``m e`` (kg m), > 0.
    rotation_hz : float
        The rotation frequency (Hz), > 0.

    Examples
    --------
    >>> f = RotatingUnbalance(2e-4, 100.0)
    >>> round(f.amplitude_n, 3)
    78.957
    """

    unbalance_kg_m: float
    rotation_hz: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "unbalance_kg_m", as_positive_float(self.unbalance_kg_m, "unbalance_kg_m"))
        object.__setattr__(self, "rotation_hz", as_positive_float(self.rotation_hz, "rotation_hz"))

    @property
    def amplitude_n(self) -> float:
        """The force amplitude ``m e (2 pi f)^2`` (N)."""
        return self.unbalance_kg_m * (2 * np.pi * self.rotation_hz) ** 2

    def harmonics(self, n: int | None = None) -> ForceHarmonics:
        """The one harmonic (``n`` is accepted for a common interface and ignored: nothing is left out)."""
        return ForceHarmonics(
            f_hz=np.array([self.rotation_hz]),
            amplitude_n=np.array([self.amplitude_n + 0j]),
            mean_n=0.0,
            truncated_rms_n=0.0,
            description=f"rotating unbalance {self.unbalance_kg_m:g} kg m at {self.rotation_hz:g} Hz",
        )

    def value(self, t_s: np.ndarray) -> np.ndarray:
        """The force (N) at times ``t_s`` (s)."""
        return self.amplitude_n * np.cos(2 * np.pi * self.rotation_hz * np.asarray(t_s, dtype=float))


def _check_harmonic_count(n: int) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= 100_000:
        raise AvgloveError(f"harmonics = {n!r} is not allowed: an integer from 1 to 100000")
    return int(n)


def _tail_rms(mean_square_ac: float, kept: np.ndarray) -> float:
    """``sqrt(<F^2> - F_mean^2 - sum |F_k|^2 / 2)`` (N), never below the rounding of the difference."""
    rest = mean_square_ac - np.sum(np.abs(kept) ** 2) / 2
    return float(np.sqrt(max(rest, 0.0) + 8 * np.finfo(float).eps * mean_square_ac))


@dataclass(frozen=True)
class PulseTrain:
    """Blows of a percussive tool: a pulse of ``peak_force_n`` and length ``pulse_s`` every ``1 / blow_hz``.

    Attributes
    ----------
    blow_hz : float
        Blow frequency (Hz), > 0.
    peak_force_n : float
        Peak force of a blow (N), > 0.
    pulse_s : float
        Length of a blow (s), > 0 and at most one period.
    shape : {"half-sine", "rectangle"}
        ``P sin(pi t / tau)`` or ``P`` for ``0 <= t < tau``; 0 for the rest of the period.

    Examples
    --------
    >>> train = PulseTrain(blow_hz=40.0, peak_force_n=800.0, pulse_s=3e-3)
    >>> h = train.harmonics(50)
    >>> round(h.mean_n, 3), h.n_harmonics   # P 2 tau / (pi T)
    (61.115, 50)
    >>> h.truncated_rms_n < 0.01 * h.rms_n
    True
    """

    blow_hz: float
    peak_force_n: float
    pulse_s: float
    shape: str = "half-sine"

    def __post_init__(self) -> None:
        object.__setattr__(self, "blow_hz", as_positive_float(self.blow_hz, "blow_hz"))
        object.__setattr__(self, "peak_force_n", as_positive_float(self.peak_force_n, "peak_force_n"))
        object.__setattr__(self, "pulse_s", as_positive_float(self.pulse_s, "pulse_s"))
        if self.shape not in PULSE_SHAPES:
            raise AvgloveError(f"shape = {self.shape!r} is not allowed; allowed: {', '.join(PULSE_SHAPES)}")
        if self.pulse_s > 1 / self.blow_hz:
            raise AvgloveError(
                f"pulse_s = {self.pulse_s:g} s is longer than the blow period 1 / {self.blow_hz:g} Hz = "
                f"{1 / self.blow_hz:g} s"
            )

    @property
    def period_s(self) -> float:
        """The blow period (s)."""
        return 1 / self.blow_hz

    def _integral(self, nu: np.ndarray) -> np.ndarray:
        """``int_0^tau f(t) e^{-i nu t} dt`` of one blow, in closed form (no cancellation near ``nu = pi / tau``)."""
        tau, P = self.pulse_s, self.peak_force_n
        if self.shape == "rectangle":
            return P * tau * np.exp(-0.5j * nu * tau) * np.sinc(nu * tau / (2 * np.pi))
        a = np.pi / tau
        return P * np.pi * np.exp(-0.5j * nu * tau) * np.sinc((a - nu) / (2 * a)) / (a + nu)

    def _mean_square(self) -> float:
        """``<F^2>`` over a period (N^2)."""
        share = self.pulse_s / self.period_s
        return self.peak_force_n**2 * share * (0.5 if self.shape == "half-sine" else 1.0)

    def harmonics(self, n: int) -> ForceHarmonics:
        """The mean and the first ``n`` harmonics (``k f_b``, k = 1 .. n), and the r.m.s. of the rest.

        Parameters
        ----------
        n : int
            The number of harmonics kept, 1 to 100000.

        Returns
        -------
        ForceHarmonics
        """
        n = _check_harmonic_count(n)
        k = np.arange(1, n + 1)
        omega = 2 * np.pi * self.blow_hz
        amplitude = 2 * self.blow_hz * self._integral(k * omega)
        mean = float(self.blow_hz * self._integral(np.zeros(1))[0].real)
        return ForceHarmonics(
            f_hz=k * self.blow_hz,
            amplitude_n=amplitude,
            mean_n=mean,
            truncated_rms_n=_tail_rms(self._mean_square() - mean**2, amplitude),
            description=(
                f"{self.shape} blows of {self.peak_force_n:g} N for {self.pulse_s * 1e3:g} ms "
                f"at {self.blow_hz:g} Hz, {n} harmonics"
            ),
        )

    def value(self, t_s: np.ndarray) -> np.ndarray:
        """The force (N) at times ``t_s`` (s): the pulse where ``t mod T < tau``, else 0."""
        phase = np.mod(np.asarray(t_s, dtype=float), self.period_s)
        inside = phase < self.pulse_s
        pulse = np.sin(np.pi * phase / self.pulse_s) if self.shape == "half-sine" else np.ones_like(phase)
        return np.where(inside, self.peak_force_n * pulse, 0.0)

    def breakpoints(self, t_end_s: float) -> np.ndarray:
        """The times in ``[0, t_end_s]`` where a blow starts or ends (the force's kinks or jumps)."""
        starts = np.arange(0.0, t_end_s, self.period_s)
        return np.unique(np.concatenate([starts, starts + self.pulse_s, [t_end_s]]).clip(0.0, t_end_s))


@dataclass(frozen=True, eq=False)
class PulseRecord:
    """One measured period of a periodic force, sampled evenly, repeated at ``blow_hz``.

    Attributes
    ----------
    blow_hz : float
        The repetition frequency (Hz), > 0.
    force_n : ndarray, shape (N,)
        The force over one period (N), N >= 4 samples at ``t = j / (N blow_hz)``.

    Examples
    --------
    A record of a half-sine blow gives its series, to the record's resolution:

    >>> import numpy as np
    >>> exact = PulseTrain(40.0, 800.0, 3e-3)
    >>> t = np.arange(4096) / (4096 * 40.0)
    >>> record = PulseRecord(40.0, exact.value(t)).harmonics(20)
    >>> bool(np.allclose(record.amplitude_n, exact.harmonics(20).amplitude_n, atol=1e-2))
    True
    """

    blow_hz: float
    force_n: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "blow_hz", as_positive_float(self.blow_hz, "blow_hz"))
        force = np.asarray(self.force_n, dtype=float)
        if force.ndim != 1 or force.size < 4 or not np.all(np.isfinite(force)):
            raise AvgloveError("force_n must be at least 4 finite samples of one period")
        if np.any(np.abs(force) > MAX_FORCE_N):
            raise AvgloveError(f"force_n must be at most {MAX_FORCE_N:g} N in magnitude")
        object.__setattr__(self, "force_n", force)

    def harmonics(self, n: int) -> ForceHarmonics:
        """The mean and the first ``n`` harmonics of the record (at most below its Nyquist frequency)."""
        n = _check_harmonic_count(n)
        N = self.force_n.size
        c = np.fft.rfft(self.force_n) / N
        top = (N - 1) // 2  # harmonics with a full (not Nyquist-folded) amplitude
        if n > top:
            raise AvgloveError(f"harmonics = {n} is more than a record of {N} samples holds: at most {top}")
        amplitude = 2 * c[1 : n + 1]
        mean = float(c[0].real)
        return ForceHarmonics(
            f_hz=np.arange(1, n + 1) * self.blow_hz,
            amplitude_n=amplitude,
            mean_n=mean,
            truncated_rms_n=_tail_rms(float(np.mean(self.force_n**2)) - mean**2, amplitude),
            description=f"a measured period of {N} samples at {self.blow_hz:g} Hz, {n} harmonics",
        )


def force_spectrum(f_hz: np.ndarray, amplitude_n: np.ndarray) -> ForceHarmonics:
    """Measured force tones as harmonics: every tone is kept, so nothing is truncated.

    Parameters
    ----------
    f_hz : array_like, shape (K,)
        The tones' frequencies (Hz), > 0 and distinct.
    amplitude_n : array_like, shape (K,)
        Their peak amplitudes (N), >= 0.

    Returns
    -------
    ForceHarmonics

    Examples
    --------
    >>> force_spectrum([50.0, 100.0], [30.0, 10.0]).rms_n == (500.0) ** 0.5
    True
    """
    f = np.asarray(f_hz, dtype=float)
    a = np.asarray(amplitude_n, dtype=float)
    if f.ndim != 1 or f.size == 0 or f.shape != a.shape:
        raise AvgloveError("f_hz and amplitude_n must be 1-D of the same length, at least one tone")
    if not (np.all(np.isfinite(f)) and np.all(f > 0)):
        raise AvgloveError("every frequency_hz must be finite and > 0 Hz")
    if np.unique(f).size != f.size:
        raise AvgloveError("a frequency_hz appears twice: give each tone once")
    if not (np.all(np.isfinite(a)) and np.all(a >= 0) and np.all(a <= MAX_FORCE_N)):
        raise AvgloveError(f"every amplitude_n must be from 0 to {MAX_FORCE_N:g} N")
    return ForceHarmonics(
        f_hz=f, amplitude_n=a + 0j, mean_n=0.0, truncated_rms_n=0.0, description=f"{f.size} measured tones"
    )
