"""``avglove params``: every model parameter with its unit, value and bounds."""

from __future__ import annotations

import argparse
from typing import Any

from ._common import Command, table
from ._options import add_parameter_options, add_report_options, parameters

__all__ = ["COMMAND"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_parameter_options(parser)
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..core.parameters import GEL_GLOVE, PARAMETER_NAMES, PHYSICAL_MAX, parameter_kind, parameter_unit
    from ..optimize.space import DesignSpace

    values = parameters(args)
    design = DesignSpace.thesis()
    data: dict[str, Any] = {}
    rows = []
    for name in PARAMETER_NAMES:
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
            "design_bounds": bounds,
            "physical_max": PHYSICAL_MAX[kind],
        }
        rows.append(
            [
                name,
                kind,
                parameter_unit(name),
                float(values[name]),
                float(GEL_GLOVE[name]),
                "-" if bounds is None else f"{bounds[0]:g} to {bounds[1]:g}",
                f"0 to {PHYSICAL_MAX[kind]:g}",
            ]
        )
    text = table(["name", "kind", "unit", "value", "Table 4.1", "design bounds (Sec. 5.2)", "allowed"], rows)
    text += (
        "\nvalue: the set used (Table 4.1 unless --set/--config change it); design bounds: the nine glove "
        "variables the optimizer and the fit vary; allowed: what --set accepts"
    )
    return {"parameters": data}, text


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
