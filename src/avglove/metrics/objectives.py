"""The objectives a glove is optimized for, by name, with the labels their axes carry.

The weighted objectives are computed by :mod:`avglove.metrics.designs`
(:func:`~avglove.metrics.designs.evaluate_designs`), the VPA ones by
:mod:`avglove.metrics.power`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

__all__ = ["OBJECTIVES", "VPA_OBJECTIVES", "TOOL_OBJECTIVES", "OBJECTIVE_LABELS", "objective_labels"]

OBJECTIVES = ("T_pw", "T_fw")
"""The default objectives: relative W_h-weighted palm and finger transmissibility."""

VPA_OBJECTIVES = ("VPA_palm", "VPA_fingers")
"""The VPA objectives: gloved over ungloved vibration power absorbed by the palm and the fingers."""

TOOL_OBJECTIVES = ("a_hw_handle", "a_hw_fingers")
"""A tool's objectives: the W_h-weighted r.m.s. acceleration of its handle and of the fingers (m/s^2)."""

OBJECTIVE_LABELS: Mapping[str, str] = {
    "T_pw": "relative weighted palm transmissibility T_pw (-)",
    "T_fw": "relative weighted finger transmissibility T_fw (-)",
    "VPA_palm": "VPA-based palm transmissibility, gloved / ungloved power (-)",
    "VPA_fingers": "VPA-based finger transmissibility, gloved / ungloved power (-)",
    "a_hw_handle": "W_h-weighted handle acceleration a_hw (m/s^2)",
    "a_hw_fingers": "W_h-weighted finger acceleration a_hw (m/s^2)",
}
"""Axis labels of the objectives."""


def objective_labels(objectives: Sequence[str]) -> tuple[str, ...]:
    """The axis label of each objective (its name where it has none).

    Parameters
    ----------
    objectives : sequence of str
        Objective names (:data:`OBJECTIVES`, :data:`VPA_OBJECTIVES` or others).

    Returns
    -------
    tuple of str
        One label per objective.

    Examples
    --------
    >>> objective_labels(("T_pw", "other"))
    ('relative weighted palm transmissibility T_pw (-)', 'other')
    """
    return tuple(OBJECTIVE_LABELS.get(name, name) for name in objectives)
