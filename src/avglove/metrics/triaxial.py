"""ISO 5349-1's three axes: the vibration total value ``a_hv`` and a day's exposure from a triaxial record.

The daily exposure of Directive 2002/44/EC is computed from the vibration
total value of the three translational axes of the basicentric system
(ISO 5349-1, Eq. 1),

    a_hv = sqrt(a_hwx^2 + a_hwy^2 + a_hwz^2),

each ``a_hw`` the W_h-weighted r.m.s. acceleration of one axis. A record
measured at the handle gives the handle's ``a_hv`` directly. The palm and
the fingers are predicted axis by axis, through a hand-arm model of that
axis (:mod:`avglove.metrics.exposure`), only on axes for which one is given;
their ``a_hv`` is the total over those axes, and says which. A glove acts
on an axis only where its model applies there (its parameters were found
for that axis); elsewhere the gloved hand is the bare one.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.model import Model
from ..errors import AvgloveError
from ..limits import AXES
from .exposure import (
    ACTION_VALUE,
    LIMIT_VALUE,
    Exposure,
    checked_record,
    predict_exposure,
    weighted_rms_signal,
)

__all__ = [
    "AXES",
    "AxisHand",
    "TriaxialExposure",
    "vibration_total_value",
    "dominant_axis",
    "predict_triaxial_exposure",
]


def vibration_total_value(a_hw: Any, axis: int = -1) -> Any:
    """``a_hv = sqrt(a_hwx^2 + a_hwy^2 + a_hwz^2)`` (ISO 5349-1, Eq. 1), m/s^2, over ``axis``.

    Parameters
    ----------
    a_hw : array_like or mapping of str to float
        The W_h-weighted r.m.s. acceleration of each axis (m/s^2), finite and >= 0; a mapping's values
        (``{"x_h": ..., "z_h": ...}``); an axis left out counts as zero.
    axis : int, default -1
        The array axis the three (or fewer) values lie along; the other axes are batch axes.

    Returns
    -------
    float or ndarray
        ``a_hv`` (m/s^2): a float for one set of axes, else an array of the batch shape.

    Raises
    ------
    AvgloveError
        For a negative, NaN or infinite value.

    Examples
    --------
    Three axes of 2.6, 3.3 and 4.1 m/s^2:

    >>> round(vibration_total_value([2.6, 3.3, 4.1]), 2)
    5.87
    >>> vibration_total_value({"x_h": 3.0, "z_h": 4.0})
    5.0
    """
    values = np.asarray(list(a_hw.values()) if isinstance(a_hw, Mapping) else a_hw, dtype=float)
    if np.any(~np.isfinite(values)) or np.any(values < 0):
        raise AvgloveError(f"a_hw = {a_hw!r}: each axis's value must be finite and >= 0 m/s^2")
    total = np.sqrt(np.sum(values**2, axis=axis))
    return float(total) if np.ndim(total) == 0 else total


def dominant_axis(a_hw: Mapping[str, float]) -> str:
    """The axis with the largest ``a_hw`` (the first such in x, y, z order on a tie).

    Parameters
    ----------
    a_hw : mapping of str to float
        Each axis's ``a_hw`` (m/s^2).

    Returns
    -------
    str
        The axis.

    Examples
    --------
    >>> dominant_axis({"x_h": 2.0, "y_h": 5.0, "z_h": 5.0})
    'y_h'
    """
    if not a_hw:
        raise AvgloveError("a_hw: give at least one axis")
    return max(sorted(a_hw, key=AXES.index), key=lambda axis: (a_hw[axis], -AXES.index(axis)))


@dataclass(frozen=True)
class AxisHand:
    """The hand-arm model of one axis, as the exposure of that axis is predicted with it.

    Attributes
    ----------
    name : str
        The hand's name (a preset's or a file's).
    values : mapping
        The values its coupled models assemble from (:meth:`~avglove.core.hands.Hand.values_for`).
    reference, model : Model
        Its ungloved and gloved models on the handle (:attr:`~avglove.core.hands.Hand.on_wheel`).
    glove : bool
        Whether the glove's model applies on this axis; else the gloved hand is the bare one there.

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> from avglove.core.hands import hand_preset
    >>> AxisHand.of(hand_preset("thesis"), GEL_GLOVE, glove=False).model.name
    'gloved'
    """

    name: str
    values: Mapping[str, Any]
    reference: Model
    model: Model
    glove: bool = True

    @classmethod
    def of(cls, hand: Any, params: Mapping[str, Any], *, glove: bool = True) -> AxisHand:
        """The axis model of a :class:`~avglove.core.hands.Hand` with a parameter set's glove and wheel."""
        return cls(
            name=hand.name,
            values=hand.values_for(params),
            glove=glove,
            **hand.on_wheel,
        )


def _checked_axes(mapping: Mapping[str, Any], what: str) -> None:
    unknown = [axis for axis in mapping if axis not in AXES]
    if unknown:
        raise AvgloveError(f"{what}: axis {unknown[0]!r} is not allowed; allowed: {', '.join(AXES)}")


@dataclass(frozen=True)
class TriaxialExposure:
    """A triaxial record's exposure: each axis's ``a_hw``, the vibration total value ``a_hv``, ``A(8)``.

    Attributes
    ----------
    handle_a_hw : dict of str to float
        The handle's ``a_hw`` per axis recorded (m/s^2), in x, y, z order.
    axes : dict of str to dict or None
        Per axis recorded, the predicted ``a_hw`` (m/s^2) at the ``"palm"`` and ``"finger"``, each
        ``{"ungloved", "gloved"}`` (gloved: the bare hand where the glove's model does not apply on that
        axis); None where no hand-arm model is given for it.
    hands : dict of str to str or None
        The hand used on each axis recorded (None: none).
    glove : dict of str to bool
        Whether the glove's model applies on each axis with a hand.
    handle : Exposure
        The handle's ``a_hv`` (in :attr:`Exposure.a_hw`), its ``A(8)`` and hours to the EU values.
    palm, finger : dict of str to Exposure
        ``{"ungloved", "gloved"}``: ``a_hv`` over the axes with a hand (:attr:`hand_axes`); empty without one.
    hours : float
        Daily exposure (h).
    measured_at : str
        ``"handle"`` or ``"base"``.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(4000) / 4000.0
    >>> s = np.sin(2 * np.pi * 16 * t)
    >>> r = predict_triaxial_exposure({"x_h": s, "y_h": 2 * s, "z_h": 2 * s}, fs_hz=4000.0)
    >>> round(r.handle.a_hw / r.handle_a_hw["x_h"], 12), r.dominant
    (3.0, 'y_h')
    """

    handle_a_hw: dict[str, float]
    axes: dict[str, dict[str, dict[str, float]] | None]
    hands: dict[str, str | None]
    glove: dict[str, bool]
    handle: Exposure
    palm: dict[str, Exposure]
    finger: dict[str, Exposure]
    hours: float
    measured_at: str = "handle"

    @property
    def recorded(self) -> tuple[str, ...]:
        """The axes recorded, in x, y, z order."""
        return tuple(self.handle_a_hw)

    @property
    def hand_axes(self) -> tuple[str, ...]:
        """The axes with a hand-arm model, over which the palm's and fingers' ``a_hv`` is taken."""
        return tuple(axis for axis, result in self.axes.items() if result is not None)

    @property
    def dominant(self) -> str:
        """The axis with the largest ``a_hw`` at the handle."""
        return dominant_axis(self.handle_a_hw)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``axes`` (each axis's ``a_hw`` per place), ``a_hv`` (the totals), the EU values."""

        def total(e: Exposure) -> dict[str, Any]:
            d = e.to_dict()
            return {"a_hv": d.pop("a_hw"), **d}

        axes = {}
        for axis, handle in self.handle_a_hw.items():
            entry: dict[str, Any] = {"handle": handle, "hand": self.hands[axis]}
            if self.axes[axis] is not None:
                entry |= {"glove": self.glove[axis], **self.axes[axis]}
            axes[axis] = entry
        return {
            "axes": axes,
            "a_hv": {
                "handle": total(self.handle),
                "palm": {k: total(v) for k, v in self.palm.items()},
                "finger": {k: total(v) for k, v in self.finger.items()},
            },
            "dominant_axis": self.dominant,
            "hand_axes": list(self.hand_axes),
            "recorded_axes": list(self.recorded),
            "action_value": ACTION_VALUE,
            "limit_value": LIMIT_VALUE,
            "hours": self.hours,
            "measured_at": self.measured_at,
        }


def predict_triaxial_exposure(
    signals: Mapping[str, Any],
    *,
    fs_hz: float | None = None,
    t_s: Any = None,
    at: str = "handle",
    hours: float = 8.0,
    hands: Mapping[str, AxisHand] | None = None,
    option: str = "signal",
) -> TriaxialExposure:
    """Each axis's ``a_hw``, and ``a_hv`` with ``A(8)``, at the handle and (on axes with a hand) the hand.

    Parameters
    ----------
    signals : mapping of str to array_like
        The acceleration record of each axis (``"x_h"``, ``"y_h"``, ``"z_h"``; m/s^2), all the same length,
        sampled together; one axis, two or three.
    fs_hz : float, optional
        The sample rate (Hz).
    t_s : array_like, optional
        The sample times (s), instead of ``fs_hz``.
    at : {"handle", "base"}
        Where the record was measured; at the base every axis needs a hand (the handle's motion follows
        from the base's through it).
    hours : float, default 8
        Daily exposure (h).
    hands : mapping of str to AxisHand, optional
        The hand-arm model of each axis that has one.
    option : str, default "signal"
        How messages name the record.

    Returns
    -------
    TriaxialExposure

    Raises
    ------
    AvgloveError
        For no axis, an unknown axis, records of unequal length, a hand on an axis not recorded, or a
        record at the base on an axis without a hand (and what :func:`~avglove.metrics.exposure.predict_exposure`
        refuses).

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE
    >>> from avglove.core.hands import hand_preset
    >>> t = np.arange(8000) / 4000.0
    >>> record = {"x_h": np.sin(2 * np.pi * 31.5 * t), "z_h": 2 * np.sin(2 * np.pi * 31.5 * t)}
    >>> r = predict_triaxial_exposure(record, fs_hz=4000.0, hands={"z_h": AxisHand.of(hand_preset("thesis"), GEL_GLOVE)})
    >>> r.hand_axes, sorted(r.palm)
    (('z_h',), ['gloved', 'ungloved'])
    """
    hands = dict(hands or {})
    if not signals:
        raise AvgloveError(f"{option}: give the record of at least one axis")
    _checked_axes(signals, option)
    _checked_axes(hands, "hands")
    missing = [axis for axis in hands if axis not in signals]
    if missing:
        raise AvgloveError(f"a hand is given for {missing[0]}, which {option} does not record")
    records = {axis: np.asarray(signals[axis], dtype=float) for axis in AXES if axis in signals}
    sizes = {axis: a.size for axis, a in records.items()}
    if len(set(sizes.values())) > 1:
        raise AvgloveError(f"{option}: the axes' records differ in length ({sizes}); record them together")
    if at == "base":
        bare = [axis for axis in records if axis not in hands]
        if bare:
            raise AvgloveError(
                f"{option} at the base: {bare[0]} has no hand-arm model, so its handle motion is unknown; "
                "give one for every axis or measure at the handle"
            )
    handle: dict[str, float] = {}
    axes: dict[str, dict[str, dict[str, float]] | None] = {}
    for axis, record in records.items():
        hand = hands.get(axis)
        if hand is None:
            a, fs = checked_record(record, fs_hz, t_s, option)
            handle[axis], axes[axis] = weighted_rms_signal(a, fs), None
            continue
        result = predict_exposure(
            hand.values,
            signal=record,
            fs_hz=fs_hz,
            t_s=t_s,
            at=at,
            hours=hours,
            option=option,
            reference=hand.reference,
            model=hand.model,
        )
        handle[axis] = result.handle.a_hw
        axes[axis] = {
            site: {
                "ungloved": getattr(result, site)["ungloved"].a_hw,
                "gloved": getattr(result, site)["gloved" if hand.glove else "ungloved"].a_hw,
            }
            for site in ("palm", "finger")
        }
    conditions = [value for value in axes.values() if value is not None]

    def totals(site: str) -> dict[str, Exposure]:
        if not conditions:
            return {}
        return {
            k: Exposure.of(vibration_total_value([c[site][k] for c in conditions]), hours)
            for k in ("ungloved", "gloved")
        }

    return TriaxialExposure(
        handle_a_hw=handle,
        axes=axes,
        hands={axis: hands[axis].name if axis in hands else None for axis in records},
        glove={axis: hands[axis].glove for axis in records if axis in hands},
        handle=Exposure.of(vibration_total_value(list(handle.values())), hours),
        palm=totals("palm"),
        finger=totals("finger"),
        hours=float(hours),
        measured_at=at,
    )
