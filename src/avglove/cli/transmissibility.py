"""``avglove transmissibility``: unweighted and relative transmissibility at given frequencies."""

from __future__ import annotations

import argparse
from typing import Any

from ..limits import MAX_FREQUENCY_HZ, SITES
from ._common import Command, real, table
from ._options import (
    add_hand_option,
    add_parameter_options,
    add_report_options,
    add_uff_option,
    hand_on_wheel,
    output_file,
    with_hand,
)

__all__ = ["COMMAND"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--freq",
        nargs="+",
        type=real(0, MAX_FREQUENCY_HZ, unit="Hz"),
        required=True,
        metavar="F",
        help=f"frequencies in Hz, 0 to {MAX_FREQUENCY_HZ:g} (required)",
    )
    add_uff_option(parser, "the complex transmissibilities (palm and fingers, ungloved, gloved, relative)")
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..metrics.transmissibility import transmissibility

    uff = output_file(args, "uff", "--uff", (".uff",))
    hand, values, models = hand_on_wheel(args)
    result = transmissibility(values, args.freq, **models)
    header = ["f (Hz)"] + [f"{s} {k}" for s in SITES for k in ("t_no_glove", "t_glove", "T")]
    rows = []
    for i, f in enumerate(result.frequency_hz):
        row: list[Any] = [float(f)]
        for site in SITES:
            r = result.site(site)
            row += [float(r.ungloved[i]), float(r.gloved[i]), float(r.relative[i])]
        rows.append(row)
    data, text = with_hand(hand, result.to_dict(), table(header, rows))
    if uff is not None:
        from ..metrics.transmissibility import transmissibility_frfs
        from ..uff import write_frfs

        write_frfs(uff, args.freq, transmissibility_frfs(values, args.freq, **models))
        data["uff"] = str(uff)
        text += f"\nwritten to {uff} (UFF 58 FRFs: palm and finger, ungloved, gloved, relative)"
    return data, text


COMMAND = Command(
    "transmissibility",
    "unweighted and relative palm/finger transmissibility at given frequencies",
    "Unweighted t = |z|/Z_0 without and with the glove, and relative T = t_glove/t_no_glove.",
    add_arguments,
    run,
)
"""The ``avglove transmissibility`` command: its options and what it runs."""
