"""The models handed to other tools: which system (the hand on the steering wheel, the hand alone, the hand on a
tool; gloved or bare; with a linear absorber), its values, and its inputs and outputs by default.

:func:`exported_system` builds the model and its values, and :func:`export_state_space` the state-space
system (:mod:`avglove.core.state_space`) ``avglove export state-space`` writes and ``avglove export fmu``
compiles into a Functional Mock-up Unit (:mod:`avglove.studies.fmu`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..core.absorber import AbsorberParameters, with_absorber
from ..core.model import Model
from ..core.parameters import GEL_GLOVE, as_values
from ..core.state_space import StateSpace
from ..core.tool import HANDLE_DOF, ToolParameters, tool_model
from ..errors import AvgloveError
from ..limits import EXPORT_IO, EXPORT_SYSTEMS, LINEAR_ABSORBERS

__all__ = [
    "SYSTEMS",
    "LINEAR_ABSORBERS",
    "DEFAULT_IO",
    "ExportedSystem",
    "exported_system",
    "export_state_space",
]

SYSTEMS = EXPORT_SYSTEMS
"""What is exported (:data:`avglove.limits.EXPORT_SYSTEMS`)."""

DEFAULT_IO = EXPORT_IO
"""Each system's inputs and outputs where none are named (:data:`avglove.limits.EXPORT_IO`)."""


@dataclass(frozen=True)
class ExportedSystem:
    """A model to export and the values it is assembled from.

    Attributes
    ----------
    model : Model
    values : dict of str to float
        Every symbol it reads.
    system : str
        One of :data:`SYSTEMS`.

    Examples
    --------
    >>> exported_system().model.name
    'gloved'
    """

    model: Model
    values: dict[str, float]
    system: str

    @property
    def parameters(self) -> dict[str, float]:
        """The values of the symbols the model reads, sorted by name (the FMU's parameters)."""
        return {name: float(self.values[name]) for name in sorted(self.model.symbols)}


def exported_system(
    hand: Any = None,
    params: Mapping[str, Any] = GEL_GLOVE,
    *,
    system: str = "wheel",
    glove: bool = True,
    tool: ToolParameters | None = None,
    absorber: str | None = None,
    absorber_parameters: AbsorberParameters | None = None,
) -> ExportedSystem:
    """The model of ``system`` with its values.

    Parameters
    ----------
    hand : Hand, optional
        The hand-arm model (default: the thesis's).
    params : Parameters or mapping
        The parameter set (the glove's and the wheel's values).
    system : {"wheel", "hand", "tool"}
        What is exported (:data:`SYSTEMS`).
    glove : bool, default True
        The gloved hand, else the bare one (the hand alone has no glove).
    tool : ToolParameters, optional
        For ``system="tool"``: the tool (a finite ``k_h`` mounts the handle).
    absorber : {"tva", "tva-inerter"}, optional
        A linear absorber on the handle (wheel) or the tool body (tool).
    absorber_parameters : AbsorberParameters, optional
        Its values.

    Returns
    -------
    ExportedSystem

    Examples
    --------
    >>> from avglove.core.tool import ToolParameters
    >>> exported_system(system="tool", tool=ToolParameters(5.0, 0.4, 3e4, 50.0)).model.dof_names[0]
    'z_T'
    """
    from ..core.hands import hand_preset

    if system not in SYSTEMS:
        raise AvgloveError(f"system = {system!r} is not allowed; allowed: {', '.join(SYSTEMS)}")
    hand = hand_preset("thesis") if hand is None else hand
    values = as_values(hand.values_for(params))
    if system == "hand":
        if absorber is not None:
            raise AvgloveError("the hand alone holds no absorber: export the wheel or the tool")
        return ExportedSystem(hand.model, values, system)
    model = hand.gloved if glove else hand.ungloved
    if system == "tool":
        if tool is None:
            raise AvgloveError("system = 'tool' needs the tool's parameters (ToolParameters)")
        model = tool_model(model, mounted=tool.mounted)
        values |= tool.values()
    if absorber is not None:
        if absorber not in LINEAR_ABSORBERS:
            raise AvgloveError(
                f"absorber = {absorber!r} is not allowed; allowed: {', '.join(LINEAR_ABSORBERS)} (a cubic "
                "spring has no state-space form)"
            )
        if absorber_parameters is None:
            raise AvgloveError("an absorber needs its parameters (AbsorberParameters)")
        model = with_absorber(model, absorber, attach=model.outputs.get("tool", HANDLE_DOF))
        values |= absorber_parameters.as_dict()
    return ExportedSystem(model, values, system)


def export_state_space(
    exported: ExportedSystem, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None
) -> StateSpace:
    """The state-space system of an exported model (its :data:`DEFAULT_IO` where none are named).

    Parameters
    ----------
    exported : ExportedSystem
    inputs, outputs : sequence of str, optional
        As :func:`avglove.core.state_space.state_space` takes them.

    Returns
    -------
    StateSpace

    Examples
    --------
    >>> export_state_space(exported_system(system="hand")).outputs
    ('acceleration:palm', 'acceleration:finger', 'base_force')
    """
    default_inputs, default_outputs = DEFAULT_IO[exported.system]
    return exported.model.state_space(
        exported.values,
        list(inputs) if inputs else list(default_inputs),
        list(outputs) if outputs else list(default_outputs),
    )
