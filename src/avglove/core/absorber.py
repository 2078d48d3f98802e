"""Vibration absorbers on the steering system (the thesis's Chapter 6), as masses and links.

An absorber is one more DOF ``z_a`` of mass ``m_a`` joined to the handle
``z_H`` (or, as an option, to the column base) by a spring ``k_a`` and a
damper ``c_a``; the variants add an inerter ``b_a`` (kg) and a cubic spring
``k_nl`` (N/m^3) in parallel:

========================  ===========  =======  ========
variant                   k_a, c_a     b_a      k_nl
========================  ===========  =======  ========
``"tva"``                 yes
``"tva-inerter"``         yes          yes
``"nltva"``               yes                   yes
``"nltva-inerter"``       yes          yes      yes
========================  ===========  =======  ========

With the base motion prescribed, an absorber on the base cannot change the
hand's response (the base moves as it is told); the option exists so that
this is shown, not assumed.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..errors import ModelError
from ..limits import VARIANTS
from .model import BASE, CubicSpring, Dof, Inerter, Model, SpringDamper
from .parameters import physical_value

__all__ = ["VARIANTS", "ABSORBER_DOF", "AbsorberParameters", "with_absorber", "with_rigid_mass", "RIGID_MASS"]

ABSORBER_DOF = "z_a"
"""The absorber's coordinate."""


_KINDS = {"m_a": "mass", "k_a": "stiffness", "c_a": "damping", "b_a": "inertance", "k_nl": "cubic stiffness"}
"""The kind of each absorber parameter (:func:`~avglove.core.parameters.physical_value`)."""


@dataclass(frozen=True)
class AbsorberParameters:
    """Absorber mass ``m_a`` (kg), stiffness ``k_a`` (N/m), damping ``c_a`` (N s/m),
    inertance ``b_a`` (kg) and cubic stiffness ``k_nl`` (N/m^3).

    Attributes
    ----------
    m_a : float
        Absorber mass (kg), > 0.
    k_a : float
        Its spring's stiffness (N/m).
    c_a : float
        Its damper (N s/m).
    b_a : float, default 0
        The inertance of an inerter beside the spring (kg).
    k_nl : float, default 0
        The cubic stiffness of the nonlinear variants (N/m^3).

    Examples
    --------
    >>> p = AbsorberParameters(m_a=0.3, k_a=1184.4, c_a=3.77)
    >>> round(p.f_a_hz, 2), round(p.zeta, 3)
    (10.0, 0.1)
    """

    m_a: float
    k_a: float
    c_a: float
    b_a: float = 0.0
    k_nl: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(
                self, f.name, float(physical_value(f.name, getattr(self, f.name), _KINDS[f.name]))
            )

    @classmethod
    def tuned(
        cls,
        host_mass_kg: float,
        mass_ratio: float,
        f_a_hz: float,
        zeta: float,
        b_a: float = 0.0,
        k_nl: float = 0.0,
    ) -> AbsorberParameters:
        """From a mass ratio ``m_a / host``, a tuning frequency and a damping ratio.

        ``k_a = (m_a + b_a) (2 pi f_a)^2`` and ``c_a = 2 zeta sqrt(k_a (m_a + b_a))``:
        the inerter adds to the absorber's apparent mass.

        Examples
        --------
        >>> p = AbsorberParameters.tuned(3.0, 0.1, 10.0, 0.1)
        >>> round(p.m_a, 3), round(p.k_a, 1)
        (0.3, 1184.4)
        """
        m_a = float(mass_ratio) * float(host_mass_kg)
        inertia = m_a + float(b_a)
        k_a = inertia * (2 * np.pi * float(f_a_hz)) ** 2
        return cls(m_a=m_a, k_a=k_a, c_a=2 * float(zeta) * np.sqrt(k_a * inertia), b_a=b_a, k_nl=k_nl)

    @property
    def f_a_hz(self) -> float:
        """The tuning frequency ``sqrt(k_a / (m_a + b_a)) / (2 pi)`` (Hz): :meth:`tuned`'s, recovered.

        Examples
        --------
        >>> p = AbsorberParameters.tuned(3.0, 0.1, 10.0, 0.1, b_a=0.2)
        >>> round(p.f_a_hz, 12), round(p.zeta, 12)
        (10.0, 0.1)
        """
        return float(np.sqrt(self.k_a / (self.m_a + self.b_a)) / (2 * np.pi))

    @property
    def zeta(self) -> float:
        """The damping ratio ``c_a / (2 sqrt(k_a (m_a + b_a)))``: :meth:`tuned`'s, recovered (inf without a spring)."""
        return (
            float("inf")
            if self.k_a == 0
            else float(self.c_a / (2 * np.sqrt(self.k_a * (self.m_a + self.b_a))))
        )

    def as_dict(self) -> dict[str, float]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


def with_absorber(model: Model, variant: str = "tva", attach: str = "z_H") -> Model:
    """Return ``model`` with an absorber DOF ``z_a`` attached to DOF ``attach`` (or ``BASE``).

    Parameters
    ----------
    model : Model
        The host model (the gloved or the ungloved hand on the wheel).
    variant : {"tva", "tva-inerter", "nltva", "nltva-inerter"}
        The absorber: spring and damper, with an inerter, with a cubic spring, or both.
    attach : str, default "z_H"
        The DOF it hangs on, or ``BASE``.

    Returns
    -------
    Model
        The model with the DOF ``z_a`` and its links.

    Examples
    --------
    >>> from avglove import GLOVED
    >>> m = with_absorber(GLOVED, "nltva-inerter")
    >>> m.n_dof, m.is_linear
    (7, False)
    """
    if variant not in VARIANTS:
        raise ModelError(f"variant = {variant!r} is not allowed; allowed: {', '.join(VARIANTS)}")
    if attach != BASE and attach not in model.dof_names:
        raise ModelError(f"attach = {attach!r} is not a DOF of {model.name!r} or {BASE!r}")
    links: list[Any] = [SpringDamper(ABSORBER_DOF, attach, k="k_a", c="c_a")]
    if "inerter" in variant:
        links.append(Inerter(ABSORBER_DOF, attach, inertance="b_a"))
    if variant.startswith("nl"):
        links.append(CubicSpring(ABSORBER_DOF, attach, k_nl="k_nl"))
    return Model(
        name=f"{model.name} + {variant} at {attach}",
        dofs=(*model.dofs, Dof(ABSORBER_DOF, ("m_a",), "absorber mass")),
        links=(*model.links, *links),
        outputs=model.outputs,
        free=model.free,
    )


RIGID_MASS = "m_r"
"""The symbol of a rigid added mass (:func:`with_rigid_mass`)."""


def with_rigid_mass(model: Model, attach: str = "z_H") -> Model:
    """Return ``model`` with a mass ``m_r`` bolted rigidly onto DOF ``attach``: an absorber's fair baseline.

    The same mass as an absorber, without its spring and damper: what the
    absorber's tuning adds beyond its mass is the difference.

    Parameters
    ----------
    model : Model
        The host model.
    attach : str, default "z_H"
        The DOF the mass is bolted onto.

    Returns
    -------
    Model
        The model with ``m_r`` added to that DOF's mass.

    Examples
    --------
    >>> from avglove import GLOVED
    >>> with_rigid_mass(GLOVED).dofs[-1].mass
    ('m_g5', 'm_g6', 'm_H', 'm_r')
    """
    if attach not in model.dof_names:
        raise ModelError(f"attach = {attach!r} is not a DOF of {model.name!r}")
    dofs = tuple(
        Dof(d.name, (*d.mass, RIGID_MASS), d.description + " and a rigid added mass")
        if d.name == attach
        else d
        for d in model.dofs
    )
    return Model(
        name=f"{model.name} + rigid mass at {attach}",
        dofs=dofs,
        links=model.links,
        outputs=model.outputs,
        free=model.free,
    )
