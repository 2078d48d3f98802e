"""Driving-point quantities of a hand, and the reference impedance of ISO 10068:2012.

With the handle's motion prescribed, ``z = Re(Z_0 e^{i omega t})``, the hand alone is a base-excited
model (:attr:`avglove.core.hands.Hand.model`): its skin masses move with the handle, as the thesis's
handle row ``m_tf + m_tp + m_H`` counts them. The force the handle exerts on the hand is the force in
every link to the skin plus the skin's inertia,

.. math::

    F = \\sum_i d_{b,i} (Z_0 - X_i) - \\omega^2 m_{skin} Z_0,
    \\qquad d_{b,i} = k_{b,i} + i \\omega c_{b,i} - \\omega^2 m_{b,i},

and from it, per unit handle motion:

- the mechanical impedance ``Z = F / v`` (N s/m), ``v = i omega Z_0``;
- the apparent mass ``F / a`` (kg), ``a = -omega^2 Z_0``: ``Z / (i omega)``;
- the mean vibration power the hand absorbs per unit handle velocity amplitude squared,
  ``P / |v|^2 = Re(Z) / 2`` (W per (m/s)^2; per unit r.m.s. velocity squared it is ``Re(Z)``).

The phase is that of ``F`` relative to ``v`` (degrees): +90 for a mass, -90 for a spring.

The reference range (:func:`iso10068_range`) is shipped as ``data/iso10068_impedance.csv``:
:data:`ISO10068_SOURCE` says where it comes from, to be cited with it.
"""

from __future__ import annotations

import csv
import functools
import io
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from typing import Any

import numpy as np

from ..core.checks import as_frequencies_hz
from ..core.hands import Hand, get_hand
from ..core.parameters import GEL_GLOVE
from ..errors import AvgloveError, FrequencyError
from ..limits import AXES, ISO10068_SPAN_HZ
from ..results import TabularResult, flat_table, jsonable
from ..solvers.harmonic import harmonic_response

__all__ = [
    "ISO10068_SOURCE",
    "ReferenceRange",
    "iso10068_range",
    "DrivingPoint",
    "driving_point",
    "hand_impedance",
    "ImpedanceCheck",
]

ISO10068_SOURCE = (
    "ISO 10068:2012, Mechanical vibration and shock - Mechanical impedance of the human hand-arm system at "
    "the driving point, Annex A (reference values); as transcribed in the public repository "
    "carispen/IPEK_Mechanical_Impedance_Viewer (plotMIVPAResultsMatrix_Fp_glModel.m, ISO10068_MeanImpedance, "
    "'as in DIN 45677'), not checked against the standard's printed table"
)
"""Where the shipped reference range comes from: cite the standard and this transcription together."""


@dataclass(frozen=True, eq=False)
class ReferenceRange:
    """The reference driving-point impedance of one axis: mean, lower and upper modulus and phase.

    Attributes
    ----------
    axis : str
        ``"x_h"``, ``"y_h"`` or ``"z_h"``.
    frequency_hz : ndarray, shape (F,)
        The one-third-octave centres (Hz), or the frequencies :meth:`at` interpolated to.
    modulus_mean, modulus_lower, modulus_upper : ndarray, shape (F,)
        ``|Z|`` (N s/m).
    phase_mean_deg, phase_lower_deg, phase_upper_deg : ndarray, shape (F,)
        The phase of ``Z`` (degrees).

    Examples
    --------
    >>> r = iso10068_range("z_h")
    >>> r.frequency_hz[[0, -1]].tolist(), r.modulus_mean[0]
    ([10.0, 500.0], np.float64(145.0))
    """

    axis: str
    frequency_hz: np.ndarray
    modulus_mean: np.ndarray
    modulus_lower: np.ndarray
    modulus_upper: np.ndarray
    phase_mean_deg: np.ndarray
    phase_lower_deg: np.ndarray
    phase_upper_deg: np.ndarray

    _FIELDS = (
        "modulus_mean",
        "modulus_lower",
        "modulus_upper",
        "phase_mean_deg",
        "phase_lower_deg",
        "phase_upper_deg",
    )

    def at(self, f_hz: Any, option: str = "f_hz") -> ReferenceRange:
        """The range at other frequencies within 10-500 Hz, interpolated between the centres.

        The modulus is interpolated linearly in ``log |Z|`` against ``log f``, the phase linearly
        against ``log f``; at a centre the tabulated values come back unchanged.

        Raises
        ------
        FrequencyError
            For a frequency outside the range the standard covers, naming ``option``.

        Examples
        --------
        >>> float(iso10068_range("z_h").at([10.0]).modulus_upper[0])
        200.0
        """
        f = as_frequencies_hz(f_hz)
        low, high = ISO10068_SPAN_HZ
        outside = f[(f < low) | (f > high)]
        if outside.size:
            raise FrequencyError(
                f"{option} {float(outside[0]):g} Hz is outside the ISO 10068 reference range: "
                f"give frequencies from {low:g} to {high:g} Hz"
            )
        x, grid = np.log(f), np.log(self.frequency_hz)
        values = {
            name: np.exp(np.interp(x, grid, np.log(getattr(self, name))))
            if name.startswith("modulus")
            else np.interp(x, grid, getattr(self, name))
            for name in self._FIELDS
        }
        exact = np.isin(f, self.frequency_hz)
        for name in self._FIELDS:
            values[name][exact] = getattr(self, name)[np.searchsorted(self.frequency_hz, f[exact])]
        return ReferenceRange(axis=self.axis, frequency_hz=f, **values)


@functools.cache
def _reference_table() -> dict[str, dict[str, np.ndarray]]:
    text = resources.files("avglove").joinpath("data/iso10068_impedance.csv").read_text("utf-8")
    rows = list(csv.DictReader(io.StringIO(text)))
    table: dict[str, dict[str, np.ndarray]] = {}
    for axis in AXES:
        mine = [row for row in rows if row["axis"] == axis]
        columns = {name: np.array([float(row[name]) for row in mine]) for name in rows[0] if name != "axis"}
        for array in columns.values():
            array.setflags(write=False)
        table[axis] = columns
    return table


def iso10068_range(axis: str = "z_h") -> ReferenceRange:
    """The reference driving-point impedance of ISO 10068:2012 for one axis (:data:`ISO10068_SOURCE`).

    Parameters
    ----------
    axis : {"x_h", "y_h", "z_h"}, default "z_h"
        The basicentric axis.

    Returns
    -------
    ReferenceRange
        At the 18 one-third-octave centres 10-500 Hz.

    Examples
    --------
    >>> len(iso10068_range("x_h").frequency_hz)
    18
    """
    if axis not in AXES:
        raise AvgloveError(f"axis = {axis!r} is not allowed; allowed: {', '.join(AXES)}")
    c = _reference_table()[axis]
    return ReferenceRange(
        axis=axis,
        frequency_hz=c["frequency_hz"],
        modulus_mean=c["modulus_mean_N_s_per_m"],
        modulus_lower=c["modulus_lower_N_s_per_m"],
        modulus_upper=c["modulus_upper_N_s_per_m"],
        phase_mean_deg=c["phase_mean_deg"],
        phase_lower_deg=c["phase_lower_deg"],
        phase_upper_deg=c["phase_upper_deg"],
    )


def _outside(value: np.ndarray, lower: np.ndarray, upper: np.ndarray, ratio: bool) -> np.ndarray:
    """How far ``value`` leaves ``[lower, upper]``: 0 inside; above positive, below negative."""
    if ratio:
        return np.where(value > upper, value / upper - 1, np.where(value < lower, value / lower - 1, 0.0))
    return np.where(value > upper, value - upper, np.where(value < lower, value - lower, 0.0))


@dataclass(frozen=True, eq=False)
class ImpedanceCheck:
    """A hand's driving-point impedance against the reference range of an axis.

    Attributes
    ----------
    hand : str
        The hand's name.
    reference : ReferenceRange
        The range at the frequencies checked.
    modulus, phase_deg : ndarray, shape batch + (F,)
        The hand's ``|Z|`` (N s/m) and phase (degrees).

    Examples
    --------
    >>> check = driving_point("dong2013-x").check()
    >>> check.reference.axis, int(check.modulus_inside.sum()) <= 18
    ('x_h', True)
    """

    hand: str
    reference: ReferenceRange
    modulus: np.ndarray
    phase_deg: np.ndarray

    @property
    def modulus_inside(self) -> np.ndarray:
        """Whether ``|Z|`` lies within the range (limits included)."""
        r = self.reference
        return (self.modulus >= r.modulus_lower) & (self.modulus <= r.modulus_upper)

    @property
    def phase_inside(self) -> np.ndarray:
        """Whether the phase lies within the range (limits included)."""
        r = self.reference
        return (self.phase_deg >= r.phase_lower_deg) & (self.phase_deg <= r.phase_upper_deg)

    @property
    def inside(self) -> np.ndarray:
        """Whether both the modulus and the phase lie within the range."""
        return self.modulus_inside & self.phase_inside

    @property
    def modulus_excess(self) -> np.ndarray:
        """By how much ``|Z|`` leaves the range, relative to the limit it crosses (0 inside; 0.2: 20 % above)."""
        r = self.reference
        return _outside(self.modulus, r.modulus_lower, r.modulus_upper, ratio=True)

    @property
    def phase_excess_deg(self) -> np.ndarray:
        """By how many degrees the phase leaves the range (0 inside; negative below the lower limit)."""
        r = self.reference
        return _outside(self.phase_deg, r.phase_lower_deg, r.phase_upper_deg, ratio=False)

    def rows(self) -> list[dict[str, Any]]:
        """One record per frequency (a single hand: batch shape ``()``), as ``--json`` gives them."""
        r = self.reference
        out = []
        for i, f in enumerate(r.frequency_hz):
            out.append(
                {
                    "frequency_hz": float(f),
                    "modulus": float(self.modulus[i]),
                    "phase_deg": float(self.phase_deg[i]),
                    "modulus_mean": float(r.modulus_mean[i]),
                    "modulus_lower": float(r.modulus_lower[i]),
                    "modulus_upper": float(r.modulus_upper[i]),
                    "phase_mean_deg": float(r.phase_mean_deg[i]),
                    "phase_lower_deg": float(r.phase_lower_deg[i]),
                    "phase_upper_deg": float(r.phase_upper_deg[i]),
                    "inside": bool(self.inside[i]),
                    "modulus_inside": bool(self.modulus_inside[i]),
                    "phase_inside": bool(self.phase_inside[i]),
                    "modulus_excess": float(self.modulus_excess[i]),
                    "phase_excess_deg": float(self.phase_excess_deg[i]),
                }
            )
        return out

    def to_dict(self) -> dict[str, Any]:
        """The check as JSON-ready data: the axis, the source, the counts and the rows."""
        return {
            "hand": self.hand,
            "axis": self.reference.axis,
            "source": ISO10068_SOURCE,
            "n": int(self.modulus.shape[-1]),
            "modulus_inside": int(np.sum(self.modulus_inside)),
            "phase_inside": int(np.sum(self.phase_inside)),
            "inside": int(np.sum(self.inside)),
            "centres": self.rows(),
        }


@dataclass(frozen=True, eq=False)
class DrivingPoint(TabularResult):
    """The driving-point impedance of a hand over frequency.

    Attributes
    ----------
    hand : Hand
        The hand.
    frequency_hz : ndarray, shape (F,)
        Frequencies (Hz), > 0.
    Z : ndarray, complex, shape batch + (F,)
        The mechanical impedance ``F / v`` (N s/m).

    Examples
    --------
    >>> r = driving_point("thesis", [10.0, 100.0])
    >>> r.Z.shape, bool(np.all(r.modulus > 0))
    ((2,), True)
    """

    hand: Hand
    frequency_hz: np.ndarray
    Z: np.ndarray

    @property
    def omega_rad_s(self) -> np.ndarray:
        """Angular frequencies (rad/s)."""
        return 2 * np.pi * self.frequency_hz

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Leading batch axes (designs)."""
        return self.Z.shape[:-1]

    @property
    def modulus(self) -> np.ndarray:
        """``|Z|`` (N s/m)."""
        return np.abs(self.Z)

    @property
    def phase_deg(self) -> np.ndarray:
        """The phase of ``Z``: of the force relative to the handle's velocity (degrees)."""
        return np.angle(self.Z, deg=True)

    @property
    def apparent_mass(self) -> np.ndarray:
        """The complex apparent mass ``F / a = Z / (i omega)`` (kg)."""
        return self.Z / (1j * self.omega_rad_s)

    @property
    def apparent_mass_kg(self) -> np.ndarray:
        """``|F / a|`` (kg)."""
        return np.abs(self.apparent_mass)

    @property
    def absorbed_power(self) -> np.ndarray:
        """The mean power the hand absorbs per unit handle velocity amplitude squared, ``Re(Z) / 2`` (W s^2/m^2)."""
        return self.Z.real / 2

    def columns(self) -> dict[str, np.ndarray]:
        """Flat columns: modulus, phase, real and imaginary parts, apparent mass and absorbed power."""
        return flat_table(
            self.frequency_hz,
            self.batch_shape,
            {
                "modulus_N_s_per_m": self.modulus,
                "phase_deg": self.phase_deg,
                "real_N_s_per_m": self.Z.real,
                "imag_N_s_per_m": self.Z.imag,
                "apparent_mass_kg": self.apparent_mass_kg,
                "apparent_mass_phase_deg": np.angle(self.apparent_mass, deg=True),
                "absorbed_power_W_per_m2_s2": self.absorbed_power,
            },
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready data: the hand, the frequencies and each quantity."""
        return {
            "hand": self.hand.name,
            "axis": self.hand.axis,
            "frequency_hz": jsonable(self.frequency_hz),
            "modulus": jsonable(self.modulus),
            "phase_deg": jsonable(self.phase_deg),
            "apparent_mass_kg": jsonable(self.apparent_mass_kg),
            "absorbed_power": jsonable(self.absorbed_power),
        }

    def check(self, axis: str | None = None, option: str = "f_hz") -> ImpedanceCheck:
        """This impedance against the ISO 10068 range of ``axis`` (default: the hand's own axis).

        Raises
        ------
        FrequencyError
            Where a frequency lies outside 10-500 Hz (naming ``option``).
        """
        reference = iso10068_range(self.hand.axis if axis is None else axis).at(self.frequency_hz, option)
        return ImpedanceCheck(self.hand.name, reference, self.modulus, self.phase_deg)

    def plot(self, axis: str | None = None, **kwargs: Any) -> Any:
        """Modulus and phase against frequency, the ISO range of ``axis`` shaded; return the figure."""
        from ..plotting.impedance import plot_impedance

        return plot_impedance(self, iso10068_range(self.hand.axis if axis is None else axis), **kwargs)


def driving_point(
    hand: str | Hand = "thesis", f_hz: Any = None, params: Mapping[str, Any] = GEL_GLOVE
) -> DrivingPoint:
    """The driving-point impedance of a hand, its handle's motion prescribed (batched over designs).

    Parameters
    ----------
    hand : str or Hand, default "thesis"
        A preset name, a hand file's path or a :class:`~avglove.core.hands.Hand`.
    f_hz : array_like, shape (F,), optional
        Frequencies (Hz), > 0; default the 18 ISO 10068 centres, 10-500 Hz.
    params : Parameters or mapping, default GEL_GLOVE
        Where a hand that takes the parameter set's values (the thesis's) reads them; arrays give
        leading batch axes.

    Returns
    -------
    DrivingPoint

    Examples
    --------
    A 1 kg mass on the handle alone would give ``Z = i omega``; a hand's impedance tends to its skin
    mass's at high frequency:

    >>> hand = get_hand("dong2013-x")
    >>> r = driving_point(hand, [1e4])
    >>> skin = hand.values["M3"] + hand.values["M4"]
    >>> bool(abs(r.apparent_mass_kg[0] - skin) / skin < 0.02)
    True
    """
    chosen = get_hand(hand)
    f = iso10068_range("z_h").frequency_hz if f_hz is None else as_frequencies_hz(f_hz)
    return DrivingPoint(
        hand=chosen, frequency_hz=f, Z=hand_impedance(chosen, chosen.parameter_values(params), f)
    )


def hand_impedance(hand: Hand, values: Mapping[str, Any], f_hz: Any) -> np.ndarray:
    """``Z = F / v`` (N s/m) of ``hand`` for the values of its symbols, shape ``batch + (F,)``.

    Parameters
    ----------
    hand : Hand
        The hand.
    values : mapping of str to float or array_like
        A value for each of the hand's symbols (arrays give leading batch axes: a batch of hands).
    f_hz : array_like, shape (F,)
        Frequencies (Hz), > 0.

    Returns
    -------
    ndarray, complex

    Examples
    --------
    >>> hand = get_hand("dong2007-grip")
    >>> values = dict(hand.values, k1=np.array([3000.0, 4000.0]))
    >>> hand_impedance(hand, values, [10.0, 20.0, 40.0]).shape
    (2, 3)
    """
    f = as_frequencies_hz(f_hz)
    if np.any(f <= 0):
        raise FrequencyError(
            f"f_hz = {float(f[f <= 0][0])!r} is not allowed: the impedance needs frequencies > 0 Hz"
        )
    system = hand.model.assemble(values)
    response = harmonic_response(system, f)
    w = response.omega_rad_s
    links = system.base_force(w)
    skin = sum(np.asarray(values[s], dtype=float) for s in hand.palm_skin + hand.finger_skin)
    force = np.sum(links * (1 - response.X), axis=-1) - w**2 * np.asarray(skin)[..., None]
    return force / (1j * w)
