"""What ``avglove tool`` prints and records: each treatment against the bare hand in words, the day of tasks,
the settings; and the run on more than one axis (a force by axis, a hand per axis, a_hv), its table and notes."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ..limits import EU_ACTION_VALUE_M_S2, EU_LIMIT_VALUE_M_S2
from ._axes import axis_hands, axis_notes, axis_option
from ._common import or_default, table
from ._tool_options import DEFAULTS

__all__ = ["run_axes", "verdicts", "day", "settings", "eu_value"]


def verdicts(effects: dict[str, dict[str, float]], quantity: str = "a_hw") -> str:
    """Each treatment against the bare hand, site by site, in words: what it lowers and what it raises
    (``quantity``: what is compared, ``a_hw`` or ``a_hv``)."""
    lines = []
    for name, change in effects.items():
        shown = ", ".join(f"{site} {value:+.1%}" for site, value in change.items())
        down = [_whose(site) for site, value in change.items() if value < 0]
        up = [_whose(site) for site, value in change.items() if value > 0]
        words = "; ".join(
            part
            for part in (f"lowers {_listed(down)}" if down else "", f"raises {_listed(up)}" if up else "")
            if part
        )
        lines.append(f"  {name}: {shown} ({words})")
    return (
        (f"versus the bare hand ({quantity}; A(8) follows the handle's):\n" + "\n".join(lines) + "\n")
        if lines
        else ""
    )


def eu_value(result: dict[str, Any]) -> str:
    """The EU value a configuration's A(8) reaches, in a word: ``limit``, ``action`` or ``below``."""
    return "limit" if result["exceeds_limit"] else "action" if result["exceeds_action"] else "below"


def _whose(site: str) -> str:
    return f"the {site}'" if site.endswith("s") else f"the {site}'s"


def _listed(items: list[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def day(others: list[tuple[str, float, float]], handle: dict[str, float], hours: float) -> dict[str, Any]:
    """Per configuration: the day of this tool (``handle``: its a_hv by configuration) for ``hours`` and the
    ``--task`` tasks (A(8), points)."""
    from ..metrics.exposure import daily_exposure_of_tasks

    try:
        return {
            name: daily_exposure_of_tasks([("this tool", a_hv, hours), *others]).to_dict()
            for name, a_hv in handle.items()
        }
    except AvgloveError as error:
        raise AvgloveError(f"--task with --hours {hours:g}: {str(error).removeprefix('tasks: ')}") from None


def settings(
    args: argparse.Namespace, tool: Any, force: dict[str, Any], absorber: Any, a8_from: str
) -> dict[str, Any]:
    """The JSON's ``settings``: the tool, the force (as given), the hours, the glove, the absorber, the EU values."""
    return {
        "tool": tool.values(),
        "force": force,
        "hours": or_default(args, "hours", DEFAULTS),
        "glove": or_default(args, "glove", DEFAULTS),
        "absorber": None
        if absorber is None
        else {
            "variant": args.absorber,
            "on": or_default(args, "absorber_on", DEFAULTS),
            **absorber.as_dict(),
        },
        "A8_from": a8_from,
        "action_value_m_s2": EU_ACTION_VALUE_M_S2,
        "limit_value_m_s2": EU_LIMIT_VALUE_M_S2,
    }


def run_axes(
    args: argparse.Namespace,
    hand: Any,
    params: Any,
    tool: Any,
    forces: dict[str | None, Any],
    blow_hz: float | None,
    absorber: Any,
    tasks: list[tuple[str, float, float]],
) -> tuple[dict[str, Any], str, dict[str, Any]]:
    """The three-axis run: the JSON, the text and the columns of ``tool.csv``.

    ``forces`` by axis (None: along the ``--hand``'s axis); the hands of ``--hand``, ``--hand-x`` ... and
    the glove on ``--glove-axes`` (:func:`~avglove.cli._axes.axis_hands`).
    """
    import numpy as np

    from ..studies.tool.axes import ToolAxis, triaxial_tool_response

    hands, glove_axes = axis_hands(args, hand)
    by_axis = {hand.axis if axis is None else axis: force for axis, force in forces.items()}
    setups = [
        ToolAxis(axis, force, hands.get(axis), glove=axis in glove_axes, blow_hz=blow_hz)
        for axis, force in by_axis.items()
    ]
    gloved = or_default(args, "glove", DEFAULTS) == "gel"
    variant = or_default(args, "absorber", DEFAULTS)
    result = triaxial_tool_response(
        setups,
        params,
        tool,
        glove=gloved,
        absorber=None if variant == "none" else variant,
        absorber_on=or_default(args, "absorber_on", DEFAULTS),
        absorber_parameters=absorber,
    )
    hours = or_default(args, "hours", DEFAULTS)
    axes = tuple(result.axes)
    data = result.to_dict(hours)
    force = {
        "excitation": or_default(args, "excitation", DEFAULTS),
        "axes": {axis: setup.force.description for axis, setup in result.axes.items()},
    }
    data["settings"] = {
        **settings(args, tool, force, absorber, "handle a_hv (every axis with a force)"),
        "glove_axes": list(glove_axes),
    }
    data["day"] = day(tasks, {name: result.a_hv(name)["handle"] for name in result.names}, hours)
    data["versus_bare"] = result.versus()
    notes = axis_notes(axes, hands, glove_axes, gloved)
    notes += [
        f"{axis}: no force along it ({axis_option(axis)} has nothing to hold): 0 there, the axes not coupled"
        for axis in hands
        if axis not in by_axis and axis != hand.axis
    ]
    if result.hand_axes and len(result.hand_axes) < len(axes):
        notes.append(f"palm and finger a_hv over {', '.join(result.hand_axes)} only")
    data["notes"] = notes
    rows = []
    for name, d in data["configurations"].items():
        rows.append(
            [
                name,
                *(d["a_hw"][axis]["handle"] for axis in axes),
                *(d.get(f"a_hv_{site}", "-") for site in ("handle", "palm", "fingers")),
                d["A8"],
                *(d["A8_axis"][axis] for axis in axes),
                eu_value(d),
            ]
        )
    text = "; ".join(f"{axis}: {s.force.description}" for axis, s in result.axes.items())
    text += f"; A(8) from the handle's a_hv for {hours:g} h a day\n" + verdicts(data["versus_bare"], "a_hv")
    text += table(
        [
            "configuration",
            *(f"a_hw handle {axis}" for axis in axes),
            *(f"a_hv {site} (m/s^2)" for site in ("handle", "palm", "fingers")),
            "A(8) (m/s^2)",
            *(f"A(8) {axis} alone" for axis in axes),
            "EU value",
        ],
        rows,
    )
    text += "".join(f"\n{line}" for line in notes)
    first = next(iter(result.axes.values())).force
    columns = {"frequency_hz": first.f_hz}
    for axis, setup in result.axes.items():
        columns[f"{axis}_force_amplitude_n"] = np.abs(setup.force.amplitude_n)
        for name, r in result.responses[axis].items():
            columns |= {
                f"{axis}_{name}_a_{site}_amplitude_m_s2": np.abs(r.acceleration(site)) for site in r.a_hw
            }
    return data, text, columns
