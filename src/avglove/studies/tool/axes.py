"""A tool that shakes along more than one axis: each axis's response, and the vibration total value a_hv.

ISO 5349-1 rates a tool by its vibration total value ``a_hv = sqrt(a_hwx^2 +
a_hwy^2 + a_hwz^2)`` at the handle, not by one axis. The tool model here is
linear and its axes are not coupled (a mount and an absorber act alike on
each axis they are on, and nothing turns motion along one axis into motion
along another), so each axis is solved alone, with its own force and its own
hand-arm model, and the totals are taken over the axes:

- a percussive tool's blows act along its feed axis (one axis);
- a rotating unbalance about an axis is two orthogonal harmonics of the same
  amplitude in the plane across it, 90 degrees apart
  (:func:`unbalance_forces`); for an axially symmetric tool and hand the
  handle's ``a_hv`` is ``sqrt(2)`` times one axis's ``a_hw``;
- a measured force may have a column per axis.

An axis without a hand-arm model is the tool alone on that axis (nothing
holds it: :func:`~avglove.core.tool.tool_model` with no hand), which gives the
handle's value and no palm or finger value; the palm's and fingers' ``a_hv``
are then taken over the axes with a hand, and say so. The glove's model acts
on the axes its parameters were found for (``glove``); on the others the
gloved hand is the bare one.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

from ...core.absorber import AbsorberParameters
from ...core.parameters import as_values
from ...core.tool import ToolParameters
from ...errors import AvgloveError
from ...excitation import ForceHarmonics, RotatingUnbalance
from ...limits import AXES
from ...metrics.exposure import daily_exposure, exposure_verdict
from ...metrics.triaxial import vibration_total_value
from .response import SITES, ToolResponse, compare_configurations, treatments

__all__ = ["ToolAxis", "TriaxialToolResponse", "unbalance_forces", "triaxial_tool_response"]


def unbalance_forces(rotor: RotatingUnbalance, rotation_axis: str) -> dict[str, ForceHarmonics]:
    """A rotating unbalance about ``rotation_axis``: its force on each of the two axes across it.

    The force ``m e omega^2`` turns in the plane across the spindle: ``cos(omega t)`` on the first axis
    (in x, y, z order) and ``sin(omega t)`` on the second, 90 degrees behind.

    Parameters
    ----------
    rotor : RotatingUnbalance
        The unbalance and its rotation frequency.
    rotation_axis : {"x_h", "y_h", "z_h"}
        The spindle's axis.

    Returns
    -------
    dict of str to ForceHarmonics
        The two axes' forces.

    Examples
    --------
    >>> forces = unbalance_forces(RotatingUnbalance(2e-4, 100.0), "y_h")
    >>> {axis: complex(f.amplitude_n[0]).imag != 0 for axis, f in forces.items()}
    {'x_h': False, 'z_h': True}
    """
    if rotation_axis not in AXES:
        raise AvgloveError(f"rotation_axis = {rotation_axis!r} is not allowed; allowed: {', '.join(AXES)}")
    one = rotor.harmonics()
    first, second = (axis for axis in AXES if axis != rotation_axis)
    words = f"{one.description}, about {rotation_axis}"
    return {
        first: replace(one, description=f"{words} (cos on {first})"),
        second: replace(one, amplitude_n=-1j * one.amplitude_n, description=f"{words} (sin on {second})"),
    }


@dataclass(frozen=True)
class ToolAxis:
    """One axis of a tool: the force along it, the hand-arm model on it, whether the glove's model applies.

    Attributes
    ----------
    axis : {"x_h", "y_h", "z_h"}
        The axis.
    force : ForceHarmonics
        The operating force along it.
    hand : Hand or None
        The hand-arm model on this axis; None: none (the tool alone, the handle only).
    glove : bool
        Whether the glove's model applies on this axis (else the gloved hand is the bare one here).
    blow_hz : float, optional
        The spacing of the harmonics left out (a pulse train's blow frequency).

    Examples
    --------
    >>> ToolAxis("x_h", RotatingUnbalance(2e-4, 100.0).harmonics()).held
    False
    """

    axis: str
    force: ForceHarmonics
    hand: Any = None
    glove: bool = True
    blow_hz: float | None = None

    def __post_init__(self) -> None:
        if self.axis not in AXES:
            raise AvgloveError(f"axis = {self.axis!r} is not allowed; allowed: {', '.join(AXES)}")

    @property
    def held(self) -> bool:
        """Whether a hand-arm model holds the tool on this axis."""
        return self.hand is not None


@dataclass(frozen=True, eq=False)
class TriaxialToolResponse:
    """Every configuration's response on every axis, and the totals over the axes.

    Attributes
    ----------
    axes : dict of str to ToolAxis
        The axes with a force, in x, y, z order.
    responses : dict of str to dict of str to ToolResponse
        Per axis, each configuration's response (:func:`~avglove.studies.tool.compare_configurations`).

    Examples
    --------
    See :func:`triaxial_tool_response`.
    """

    axes: dict[str, ToolAxis]
    responses: dict[str, dict[str, ToolResponse]]

    @property
    def names(self) -> tuple[str, ...]:
        """The configurations, in their order."""
        return tuple(next(iter(self.responses.values())))

    @property
    def hand_axes(self) -> tuple[str, ...]:
        """The axes with a hand-arm model: the palm's and fingers' ``a_hv`` is taken over them."""
        return tuple(axis for axis, setup in self.axes.items() if setup.held)

    def a_hw(self, name: str) -> dict[str, dict[str, float]]:
        """``{axis: {site: a_hw}}`` of configuration ``name`` (m/s^2); the palm and fingers where held."""
        if name not in self.names:
            raise AvgloveError(f"configuration {name!r} is not one of {', '.join(self.names)}")
        return {axis: dict(by_name[name].a_hw) for axis, by_name in self.responses.items()}

    def a_hv(self, name: str) -> dict[str, float]:
        """The vibration total value per site of configuration ``name`` (m/s^2): the handle over every axis,
        the palm and fingers over :attr:`hand_axes` (absent without one)."""
        per_axis = self.a_hw(name)
        return {
            site: vibration_total_value([values[site] for values in per_axis.values() if site in values])
            for site in SITES
            if any(site in values for values in per_axis.values())
        }

    def versus(self, reference: str = "bare") -> dict[str, dict[str, float]]:
        """Each configuration's ``a_hv`` per site against ``reference``'s: the relative change (-0.1: 10% lower)."""
        base = self.a_hv(reference)
        return {
            name: {site: value / base[site] - 1 for site, value in self.a_hv(name).items()}
            for name in self.names
            if name != reference
        }

    def to_dict(self, hours: float) -> dict[str, Any]:
        """JSON-ready: ``configurations`` (the totals, ``A(8)`` from the handle's ``a_hv``, each axis's
        ``a_hw`` and its ``A(8)`` alone) and ``axes`` (per axis: the force, the hand, the responses)."""
        configurations = {}
        for name in self.names:
            total = self.a_hv(name)
            per_axis = self.a_hw(name)
            configurations[name] = {
                **{f"a_hv_{site}": value for site, value in total.items()},
                **exposure_verdict(total["handle"], hours),
                "a_hw": per_axis,
                "A8_axis": {
                    axis: daily_exposure(values["handle"], hours) for axis, values in per_axis.items()
                },
            }
        axes = {
            axis: {
                "force": {
                    "description": setup.force.description,
                    "harmonics": setup.force.n_harmonics,
                    "rms_n": setup.force.rms_n,
                    "truncated_rms_n": setup.force.truncated_rms_n,
                },
                "hand": setup.hand.name if setup.held else None,
                "glove": setup.glove and setup.held,
                "configurations": {name: r.to_dict(hours) for name, r in self.responses[axis].items()},
            }
            for axis, setup in self.axes.items()
        }
        return {"configurations": configurations, "axes": axes, "hand_axes": list(self.hand_axes)}


def triaxial_tool_response(
    axes: Sequence[ToolAxis],
    params: Mapping[str, Any],
    tool: ToolParameters,
    *,
    glove: bool = True,
    absorber: str | None = None,
    absorber_on: str = "tool",
    absorber_parameters: AbsorberParameters | None = None,
) -> TriaxialToolResponse:
    """The configurations of :func:`~avglove.studies.tool.treatments` on every axis, each axis alone.

    Parameters
    ----------
    axes : sequence of ToolAxis
        The axes a force acts along, each once.
    params : mapping
        The parameter set (the glove's values; the thesis's hand's too); a hand with values of its own
        adds them (:meth:`~avglove.core.hands.Hand.values_for`).
    tool : ToolParameters
        The tool: its mount, if any, on every axis alike.
    glove : bool, default True
        Whether the glove is a treatment (applied on the axes whose :attr:`ToolAxis.glove` is set).
    absorber : str, optional
        An absorber variant, on every axis alike; ``absorber_parameters`` its values.
    absorber_on : {"tool", "handle"}
        Where it hangs.
    absorber_parameters : AbsorberParameters, optional
        The absorber's values.

    Returns
    -------
    TriaxialToolResponse

    Examples
    --------
    An unbalance about y_h, the thesis's hand on x_h and z_h, the glove on both: an axially symmetric
    tool and hand, so the handle's a_hv is sqrt(2) times one axis's a_hw.

    >>> from avglove import GEL_GLOVE
    >>> from avglove.core.hands import hand_preset
    >>> hand = hand_preset("thesis")
    >>> forces = unbalance_forces(RotatingUnbalance(2e-4, 140.0), "y_h")
    >>> r = triaxial_tool_response([ToolAxis(a, f, hand) for a, f in forces.items()], GEL_GLOVE,
    ...                            ToolParameters(2.5, 0.3))
    >>> round(r.a_hv("glove")["handle"] / r.a_hw("glove")["x_h"]["handle"], 12) == round(2**0.5, 12)
    True
    """
    setups = {setup.axis: setup for setup in axes}
    if len(setups) != len(axes) or not setups:
        raise AvgloveError(f"axes: give each axis once, at least one; got {[s.axis for s in axes]}")
    responses = {}
    for axis in (a for a in AXES if a in setups):
        setup = setups[axis]
        configurations = [
            replace(c, glove=c.glove and setup.glove, held=setup.held)
            for c in treatments(
                glove=glove,
                mounted=tool.mounted,
                absorber=absorber,
                absorber_on=absorber_on,
                hand=setup.hand,
            )
        ]
        values = as_values(setup.hand.values_for(params) if setup.held else params)
        responses[axis] = compare_configurations(
            configurations,
            values,
            tool,
            setup.force,
            absorber=absorber_parameters,
            blow_hz=setup.blow_hz,
        )
    return TriaxialToolResponse(axes={a: setups[a] for a in AXES if a in setups}, responses=responses)
