"""Beyond the thesis (its Figs. 6.1 and 6.3): hand-held tools driven by their own forces."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...core.parameters import GEL_GLOVE
from ...metrics.exposure import ACTION_VALUE, LIMIT_VALUE, daily_exposure_of_tasks
from ...metrics.weighting import wh_weighting
from ...plotting import plot_curves
from ...solvers.harmonic import harmonic_response
from ...studies.tool import (
    PERCUSSIVE_TOOL,
    ROTARY_TOOL,
    SITES,
    ExampleTool,
    ToolResponse,
    compare_configurations,
    tool_values,
)
from ..context import Context, Section

F_RESPONSE_HZ = (5.0, 1250.0)
"""The range of the rotary tool's response per unit force in the figure (Hz)."""


FIGURES = ("fig_tools",)
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def _verdict(a8: float) -> str:
    return (
        "above the limit value"
        if a8 > LIMIT_VALUE
        else "above the action value"
        if a8 > ACTION_VALUE
        else "below"
    )


def _compare(example: ExampleTool) -> dict[str, ToolResponse]:
    return compare_configurations(
        example.configurations(),
        GEL_GLOVE.as_dict(),
        example.tool,
        example.forcing(),
        absorber=example.absorber(),
        blow_hz=example.blow_hz,
    )


def _tool_table(s: Section, key: str, example: ExampleTool, results: dict[str, ToolResponse]) -> None:
    rows = []
    for name, r in results.items():
        a8 = r.A8(example.hours)
        largest = max(r.power_share, key=r.power_share.get)
        rows.append(
            [
                name,
                *(f"{r.a_hw[site]:.3g}" for site in SITES),
                f"{a8:.3g}",
                _verdict(a8),
                f"{largest} ({100 * r.power_share[largest]:.0f}%)",
            ]
        )
    s.table(
        [
            "configuration",
            *(f"a_hw {site} (m/s^2)" for site in SITES),
            "A(8) (m/s^2)",
            "EU value",
            "most power",
        ],
        rows,
        caption=f"The {s.fact(f'{key}_description', example.description)}. a_hw: W_h-weighted r.m.s. "
        f"acceleration (ISO 5349-1); A(8) from the handle's a_hw for {s.fact(f'{key}_hours', example.hours):g} h "
        "a day; most power: the substructure that dissipates the largest share of the input power.",
    )
    bare, glove, mount = results["bare"], results["glove"], results["mount"]
    best = min(results, key=lambda n: results[n].a_hw["fingers"])
    glove_fingers = s.fact(
        f"{key}_glove_fingers_change", 100 * (glove.a_hw["fingers"] / bare.a_hw["fingers"] - 1)
    )
    mount_handle = s.fact(
        f"{key}_mount_handle_change", 100 * (mount.a_hw["handle"] / bare.a_hw["handle"] - 1)
    )
    s.record({f"{key}_a_hw": {n: r.a_hw for n, r in results.items()}})
    s.text(
        f"The {example.name}: the gel glove changes the fingers' a_hw by {glove_fingers:+.0f}% against the bare "
        f"hand and the resilient mount changes the handle's by {mount_handle:+.0f}%; the fingers' a_hw is least "
        f"with '{best}' ({results[best].a_hw['fingers']:.3g} m/s^2)."
    )


def section(context: Context) -> Section:
    """The percussive and the rotary example tools, held five ways, and a working day with both.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section

    Examples
    --------
    >>> import tempfile
    >>> from avglove.reproduce.context import Context, Settings
    >>> s = section(Context(tempfile.mkdtemp(), Settings.quick_run()))
    >>> s.facts["harmonics"], s.results["day"]["bare"].A8 > s.results["day"]["combined"].A8
    (200, True)
    """
    s = context.section("tools")
    s.heading("Hand-held tools (beyond the thesis, after its Figs. 6.1, 6.3)")
    s.text(
        "A power tool is driven by its own force, not by a prescribed motion: the tool model replaces the "
        "steering column's pad by a tool body, on which the force acts, joined to the handle by a resilient "
        "mount (or bolted to it); the hand-arm model, bare or gloved, holds the handle, and a linear absorber "
        "tuned to the force's first harmonic may hang on the body. The response to a periodic force is the sum "
        "over its harmonics. The two tools are illustrations with round values, not measured tools. Both "
        "report the configurations 'bare', 'glove' (the gel glove of Table 4.1), 'mount', 'absorber' (mass "
        f"ratio {s.fact('absorber_ratio', PERCUSSIVE_TOOL.absorber_ratio):g} of the body, damping ratio "
        f"{s.fact('absorber_zeta', 0.1):g}) and 'combined' (all three)."
    )
    percussive, rotary = _compare(PERCUSSIVE_TOOL), _compare(ROTARY_TOOL)
    _tool_table(s, "percussive", PERCUSSIVE_TOOL, percussive)
    _tool_table(s, "rotary", ROTARY_TOOL, rotary)
    bound = percussive["bare"].truncation_bound["handle"]
    s.text(
        f"The percussive tool's blows are kept to {s.fact('harmonics', PERCUSSIVE_TOOL.harmonics)} harmonics; "
        f"the force left out has an r.m.s. of {s.fact('truncated_force_n', percussive['bare'].force.truncated_rms_n):.2g} N, "
        f"and the handle a_hw it would add is at most {s.fact('truncation_bound_m_s2', bound):.2g} m/s^2 (bare hand)."
    )
    _figure(s, percussive, rotary)
    _day(s, percussive, rotary)
    _three_axes(s, rotary)
    return s


ROTATION_AXIS = "y_h"
"""The rotary example tool's spindle axis in the three-axis example: its unbalance turns in the x_h-z_h plane."""

AXIS_HANDS = {"x_h": "dong2013-x", "z_h": "thesis"}
"""The hand-arm model on each axis of the three-axis example (y_h, the spindle's, has no force)."""


def _three_axes(s: Section, rotary: dict[str, ToolResponse]) -> None:
    """The rotary tool's one-axis A(8) (z_h alone, as the table above) beside its three-axis one (a_hv)."""
    from ...core.hands import hand_preset
    from ...metrics.exposure import daily_exposure, hours_to_reach
    from ...studies.tool import ToolAxis, triaxial_tool_response, unbalance_forces

    forces = unbalance_forces(ROTARY_TOOL.force, ROTATION_AXIS)
    result = triaxial_tool_response(
        [
            ToolAxis(axis, force, hand_preset(AXIS_HANDS[axis]), glove=axis == "z_h")
            for axis, force in forces.items()
        ],
        GEL_GLOVE,
        ROTARY_TOOL.tool,
        absorber="tva",
        absorber_parameters=ROTARY_TOOL.absorber(),
    )
    hours = ROTARY_TOOL.hours
    rows, facts = [], {}
    for name, one in rotary.items():
        total = result.a_hv(name)
        single = one.a_hw["handle"]
        a8_one, a8_three = daily_exposure(single, hours), daily_exposure(total["handle"], hours)
        facts[name] = {
            "a_hw_z": single,
            "a_hv": total["handle"],
            "A8_one_axis": a8_one,
            "A8_three_axes": a8_three,
            "hours_to_action_one_axis": hours_to_reach(single, ACTION_VALUE),
            "hours_to_action_three_axes": hours_to_reach(total["handle"], ACTION_VALUE),
            "a_hv_fingers": total["fingers"],
        }
        f = facts[name]
        rows.append(
            [
                name,
                f"{single:.3g}",
                f"{total['handle']:.3g}",
                f"{a8_one:.3g} ({_verdict(a8_one)})",
                f"{a8_three:.3g} ({_verdict(a8_three)})",
                _day_hours(f["hours_to_action_one_axis"]),
                _day_hours(f["hours_to_action_three_axes"]),
                f"{one.a_hw['fingers']:.3g}",
                f"{total['fingers']:.3g}",
            ]
        )
    phase = float(np.degrees(np.angle(forces["x_h"].amplitude_n[0] / forces["z_h"].amplitude_n[0])))
    s.record(
        {
            "three_axes": facts,
            "rotation_axis": ROTATION_AXIS,
            "axis_hands": dict(AXIS_HANDS),
            "unbalance_phase_deg": phase,
        }
    )
    s.table(
        [
            "configuration",
            "handle a_hw, z_h (m/s^2)",
            "handle a_hv (m/s^2)",
            f"A(8) one axis, {hours:g} h",
            "A(8) three axes",
            f"hours to {ACTION_VALUE:g} m/s^2, one axis",
            "three axes",
            "fingers a_hw, z_h",
            "fingers a_hv",
        ],
        rows,
        caption=f"The rotary tool on one axis and on three: its unbalance turns about {ROTATION_AXIS} (the "
        f"spindle), so the same force acts on x_h and z_h, {abs(phase):.0f} degrees apart; x_h held by the {AXIS_HANDS['x_h']} "
        f"hand, z_h by the thesis's (the glove's model on z_h only; the gloved hand is the bare one on x_h); "
        "a_hv = sqrt(a_hwx^2 + a_hwy^2 + a_hwz^2) of ISO 5349-1, the fingers' over the axes with a hand.",
    )
    bare = facts["bare"]
    ratio = s.fact("three_axes_bare_ratio", bare["a_hv"] / bare["a_hw_z"])
    flips = [
        f"'{name}' ({_verdict(f['A8_one_axis'])} on one axis, {_verdict(f['A8_three_axes'])} on three)"
        for name, f in facts.items()
        if _verdict(f["A8_one_axis"]) != _verdict(f["A8_three_axes"])
    ]
    changed = (
        f" The EU verdict changes for {', '.join(flips)}."
        if flips
        else " No configuration's EU verdict changes."
    )
    s.text(
        f"One axis understates the rotary tool: with the bare hand its handle a_hv is {ratio:.4g} times the z_h "
        f"a_hw, so A(8) for {hours:g} h is {bare['A8_three_axes']:.3g} m/s^2, not {bare['A8_one_axis']:.3g}, "
        f"and the action value is reached after {bare['hours_to_action_three_axes']:.3g} h a day, not "
        f"{bare['hours_to_action_one_axis']:.3g} h. A hand alike on both axes would make the ratio sqrt(2); the "
        f"{AXIS_HANDS['x_h']} hand on x_h makes it {'less' if ratio < np.sqrt(2) else 'more'}.{changed}"
    )


def _day_hours(hours: float) -> str:
    """Hours a day as a table prints them: ``> 24`` where a day does not reach them."""
    return f"{hours:.3g}" if hours <= 24 else "> 24"


def _figure(s: Section, percussive: dict[str, ToolResponse], rotary: dict[str, ToolResponse]) -> None:
    shown = ("bare", "glove", "mount", "combined")
    f_blows = percussive["bare"].force.f_hz
    weighted = {
        n: np.abs(wh_weighting(f_blows) * percussive[n].acceleration("handle")) / np.sqrt(2) for n in shown
    }
    f = np.geomspace(*F_RESPONSE_HZ, 400)
    unit = {}
    for n in shown:
        system = rotary[n].model.assemble(
            tool_values(
                GEL_GLOVE.as_dict(),
                ROTARY_TOOL.tool,
                ROTARY_TOOL.absorber() if rotary[n].configuration.absorber else None,
            )
        )
        unit[n] = (2 * np.pi * f) ** 2 * np.abs(
            harmonic_response(system, f, force={"tool": 1.0}).dof("handle")
        )
    s.record({"f_response_hz": F_RESPONSE_HZ})
    s.figure(
        "fig_tools",
        plot_curves(
            [
                {
                    "x": f_blows,
                    "lines": weighted,
                    "logx": True,
                    "logy": True,
                    "xlabel": "harmonic frequency k f_b (Hz)",
                    "ylabel": "W_h-weighted handle acceleration, r.m.s. (m/s^2)",
                    "title": "(a) percussive tool, per harmonic",
                },
                {
                    "x": f,
                    "lines": unit,
                    "logx": True,
                    "logy": True,
                    "xlabel": "frequency f (Hz)",
                    "ylabel": "handle acceleration per unit force (m/s^2 per N)",
                    "title": "(b) rotary tool, per unit force",
                },
            ],
            "Hand-held tools: what reaches the handle",
        ),
        "Hand-held tools: (a) the percussive tool's W_h-weighted handle acceleration at each harmonic of the blow "
        "frequency; (b) the rotary tool's handle acceleration per unit force on its body, "
        f"{F_RESPONSE_HZ[0]:g}-{F_RESPONSE_HZ[1]:g} Hz, for the bare hand, the glove, the mount and all three "
        "('combined', its absorber tuned to the rotation frequency).",
        {
            "harmonic_hz": f_blows,
            **{f"percussive_{n}_m_s2": v for n, v in weighted.items()},
        },
    )


def _day(s: Section, percussive: dict[str, ToolResponse], rotary: dict[str, ToolResponse]) -> None:
    """A day with both tools, bare and with every treatment: ``A(8) = sqrt(sum a_i^2 T_i / 8 h)``."""
    rows: list[Any] = []
    days = {}
    for name in ("bare", "combined"):
        day = daily_exposure_of_tasks(
            [
                ("percussive tool", percussive[name].a_hw["handle"], PERCUSSIVE_TOOL.hours),
                ("rotary tool", rotary[name].a_hw["handle"], ROTARY_TOOL.hours),
            ]
        )
        days[name] = day
        for task in day.tasks:
            rows.append(
                [
                    name,
                    task["name"],
                    f"{task['hours']:g}",
                    f"{task['A8']:.3g}",
                    f"{task['points']:.0f}",
                    f"{100 * task['share']:.0f}%",
                ]
            )
        rows.append(
            [
                name,
                "the day",
                f"{sum(t['hours'] for t in day.tasks):g}",
                f"{day.A8:.3g}",
                f"{day.points:.0f}",
                _verdict(day.A8),
            ]
        )
    s.record(
        {
            "day": {n: d.to_dict() for n, d in days.items()},
            "action_value": ACTION_VALUE,
            "limit_value": LIMIT_VALUE,
        }
    )
    s.table(
        ["configuration", "task", "hours", "A(8) (m/s^2)", "exposure points", "share of A(8)^2"],
        rows,
        caption=f"A working day with both tools: A(8) = sqrt(sum a_i^2 T_i / 8 h) from each tool's handle a_hw; "
        f"exposure points (a_i / {ACTION_VALUE:g} m/s^2)^2 x T_i / 8 h x 100, so that the action value "
        f"({ACTION_VALUE:g} m/s^2) is 100 points and the limit value ({LIMIT_VALUE:g} m/s^2) 400.",
    )
    s.record({"action_points": 100, "limit_points": 400})
    s.results["day"] = days
