"""The Dong et al. hand-arm models of the thesis, coupled to a base-excited steering wheel.

Both models are lists of masses and links (Fig. 3.1, Eqs. 3.1-3.10), written
from the energy expressions rather than from Appendix A, whose matrices carry
misprints (``c_8`` for ``c_s``, a 7-column ``M_1``).

Ungloved, 4 DOF ``[z_0, z_f, z_p, z_H]`` (Fig. 3.1a): the finger and palm
tissue move with the handle (``z_tf = z_tp = z_H``), so the handle row carries
``m_tf + m_tp + m_H``.

Gloved, 6 DOF ``[z_0, z_f, z_p, z_tp, z_tf, z_H]`` (Fig. 3.1b): glove masses
join the hand masses and the handle, and the glove's links ``k_4 .. k_7`` join
the fingers, the tissues and the handle.

The base motion ``z(t)`` enters only through the steering-column pad
``(k_s, c_s)`` on ``z_H``. The outputs ``"palm"`` and ``"finger"`` read
``z_p`` and ``z_f``.
"""

from __future__ import annotations

from .model import BASE, GROUND, Dof, Model, SpringDamper

__all__ = ["UNGLOVED", "GLOVED", "OUTPUTS"]

OUTPUTS = {"palm": "z_p", "finger": "z_f"}
"""The measured sites and the DOF each reads."""

UNGLOVED = Model(
    name="ungloved",
    dofs=(
        Dof("z_0", ("m_0",), "fore-arm and upper arm"),
        Dof("z_f", ("m_f",), "fingers"),
        Dof("z_p", ("m_p",), "palm-wrist"),
        Dof("z_H", ("m_tf", "m_tp", "m_H"), "handle with the finger and palm tissue"),
    ),
    links=(
        SpringDamper(GROUND, "z_0", k="k_0", c="c_0"),
        SpringDamper("z_0", "z_p", k="k_w", c="c_w"),
        SpringDamper("z_p", "z_f", k="k_1", c="c_1"),
        SpringDamper("z_f", "z_H", k="k_2", c="c_2"),
        SpringDamper("z_p", "z_H", k="k_3", c="c_3"),
        SpringDamper(BASE, "z_H", k="k_s", c="c_s"),
    ),
    outputs=OUTPUTS,
)
"""The 4-DOF hand-arm model without a glove (Fig. 3.1a, Eq. 3.5)."""

GLOVED = Model(
    name="gloved",
    dofs=(
        Dof("z_0", ("m_0",), "fore-arm and upper arm"),
        Dof("z_f", ("m_f", "m_g1"), "fingers with the glove's back layer"),
        Dof("z_p", ("m_p", "m_g2"), "palm-wrist with the glove's back layer"),
        Dof("z_tp", ("m_tp", "m_g4"), "palm tissue with glove"),
        Dof("z_tf", ("m_tf", "m_g3"), "finger tissue with glove"),
        Dof("z_H", ("m_g5", "m_g6", "m_H"), "handle with the glove's outer layer"),
    ),
    links=(
        SpringDamper(GROUND, "z_0", k="k_0", c="c_0"),
        SpringDamper("z_0", "z_p", k="k_w", c="c_w"),
        SpringDamper("z_p", "z_f", k=("k_1", "k_4"), c=("c_1", "c_4")),
        SpringDamper("z_f", "z_tf", k="k_2", c="c_2"),
        SpringDamper("z_p", "z_tp", k="k_3", c="c_3"),
        SpringDamper("z_tp", "z_tf", k="k_5", c="c_5"),
        SpringDamper("z_tf", "z_H", k="k_6", c="c_6"),
        SpringDamper("z_tp", "z_H", k="k_7", c="c_7"),
        SpringDamper(BASE, "z_H", k="k_s", c="c_s"),
    ),
    outputs=OUTPUTS,
)
"""The 6-DOF hand-arm model with a glove (Fig. 3.1b, Eq. 3.10)."""
