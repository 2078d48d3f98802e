"""A hand-held tool, its operating force, and what reaches the hand: bare, gloved, mounted, with an absorber.

The tool model (:func:`avglove.core.tool.tool_model`) is linear, so the response
to a periodic force is the sum of its harmonics' responses: at harmonic ``k``
the acceleration of a site is ``a_k = -omega_k^2 X_k`` with ``X_k`` solved for
the force ``F_k`` on the tool body. With a nonlinear absorber (a cubic spring)
the harmonics couple, and every one of them (the mean included) is found by
harmonic balance (:func:`avglove.solvers.balance.forced.forced_balance`). What a
tool engineer reads (ISO 5349-1):

- ``a_hw = sqrt(sum_k |W_h(f_k) a_k|^2 / 2)``, the W_h-weighted r.m.s.
  acceleration at the handle, the palm and the fingers (m/s^2);
- ``A(8) = a_hw sqrt(T / 8 h)`` from the handle's value for ``T`` hours a day
  of trigger time, against the EU action (2.5 m/s^2) and limit (5 m/s^2)
  values;
- the share of the input power each substructure dissipates (fingers, palm,
  arm, glove, mount, absorber; :func:`avglove.metrics.power.damper_power`
  with a force on the tool body).

The harmonics left out of a pulse train carry a force of known r.m.s.
``F_rest`` (:class:`avglove.excitation.ForceHarmonics`); the ``a_hw`` they
would add is at most ``F_rest sup_{f > f_H} |W_h(f) omega^2 X(f) / F|``,
the sup taken on a fine logarithmic grid above the last harmonic kept (the
reported bound).

The package's rooms: :mod:`~avglove.studies.tool.response` (a configuration's response and exposure),
:mod:`~avglove.studies.tool.design` (NSGA-II on the mount or the absorber) and
:mod:`~avglove.studies.tool.axes` (forces along more than one axis, a hand per axis, ``a_hv``).
"""

from __future__ import annotations

from .axes import ToolAxis, TriaxialToolResponse, triaxial_tool_response, unbalance_forces
from .design import (
    ABSORBER_BOUNDS,
    DESIGNS,
    FEED_FORCE_N,
    MAX_DEFLECTION_M,
    MOUNT_BOUNDS,
    ToolProblem,
    mount_sag,
    optimization_summary,
    optimize_tool,
)
from .response import (
    BOUND_GRID_POINTS,
    PERCUSSIVE_TOOL,
    ROTARY_TOOL,
    SITES,
    TOOL_GROUPS,
    ExampleTool,
    ToolConfiguration,
    ToolResponse,
    compare_configurations,
    tool_groups,
    tool_response,
    tool_values,
    treatment_effects,
    treatments,
)

__all__ = [
    "SITES",
    "TOOL_GROUPS",
    "tool_groups",
    "ToolConfiguration",
    "ToolResponse",
    "tool_response",
    "tool_values",
    "compare_configurations",
    "treatments",
    "BOUND_GRID_POINTS",
    "ExampleTool",
    "PERCUSSIVE_TOOL",
    "ROTARY_TOOL",
    "DESIGNS",
    "MOUNT_BOUNDS",
    "ABSORBER_BOUNDS",
    "ToolProblem",
    "optimize_tool",
    "mount_sag",
    "treatment_effects",
    "optimization_summary",
    "FEED_FORCE_N",
    "MAX_DEFLECTION_M",
    "ToolAxis",
    "TriaxialToolResponse",
    "triaxial_tool_response",
    "unbalance_forces",
]
