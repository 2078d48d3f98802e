"""What a designer needs to build an absorber: its stroke per band at a stated handle acceleration and its
static deflection under its own weight."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ...core.model import BASE, Model
from ...errors import AvgloveError
from ...limits import EU_ACTION_VALUE_M_S2

__all__ = ["AbsorberStroke", "absorber_stroke", "static_deflection", "GRAVITY_M_S2"]


GRAVITY_M_S2 = 9.80665
"""Standard gravity (m/s^2)."""


@dataclass(frozen=True, eq=False)
class AbsorberStroke:
    """The absorber's relative displacement amplitude per band for a stated handle acceleration.

    Attributes
    ----------
    bands : ndarray of int
    frequency_hz : ndarray
        Band centres (Hz).
    handle_acceleration_rms_m_s2 : ndarray
        The unweighted band r.m.s. acceleration of the handle (m/s^2).
    stroke_per_acceleration : ndarray
        ``|X_a - X_attach| / (omega^2 |X_H|)``: stroke amplitude per handle
        acceleration amplitude (m per m/s^2), from the linear model.
    basis : str
        How the handle acceleration was stated, in words.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> from avglove.core.absorber import AbsorberParameters, with_absorber
    >>> absorber = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 30.0, 0.1)
    >>> s = absorber_stroke({**GEL_GLOVE.as_dict(), **absorber.as_dict()}, with_absorber(GLOVED), "medium")
    >>> s.bands[[0, -1]].tolist(), bool(s.to_dict()["max_stroke_amplitude_m"] > 0)
    ([14, 23], True)
    """

    bands: np.ndarray
    frequency_hz: np.ndarray
    handle_acceleration_rms_m_s2: np.ndarray
    stroke_per_acceleration: np.ndarray
    basis: str

    @property
    def stroke_amplitude_m(self) -> np.ndarray:
        """The stroke amplitude per band (m): ``sqrt(2)`` x band r.m.s. x stroke per acceleration."""
        return np.sqrt(2) * self.handle_acceleration_rms_m_s2 * self.stroke_per_acceleration

    @property
    def total_rms_m(self) -> float:
        """The r.m.s. stroke of all the bands together (m), for a spectrum of simultaneous bands."""
        return float(np.sqrt(np.sum((self.handle_acceleration_rms_m_s2 * self.stroke_per_acceleration) ** 2)))

    def to_dict(self) -> dict[str, Any]:
        amplitude = self.stroke_amplitude_m
        return {
            "basis": self.basis,
            "bands": self.bands.tolist(),
            "frequency_hz": self.frequency_hz.tolist(),
            "handle_acceleration_rms_m_s2": self.handle_acceleration_rms_m_s2.tolist(),
            "stroke_per_acceleration_m_per_m_s2": self.stroke_per_acceleration.tolist(),
            "stroke_amplitude_m": amplitude.tolist(),
            "max_stroke_amplitude_m": float(np.max(amplitude)),
            "max_at_hz": float(self.frequency_hz[int(np.argmax(amplitude))]),
        }


def absorber_stroke(
    values: Any,
    model: Model,
    bands: Any,
    *,
    handle_acceleration_m_s2: float = EU_ACTION_VALUE_M_S2,
    spectrum: Any = None,
    attach: str = "z_H",
) -> AbsorberStroke:
    """The stroke (relative displacement amplitude of absorber and handle) per band of a range.

    Parameters
    ----------
    values : mapping
        Scalar parameter values of a linear model with an absorber.
    model : Model
        The model with the absorber (a linear variant; a cubic spring is left out).
    bands : str or (int, int)
        The band range.
    handle_acceleration_m_s2 : float
        Without ``spectrum``: each band alone at this W_h-weighted r.m.s.
        handle acceleration (default the EU action value, 2.5 m/s^2), that is
        at ``a / W_h(f_b)`` unweighted.
    spectrum : (f_hz, a_rms), optional
        A measured one-third-octave spectrum of the handle (band centres and
        band r.m.s. accelerations, m/s^2), with a row for each band of the range.
    attach : str
        What the absorber ``z_a`` hangs on: the handle ``"z_H"`` (default) or
        the base; the stroke is relative to it, the acceleration always the handle's.

    Returns
    -------
    AbsorberStroke

    Examples
    --------
    A 10 Hz absorber on the gel glove's handle, each low-range band at the action value:

    >>> from avglove import GEL_GLOVE, GLOVED
    >>> from avglove.core.absorber import AbsorberParameters, with_absorber
    >>> a = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.05)
    >>> s = absorber_stroke({**GEL_GLOVE.as_dict(), **a.as_dict()}, with_absorber(GLOVED, "tva"), "low")
    >>> bool(1e-4 < s.stroke_amplitude_m.max() < 1e-1), round(s.to_dict()["max_at_hz"], 1)
    (True, 10.0)
    """
    from ...metrics.power import spectrum_in_bands
    from ...metrics.weighting import band_centre_hz, band_numbers, wh_weighting
    from ...solvers.harmonic import harmonic_response

    numbers = band_numbers(bands)
    centres = band_centre_hz(numbers)
    if spectrum is None:
        if not (np.isfinite(handle_acceleration_m_s2) and handle_acceleration_m_s2 > 0):
            raise AvgloveError(
                f"handle_acceleration_m_s2 = {handle_acceleration_m_s2!r} is not allowed: need > 0"
            )
        a = float(handle_acceleration_m_s2) / wh_weighting(centres)
        basis = (
            f"each band alone at a W_h-weighted r.m.s. handle acceleration of {handle_acceleration_m_s2:g} m/s^2"
            + (" (the EU exposure action value)" if handle_acceleration_m_s2 == EU_ACTION_VALUE_M_S2 else "")
        )
    else:
        a = spectrum_in_bands(*spectrum, (int(numbers[0]), int(numbers[-1])))
        basis = "the given handle spectrum (band r.m.s. accelerations, all bands together)"
    linear = (
        model
        if model.is_linear
        else Model(
            model.name,
            model.dofs,
            [k for k in model.links if k not in model.nonlinear_links],
            outputs=model.outputs,
        )
    )
    r = harmonic_response(linear.assemble(values), centres)
    X_a = r.dof("z_a")
    X_attach = r.Z_0 if attach == BASE else r.dof(attach)
    per = np.abs(X_a - X_attach) / ((2 * np.pi * centres) ** 2 * np.abs(r.dof("z_H")))
    return AbsorberStroke(numbers, centres, np.asarray(a, dtype=float), per, basis)


def static_deflection(m_a: float, k_a: float, k_nl: float = 0.0, g: float = GRAVITY_M_S2) -> float:
    """The absorber spring's deflection under the absorber's weight along gravity (m).

    The root of ``k_a d + k_nl d^3 = m_a g`` (an inerter carries no static load).

    Parameters
    ----------
    m_a : float
        The absorber mass (kg).
    k_a : float
        Its spring's stiffness (N/m).
    k_nl : float
        Its cubic stiffness (N/m^3).
    g : float
        The gravitational acceleration (m/s^2).

    Returns
    -------
    float
        The deflection (m).

    Examples
    --------
    A linear 10 Hz absorber sags by ``g / omega^2``:

    >>> round(static_deflection(0.1, 0.1 * (2 * np.pi * 10) ** 2) * 1e3, 3)
    2.484
    """
    if not (m_a > 0 and k_a > 0 and k_nl >= 0):
        raise AvgloveError(
            f"static deflection needs m_a > 0, k_a > 0, k_nl >= 0; got {m_a!r}, {k_a!r}, {k_nl!r}"
        )
    load = m_a * g
    if k_nl == 0:
        return float(load / k_a)
    roots = np.roots([k_nl, 0.0, k_a, -load])
    return float(np.max(roots[np.abs(roots.imag) < 1e-9 * np.abs(roots).max()].real))
