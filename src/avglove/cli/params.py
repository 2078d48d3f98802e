"""``avglove params``: every model parameter with its unit, value and bounds."""

from __future__ import annotations

import argparse
from typing import Any

from ._common import Command, table
from ._options import add_hand_option, add_parameter_options, add_report_options, hand_and_parameters

__all__ = ["COMMAND"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..core.parameters import (
        GEL_GLOVE,
        KIND_UNITS,
        PARAMETER_NAMES,
        PHYSICAL_MAX,
        TIES,
        parameter_kind,
        parameter_unit,
    )
    from ..limits import HAND_ARM_NAMES
    from ..optimize.space import DesignSpace

    hand, values = hand_and_parameters(args)
    design = DesignSpace.thesis()
    ties_of = {tied: source for source, tied in TIES.items()}  # the ties Table 4.1 does not list
    tied_to = {tied: f"= {source} (tie)" for tied, source in ties_of.items()}
    data: dict[str, Any] = {}
    rows = []
    if not hand.takes_parameter_set:
        own = hand.parameter_values()
        for name, kind in hand.kinds.items():
            unit = KIND_UNITS[kind]
            data[name] = {
                "kind": kind,
                "unit": unit,
                "value": float(own[name]),
                "hand": hand.name,
                "design_bounds": None,
                "physical_max": PHYSICAL_MAX[kind],
            }
            rows.append([name, kind, unit, float(own[name]), "-", "-", f"0 to {PHYSICAL_MAX[kind]:g}"])
    for name in PARAMETER_NAMES:
        if not hand.takes_parameter_set and name in HAND_ARM_NAMES:
            continue
        kind = parameter_kind(name)
        bounds = None
        if name in design.names:
            j = design.names.index(name)
            bounds = [float(design.lower[j]), float(design.upper[j])]
        data[name] = {
            "kind": kind,
            "unit": parameter_unit(name),
            "value": float(values[name]),
            "table_4_1": float(GEL_GLOVE[name]),
            **({"tied_to": ties_of[name]} if name in ties_of else {}),
            "design_bounds": bounds,
            "physical_max": PHYSICAL_MAX[kind],
        }
        rows.append(
            [
                name,
                kind,
                parameter_unit(name),
                float(values[name]),
                tied_to[name] if name in tied_to else float(GEL_GLOVE[name]),
                "-" if bounds is None else f"{bounds[0]:g} to {bounds[1]:g}",
                f"0 to {PHYSICAL_MAX[kind]:g}",
            ]
        )
    header = ["name", "kind", "unit", "value", "Table 4.1", "design bounds (Sec. 5.2)", "allowed"]
    text = table(header, rows, left=(0, 1, 2))
    text += (
        "\nvalue: the set used (Table 4.1 unless --set/--config change it); Table 4.1: its value, or the parameter "
        "it is tied to where the table does not list it (Sec. 4.1); design bounds: the nine glove variables the "
        "optimizer and the fit vary; allowed: what --set accepts"
    )
    if hand.takes_parameter_set:
        return {"parameters": data}, text
    text += f"\nhand: {hand.title or hand.name} ({hand.axis}); its parameters first, from {hand.citation or 'its file'}"
    return {"hand": hand.describe(), "parameters": data}, text


COMMAND = Command(
    "params",
    "every model parameter with its unit, value and bounds",
    "List the parameters of the hand-arm and glove models (the thesis's Table 4.1 symbols) with their kind, SI "
    "unit, the value used (after --set/--config), the gel glove's value, the design bounds of the nine glove "
    "variables and the range --set accepts.",
    add_arguments,
    run,
)
"""The ``avglove params`` command: its options and what it runs."""
