"""Hand-arm vibration exposure (ISO 5349-1, Directive 2002/44/EC), at the handle and predicted at the hand.

- ``a_hw``: the W_h-weighted r.m.s. acceleration. For a one-third-octave
  spectrum of band r.m.s. values ``a_i`` it is ``sqrt(sum((W_h(f_i) a_i)^2))``
  (ISO 5349-1 Eq. A.1); for a sampled record it is the r.m.s. of the record
  weighted by ``|W_h(f)|`` in the frequency domain (Parseval).
- ``A(8) = a_hv sqrt(T / 8 h)`` for a daily duration ``T``. Here one axis is
  predicted, so ``a_hv`` is the ``a_hw`` of that axis (the other two taken
  as zero); :mod:`avglove.metrics.triaxial` takes the three axes of a
  triaxial record together, ``a_hv = sqrt(a_hwx^2 + a_hwy^2 + a_hwz^2)``.
- The EU Directive 2002/44/EC daily exposure action value is 2.5 m/s^2 and
  the limit value 5 m/s^2; a value is reached after ``8 h (value / a_hv)^2``.

Prediction at the palm and fingers uses the model's transfer functions. A
record measured **at the column base** is the base acceleration itself. A
record measured **at the handle** (steering wheel) is taken as the handle
motion of the ungloved system, as ISO 5349-2 measures it with a bare hand;
the base motion follows from the ungloved model, and both the gloved and
ungloved hands are predicted from that base motion.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.checks import as_frequencies_hz, as_positive_float
from ..core.handarm import GLOVED, UNGLOVED
from ..core.model import Model
from ..errors import AvgloveError
from ..limits import EU_ACTION_VALUE_M_S2, EU_LIMIT_VALUE_M_S2, MIN_SIGNAL_RATE_HZ
from ..solvers.harmonic import harmonic_response
from ..solvers.timeseries import as_uniform_time
from .weighting import wh_weighting

__all__ = [
    "ACTION_VALUE",
    "LIMIT_VALUE",
    "MIN_SIGNAL_RATE_HZ",
    "Exposure",
    "ExposureResult",
    "weighted_rms_spectrum",
    "weighted_rms_signal",
    "daily_exposure",
    "hours_to_reach",
    "exposure_points",
    "exposure_verdict",
    "DailyExposure",
    "daily_exposure_of_tasks",
    "checked_record",
    "predict_exposure",
]

ACTION_VALUE = EU_ACTION_VALUE_M_S2
"""Directive 2002/44/EC daily exposure action value A(8), m/s^2 (:data:`avglove.limits.EU_ACTION_VALUE_M_S2`)."""
LIMIT_VALUE = EU_LIMIT_VALUE_M_S2
"""Directive 2002/44/EC daily exposure limit value A(8), m/s^2 (:data:`avglove.limits.EU_LIMIT_VALUE_M_S2`)."""

_PLACES = ("handle", "base")
_CHUNK = 20000


def weighted_rms_spectrum(f_hz: Any, a_rms: Any) -> float:
    """``a_hw = sqrt(sum((W_h(f_i) a_i)^2))`` of a one-third-octave band spectrum (m/s^2).

    Parameters
    ----------
    f_hz : array_like
        Band centre frequencies (Hz).
    a_rms : array_like
        Band r.m.s. accelerations (m/s^2).

    Returns
    -------
    float
        ``a_hw`` (m/s^2).

    Examples
    --------
    >>> round(weighted_rms_spectrum([10.0], [2.0]), 4)   # W_h(10 Hz) = 0.9514
    1.9028
    """
    f = as_frequencies_hz(f_hz, "frequency_hz")
    a = np.asarray(a_rms, dtype=float)
    return float(np.sqrt(np.sum((wh_weighting(f) * a) ** 2)))


def _weighted_power(spectrum: np.ndarray, f: np.ndarray, n: int) -> float:
    """Mean square of a real record from its ``rfft`` weighted by ``|W_h|`` (Parseval)."""
    weighted = np.abs(spectrum * wh_weighting(f)) ** 2
    double = np.full(f.size, 2.0)
    double[0] = 1.0
    if n % 2 == 0:
        double[-1] = 1.0
    return float(np.sum(double * weighted) / n**2)


def weighted_rms_signal(a_m_s2: Any, fs_hz: float) -> float:
    """W_h-weighted r.m.s. acceleration of a sampled record (m/s^2), by Parseval.

    Parameters
    ----------
    a_m_s2 : array_like
        The acceleration samples (m/s^2).
    fs_hz : float
        Their sample rate (Hz).

    Returns
    -------
    float
        ``a_hw`` (m/s^2).

    Examples
    --------
    A 10 Hz sine of amplitude 2 m/s^2 (r.m.s. sqrt(2)) sampled at 1 kHz for 10 s:

    >>> import numpy as np
    >>> t = np.arange(10000) / 1000.0
    >>> round(weighted_rms_signal(2 * np.sin(2 * np.pi * 10 * t), 1000.0), 4)
    1.3455
    """
    fs = as_positive_float(fs_hz, "fs_hz")
    a = np.asarray(a_m_s2, dtype=float)
    spectrum = np.fft.rfft(a)
    return float(np.sqrt(_weighted_power(spectrum, np.fft.rfftfreq(a.size, 1 / fs), a.size)))


def daily_exposure(a_hv: float, hours: float) -> float:
    """``A(8) = a_hv sqrt(T / 8 h)`` (m/s^2) for ``hours`` of exposure a day.

    Parameters
    ----------
    a_hv : float
        The vibration total value (m/s^2).
    hours : float
        Daily exposure time (h).

    Returns
    -------
    float
        ``A(8)`` (m/s^2).

    Examples
    --------
    >>> daily_exposure(4.0, 2.0)
    2.0
    """
    return float(a_hv) * float(np.sqrt(as_positive_float(hours, "hours") / 8.0))


def hours_to_reach(a_hv: float, value: float) -> float:
    """Daily hours after which ``A(8)`` reaches ``value``: ``8 (value / a_hv)^2`` (inf for no vibration).

    Parameters
    ----------
    a_hv : float
        The vibration total value (m/s^2).
    value : float
        The ``A(8)`` reached (m/s^2): an EU action or limit value.

    Returns
    -------
    float
        Hours a day.

    Examples
    --------
    >>> hours_to_reach(5.0, 2.5)
    2.0
    """
    return float("inf") if a_hv <= 0 else 8.0 * (float(value) / float(a_hv)) ** 2


def exposure_points(a_hv: float, hours: float) -> float:
    """Exposure points of one task: ``(a_hv / 2.5 m/s^2)^2 T / 8 h x 100`` (100 points is the action value).

    Parameters
    ----------
    a_hv : float
        The task's vibration total value (m/s^2).
    hours : float
        Its daily duration (h).

    Returns
    -------
    float
        The points; they add over tasks, and ``A(8) = 2.5 sqrt(points / 100)`` m/s^2.

    Examples
    --------
    >>> exposure_points(5.0, 2.0)
    100.0
    """
    return (float(a_hv) / ACTION_VALUE) ** 2 * as_positive_float(hours, "hours") / 8.0 * 100.0


def exposure_verdict(a_hv: float, hours: float) -> dict[str, Any]:
    """What a tool's vibration total value means for ``hours`` a day: ``A8``, ``exposure_points``, whether it
    exceeds the EU action and limit values, and the hours to reach each (inf for no vibration).

    Parameters
    ----------
    a_hv : float
        The vibration total value (m/s^2).
    hours : float
        Daily exposure (h).

    Returns
    -------
    dict

    Examples
    --------
    >>> exposure_verdict(5.0, 2.0)["A8"], exposure_verdict(5.0, 2.0)["hours_to_limit"]
    (2.5, 8.0)
    """
    a8 = daily_exposure(a_hv, hours)
    return {
        "A8": a8,
        "exposure_points": exposure_points(a_hv, hours),
        "exceeds_action": a8 > ACTION_VALUE,
        "exceeds_limit": a8 > LIMIT_VALUE,
        "hours_to_action": hours_to_reach(a_hv, ACTION_VALUE),
        "hours_to_limit": hours_to_reach(a_hv, LIMIT_VALUE),
    }


@dataclass(frozen=True)
class DailyExposure:
    """A day of several tasks: ``A(8) = sqrt(sum a_i^2 T_i / 8 h)`` and each task's share.

    Attributes
    ----------
    A8 : float
        The daily exposure ``A(8)`` (m/s^2).
    tasks : tuple of dict
        Per task: ``name``, ``a_hv`` (m/s^2), ``hours``, ``A8`` (the task alone, m/s^2), ``points``
        (:func:`exposure_points`) and ``share`` (its fraction of ``A(8)^2``).
    points : float
        The day's exposure points (the tasks' sum).

    Examples
    --------
    >>> day = daily_exposure_of_tasks([("drill", 4.0, 2.0), ("grind", 3.0, 1.0)])
    >>> round(day.A8, 4), [round(t["share"], 3) for t in day.tasks]
    (2.2638, [0.78, 0.22])
    """

    A8: float
    tasks: tuple[dict[str, Any], ...]
    points: float

    @property
    def exceeds_action(self) -> bool:
        """Whether ``A(8)`` is above the EU action value (2.5 m/s^2)."""
        return self.A8 > ACTION_VALUE

    @property
    def exceeds_limit(self) -> bool:
        """Whether ``A(8)`` is above the EU limit value (5 m/s^2)."""
        return self.A8 > LIMIT_VALUE

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``A8``, ``points``, ``exceeds_action``, ``exceeds_limit`` and ``tasks``."""
        return {
            "A8": self.A8,
            "points": self.points,
            "exceeds_action": self.exceeds_action,
            "exceeds_limit": self.exceeds_limit,
            "action_value": ACTION_VALUE,
            "limit_value": LIMIT_VALUE,
            "tasks": [dict(task) for task in self.tasks],
        }


def daily_exposure_of_tasks(tasks: Any) -> DailyExposure:
    """The daily exposure of several tasks, ``A(8) = sqrt(sum a_i^2 T_i / 8 h)`` (ISO 5349-1, Eq. 3).

    Parameters
    ----------
    tasks : iterable of (str, float, float)
        ``(name, a_hv in m/s^2, hours a day)`` per task; at least one, hours > 0 and 24 at most in all.

    Returns
    -------
    DailyExposure

    Examples
    --------
    >>> daily_exposure_of_tasks([("breaker", 10.0, 0.5)]).A8
    2.5
    """
    rows = [tuple(task) for task in tasks]
    if not rows:
        raise AvgloveError("tasks: give at least one (name, a_hv, hours)")
    out = []
    for name, a_hv, hours in rows:
        a = float(a_hv)
        if not (np.isfinite(a) and a >= 0):
            raise AvgloveError(f"task {name!r}: a_hv = {a_hv!r} must be finite and >= 0 m/s^2")
        out.append({"name": str(name), "a_hv": a, "hours": as_positive_float(hours, f"task {name!r} hours")})
    if sum(task["hours"] for task in out) > 24:
        raise AvgloveError(f"tasks: {sum(t['hours'] for t in out):g} hours in all is more than a day (24 h)")
    squares = np.array([task["a_hv"] ** 2 * task["hours"] / 8.0 for task in out])
    total = float(np.sum(squares))
    for task, square in zip(out, squares, strict=True):
        task["A8"] = float(np.sqrt(square))
        task["points"] = exposure_points(task["a_hv"], task["hours"])
        task["share"] = float(square / total) if total > 0 else 0.0
    return DailyExposure(A8=float(np.sqrt(total)), tasks=tuple(out), points=sum(t["points"] for t in out))


@dataclass(frozen=True)
class Exposure:
    """Exposure at one place: ``a_hw`` (m/s^2), ``A(8)`` (m/s^2) and hours to the EU values.

    Attributes
    ----------
    a_hw : float
        The W_h-weighted r.m.s. acceleration (m/s^2).
    A8 : float
        The daily exposure ``A(8)`` for :attr:`hours` a day (m/s^2).
    hours : float
        Daily exposure time (h).

    Examples
    --------
    >>> e = Exposure.of(5.0, 2.0)
    >>> e.A8, e.hours_to_action
    (2.5, 2.0)
    """

    a_hw: float
    A8: float
    hours: float

    @classmethod
    def of(cls, a_hw: float, hours: float) -> Exposure:
        return cls(a_hw=float(a_hw), A8=daily_exposure(a_hw, hours), hours=float(hours))

    @property
    def hours_to_action(self) -> float:
        return hours_to_reach(self.a_hw, ACTION_VALUE)

    @property
    def hours_to_limit(self) -> float:
        return hours_to_reach(self.a_hw, LIMIT_VALUE)

    def to_dict(self) -> dict[str, Any]:
        def finite(v: float) -> float | None:
            return v if np.isfinite(v) else None

        return {
            "a_hw": self.a_hw,
            "A8": self.A8,
            "exceeds_action": self.A8 > ACTION_VALUE,
            "exceeds_limit": self.A8 > LIMIT_VALUE,
            "hours_to_action": finite(self.hours_to_action),
            "hours_to_limit": finite(self.hours_to_limit),
        }


@dataclass(frozen=True)
class ExposureResult:
    """Exposure at the handle and, ungloved and gloved, at the palm and fingers.

    Attributes
    ----------
    handle : Exposure
        At the handle.
    palm, finger : dict of str to Exposure
        ``{"ungloved", "gloved"}`` at the palm and the fingers.
    measured_at : str
        ``"handle"`` or ``"base"``: where the input was measured.
    hours : float
        Daily exposure time (h).

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> r = predict_exposure(GEL_GLOVE, spectrum=([31.5, 63.0], [2.0, 1.0]), hours=4.0)
    >>> sorted(r.palm), r.measured_at
    (['gloved', 'ungloved'], 'handle')
    """

    handle: Exposure
    palm: dict[str, Exposure]
    finger: dict[str, Exposure]
    measured_at: str
    hours: float

    def to_dict(self) -> dict[str, Any]:
        """The CLI's JSON: ``handle``, ``palm``/``finger`` with ``ungloved``/``gloved``, the EU values."""
        return {
            "handle": self.handle.to_dict(),
            "palm": {k: v.to_dict() for k, v in self.palm.items()},
            "finger": {k: v.to_dict() for k, v in self.finger.items()},
            "action_value": ACTION_VALUE,
            "limit_value": LIMIT_VALUE,
            "hours": self.hours,
            "measured_at": self.measured_at,
            "a_hv": "single-axis model: a_hv = a_hw of the modelled axis",
        }


def _transfer(
    params: Mapping[str, Any], f_hz: np.ndarray, at: str, reference: Model, model: Model
) -> dict[str, np.ndarray]:
    """Complex ratios from the measured motion to handle, palm and finger, by model, chunked."""
    out: dict[str, list[np.ndarray]] = {
        k: [] for k in ("handle", "palm_ungloved", "palm_gloved", "finger_ungloved", "finger_gloved")
    }
    positive = f_hz > 0
    for start in range(0, f_hz.size, _CHUNK):
        f = f_hz[start : start + _CHUNK]
        fp = np.where(f > 0, f, 1.0)  # DC carries no weight (W_h(0) = 0)
        u = harmonic_response(reference.assemble(params), fp)
        g = harmonic_response(model.assemble(params), fp)
        measured = u.dof("z_H") if at == "handle" else np.ones(f.size)
        out["handle"].append(u.dof("z_H") / measured)
        for site in ("palm", "finger"):
            out[f"{site}_ungloved"].append(u.dof(site) / measured)
            out[f"{site}_gloved"].append(g.dof(site) / measured)
    return {k: np.where(positive, np.concatenate(v), 0.0) for k, v in out.items()}


def checked_record(
    signal: Any, fs_hz: float | None, t_s: Any, option: str = "signal"
) -> tuple[np.ndarray, float]:
    """An acceleration record as samples and its sample rate, checked as :func:`predict_exposure` takes it.

    Parameters
    ----------
    signal : array_like
        The samples (m/s^2): 1-D, at least 2, finite.
    fs_hz : float, optional
        The sample rate (Hz).
    t_s : array_like, optional
        The sample times (s), evenly spaced, instead of ``fs_hz``.
    option : str, default "signal"
        How messages name the record.

    Returns
    -------
    (ndarray, float)
        The samples and the sample rate (Hz).

    Raises
    ------
    AvgloveError
        For a record that is not 1-D and finite, times that are not even, or a rate below
        :data:`MIN_SIGNAL_RATE_HZ` (W_h weights content up to 1250 Hz).

    Examples
    --------
    >>> a, fs = checked_record([0.0, 1.0, 0.0], 5000.0, None)
    >>> a.size, fs
    (3, 5000.0)
    """
    a = np.asarray(signal, dtype=float)
    if a.ndim != 1 or a.size < 2 or np.any(~np.isfinite(a)):
        raise AvgloveError(f"{option}: the acceleration record must be 1-D, at least 2 samples, finite")
    t = as_uniform_time(t_s, fs_hz, a.size)
    fs = float((t.size - 1) / (t[-1] - t[0]))
    if not fs >= MIN_SIGNAL_RATE_HZ * (1 - 1e-9):
        raise AvgloveError(
            f"{option} is sampled at {fs:.6g} Hz: W_h weights content up to 1250 Hz, "
            f"so it needs a sample rate >= {MIN_SIGNAL_RATE_HZ:g} Hz"
        )
    return a, fs


def predict_exposure(
    params: Mapping[str, Any],
    *,
    spectrum: tuple[Any, Any] | None = None,
    signal: Any = None,
    fs_hz: float | None = None,
    t_s: Any = None,
    at: str = "handle",
    hours: float = 8.0,
    option: str = "signal",
    reference: Model = UNGLOVED,
    model: Model = GLOVED,
) -> ExposureResult:
    """Predict ``a_hw`` and ``A(8)`` at the handle, palm and fingers, without and with the glove.

    Parameters
    ----------
    params : Parameters or mapping
        One design.
    spectrum : (f_hz, a_rms), optional
        One-third-octave band centre frequencies (Hz) and band r.m.s.
        accelerations (m/s^2).
    signal : array_like, optional
        An acceleration record (m/s^2), with ``fs_hz`` or ``t_s``.
    at : {"handle", "base"}
        Where it was measured: the steering wheel or the column base.
    hours : float, default 8
        Daily exposure duration (h).
    option : str, default "signal"
        How messages name the record.
    fs_hz : float, optional
        Sample rate of ``signal`` (Hz).
    t_s : array_like, optional
        Sample times of ``signal`` (s), instead of ``fs_hz``.
    option : str, default "signal"
        The option that gave the input, as messages name it.
    reference, model : Model, optional
        The ungloved and gloved models (default the thesis's; a hand's ``on_wheel``).

    Returns
    -------
    ExposureResult

    Raises
    ------
    AvgloveError
        For a record sampled below :data:`MIN_SIGNAL_RATE_HZ`, bad values or times.

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> r = predict_exposure(GEL_GLOVE, spectrum=([31.5], [2.0]), hours=8.0)
    >>> round(r.handle.a_hw, 4) == round(r.handle.A8, 4)
    True
    """
    if at not in _PLACES:
        raise AvgloveError(f"at = {at!r} is not allowed; allowed: handle, base")
    hours = as_positive_float(hours, "hours")
    if (spectrum is None) == (signal is None):
        raise AvgloveError("give either a spectrum or a signal")
    if spectrum is not None:
        f = as_frequencies_hz(spectrum[0], "frequency_hz")
        a = np.asarray(spectrum[1], dtype=float)
        if a.shape != f.shape or np.any(~np.isfinite(a)) or np.any(a < 0):
            raise AvgloveError("acceleration_rms_m_s2 must be finite, >= 0 and one per frequency")
        ratios = _transfer(params, f, at, reference, model)

        def a_hw(key: str) -> float:
            return weighted_rms_spectrum(f, np.abs(ratios[key]) * a)

        measured_hw = weighted_rms_spectrum(f, a)
    else:
        a, fs = checked_record(signal, fs_hz, t_s, option)
        f = np.fft.rfftfreq(a.size, 1 / fs)
        A = np.fft.rfft(a)
        ratios = _transfer(params, f, at, reference, model)

        def a_hw(key: str) -> float:
            return float(np.sqrt(_weighted_power(ratios[key] * A, f, a.size)))

        measured_hw = float(np.sqrt(_weighted_power(A, f, a.size)))
    handle = measured_hw if at == "handle" else a_hw("handle")
    return ExposureResult(
        handle=Exposure.of(handle, hours),
        palm={k: Exposure.of(a_hw(f"palm_{k}"), hours) for k in ("ungloved", "gloved")},
        finger={k: Exposure.of(a_hw(f"finger_{k}"), hours) for k in ("ungloved", "gloved")},
        measured_at=at,
        hours=hours,
    )
