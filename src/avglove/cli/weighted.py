"""``avglove weighted``: W_h-weighted relative transmissibility over band ranges."""

from __future__ import annotations

import argparse
from typing import Any

from ..limits import RANGES
from ._common import Command, table
from ._options import (
    add_hand_option,
    add_parameter_options,
    add_range_option,
    add_report_options,
    hand_on_wheel,
    with_hand,
)

__all__ = ["COMMAND"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_range_option(parser, default="all")
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..metrics.transmissibility import weighted_transmissibility

    hand, values, models = hand_on_wheel(args)
    names = list(RANGES) if args.range_name == "all" else [args.range_name]
    results = {name: weighted_transmissibility(values, name, **models) for name in names}
    data = {
        name: {k: v for k, v in r.to_dict().items() if k in ("bands", "T_pw", "T_fw")}
        for name, r in results.items()
    }
    rows = [
        [
            name,
            f"{r.bands[0]}-{r.bands[-1]}",
            f"{r.frequency_hz[0]:.3g}-{r.frequency_hz[-1]:.4g}",
            f"{r.T_pw:.4f}",
            f"{r.T_fw:.4f}",
        ]
        for name, r in results.items()
    ]
    text = table(["range", "bands", "f (Hz)", "T_pw", "T_fw"], rows)
    if hand.is_thesis:
        return data, text
    _, text = with_hand(hand, {}, text)
    return {name: {**values, "hand": hand.name} for name, values in data.items()}, text


COMMAND = Command(
    "weighted",
    "W_h-weighted relative transmissibility T_pw, T_fw over a band range",
    "Relative W_h-weighted palm and finger transmissibility (thesis Eqs. 5.1-5.4).",
    add_arguments,
    run,
)
"""The ``avglove weighted`` command: its options and what it runs."""
