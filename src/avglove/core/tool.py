"""Hand-held power tools as masses and links: a force-driven tool body, its handle and the hand on it.

A steering wheel's handle moves as the base tells it; a power tool's body is
pushed by its own mechanism (a rotating unbalance, a percussive piston), and
the hand, a glove, a resilient handle mount and an absorber all change how
much of that force reaches the hand. The thesis draws this case in its
future-work chapter (Fig. 6.1, a hand-held impact machine; Fig. 6.3, a power
tool with an absorber).

The model (:func:`tool_model`) is the hand-arm model of the thesis (gloved or
bare, :mod:`avglove.core.handarm`) with the steering column's pad to the base
replaced by the tool:

- ``z_T``, the tool body (mass ``m_T``), on which the operating force acts;
- ``z_H``, the handle (mass ``m_hd`` and, gloved, the glove's outer layer),
  joined to the tool body by a resilient mount ``(k_h, c_h)``; without a
  mount the handle is bolted to the body, and ``z_H`` carries ``m_T`` too.

The hand's arm is tied to the ground (the trunk) as in the thesis; nothing
is tied to a moving base, so the tool model has no base excitation. An
absorber (:func:`avglove.core.absorber.with_absorber`) hangs on ``z_T`` or
``z_H``.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..errors import ModelError
from .handarm import GLOVED, OUTPUTS
from .model import BASE, Dof, Model, SpringDamper
from .parameters import physical_value

__all__ = ["TOOL_DOF", "HANDLE_DOF", "TOOL_OUTPUTS", "ToolParameters", "tool_model"]

TOOL_DOF = "z_T"
"""The tool body's coordinate, on which the operating force acts (with a resilient handle mount)."""
HANDLE_DOF = "z_H"
"""The handle's coordinate, under the hand."""
TOOL_OUTPUTS = {**OUTPUTS, "handle": HANDLE_DOF}
"""The sites a tool engineer reads: the palm, the fingers and the handle."""

_KINDS = {"m_T": "mass", "m_hd": "mass", "k_h": "stiffness", "c_h": "damping"}


@dataclass(frozen=True)
class ToolParameters:
    """The tool's own values: body mass, handle mass and the handle mount.

    Attributes
    ----------
    m_T : float
        Tool body mass (kg), > 0.
    m_hd : float
        Handle mass (kg), > 0.
    k_h : float
        Stiffness of the resilient handle mount (N/m), > 0; ``inf`` bolts the handle to the body.
    c_h : float
        Damping of the mount (N s/m), >= 0 (ignored when ``k_h`` is ``inf``).

    Examples
    --------
    >>> p = ToolParameters(m_T=5.0, m_hd=0.3, k_h=2e4, c_h=40.0)
    >>> p.mounted, round(p.mount_hz, 2)
    (True, 41.09)
    >>> ToolParameters(m_T=5.0, m_hd=0.3).mounted
    False
    """

    m_T: float
    m_hd: float
    k_h: float = float("inf")
    c_h: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            mount = f.name == "k_h"  # a mount carries the handle: > 0, or inf for no mount
            value = physical_value(
                f.name,
                getattr(self, f.name),
                _KINDS[f.name],
                positive=True if mount else None,
                infinite="a handle bolted on" if mount else "",
            )
            object.__setattr__(self, f.name, float(value))

    @property
    def mounted(self) -> bool:
        """Whether the handle sits on a resilient mount (``k_h`` finite)."""
        return bool(np.isfinite(self.k_h))

    @property
    def mount_hz(self) -> float:
        """The handle's natural frequency on its mount, ``sqrt(k_h / m_hd) / (2 pi)`` (Hz; inf when bolted)."""
        return float(np.sqrt(self.k_h / self.m_hd) / (2 * np.pi))

    @staticmethod
    def mount_damping(k_h: Any, m_hd: float, zeta: Any) -> Any:
        """The mount's damping ``c_h = 2 zeta sqrt(k_h m_hd)`` (N s/m) for a damping ratio ``zeta`` of the handle on it.

        Examples
        --------
        >>> round(float(ToolParameters.mount_damping(1e4, 0.4, 0.1)), 3)
        12.649
        """
        return 2 * zeta * np.sqrt(k_h * m_hd)

    def values(self) -> dict[str, float]:
        """The symbols the tool model reads (``k_h``, ``c_h`` only with a mount)."""
        out = {"m_T": self.m_T, "m_hd": self.m_hd}
        if self.mounted:
            out |= {"k_h": self.k_h, "c_h": self.c_h}
        return out


def _tool_alone(mounted: bool) -> Model:
    """The tool with no hand on it: its body and handle, free (an axis without a hand-arm model)."""
    if mounted:
        return Model(
            name="the tool alone (mounted handle)",
            dofs=(Dof(TOOL_DOF, ("m_T",), "tool body"), Dof(HANDLE_DOF, ("m_hd",), "handle")),
            links=(SpringDamper(TOOL_DOF, HANDLE_DOF, k="k_h", c="c_h"),),
            outputs={"handle": HANDLE_DOF, "tool": TOOL_DOF},
            free=True,
        )
    return Model(
        name="the tool alone (rigid handle)",
        dofs=(Dof(HANDLE_DOF, ("m_T", "m_hd"), "tool body and handle"),),
        links=(),
        outputs={"handle": HANDLE_DOF, "tool": HANDLE_DOF},
        free=True,
    )


def tool_model(hand: Model | None = GLOVED, *, mounted: bool = True) -> Model:
    """The hand-arm model ``hand`` holding a force-driven tool instead of the steering wheel.

    Parameters
    ----------
    hand : Model or None
        :data:`~avglove.GLOVED` or :data:`~avglove.UNGLOVED` (any model whose handle DOF ``z_H`` has the
        mass symbol ``m_H`` and one link to the base); None: no hand, the tool alone (free), as on an axis
        without a hand-arm model.
    mounted : bool, default True
        A resilient mount ``(k_h, c_h)`` between the tool body ``z_T`` and the handle ``z_H``; without it
        the handle is bolted on and ``z_H`` carries the body's mass ``m_T``.

    Returns
    -------
    Model
        The tool model; its outputs are the hand's, ``"handle"`` and ``"tool"`` (the DOF the force acts on).

    Examples
    --------
    >>> from avglove import UNGLOVED
    >>> m = tool_model(UNGLOVED)
    >>> m.dof_names, m.outputs["tool"]
    (('z_T', 'z_0', 'z_f', 'z_p', 'z_H'), 'z_T')
    >>> tool_model(UNGLOVED, mounted=False).outputs["tool"]
    'z_H'
    >>> tool_model(None).dof_names
    ('z_T', 'z_H')
    """
    if hand is None:
        return _tool_alone(mounted)
    names = hand.dof_names
    if HANDLE_DOF not in names or "m_H" not in hand.dofs[names.index(HANDLE_DOF)].mass:
        raise ModelError(f"model {hand.name!r} has no handle DOF {HANDLE_DOF!r} with mass m_H to hold a tool")
    pads = [link for link in hand.links if BASE in (link.a, link.b)]
    if len(pads) != 1 or HANDLE_DOF not in (pads[0].a, pads[0].b):
        raise ModelError(f"model {hand.name!r}: the handle must have exactly one link to the base (the pad)")
    handle = hand.dofs[names.index(HANDLE_DOF)]
    grip = tuple("m_hd" if s == "m_H" else s for s in handle.mass)
    dofs = [d for d in hand.dofs if d.name != HANDLE_DOF]
    links = [link for link in hand.links if link is not pads[0]]
    if mounted:
        dofs = [
            Dof(TOOL_DOF, ("m_T",), "tool body"),
            *dofs,
            Dof(HANDLE_DOF, grip, "handle " + handle.description),
        ]
        links.append(SpringDamper(TOOL_DOF, HANDLE_DOF, k="k_h", c="c_h"))
    else:
        dofs = [*dofs, Dof(HANDLE_DOF, ("m_T", *grip), "tool body and handle " + handle.description)]
    return Model(
        name=f"{hand.name} on a tool ({'mounted' if mounted else 'rigid'} handle)",
        dofs=tuple(dofs),
        links=tuple(links),
        outputs={**hand.outputs, "handle": HANDLE_DOF, "tool": TOOL_DOF if mounted else HANDLE_DOF},
    )
