"""``avglove compare``: the model against measured transmissibility."""

from __future__ import annotations

import argparse
from typing import Any

from ._common import INPUT_FILE, Command, table
from ._options import (
    add_hand_option,
    add_output_options,
    add_parameter_options,
    add_record_option,
    add_report_options,
    hand_on_wheel,
    output_folder,
    records_of,
    with_hand,
)

__all__ = ["COMMAND"]

FINISHED = ("measured_comparison.csv",)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--measured",
        required=True,
        metavar="CSV",
        help="measured transmissibility: frequency_hz and any of palm_relative, finger_relative, "
        "palm, finger, palm_ungloved, finger_ungloved (fit's T_p, T_f are read as palm_relative, "
        "finger_relative); or a Universal File (.uff, .unv) of FRF records named after those columns in their "
        "first ID line (their moduli; as transmissibility --uff writes them); " + INPUT_FILE + " (required)",
    )
    add_record_option(parser, "palm_relative, finger_relative, palm, finger, palm_ungloved, finger_ungloved")
    add_output_options(parser, required=False, what="measured_comparison.csv and the figures")
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..studies.measured import compare_measured, read_measured

    hand, params, models = hand_on_wheel(args)
    out = output_folder(args)
    f, measured = read_measured(args.measured, "--measured", records_of(args))
    result = compare_measured(params, f, measured, **models)
    if out is not None:
        from ..plotting import save_figure
        from ..results import write_csv

        write_csv(result.columns(), out / "measured_comparison.csv")
        save_figure(result.plot(), out / "measured_overlay.png")
        save_figure(result.plot_errors(), out / "measured_errors.png")
    rows = [
        [name, c.rms_log10_error, 20 * c.rms_log10_error, f"{100 * c.max_deviation:.3g}%"]
        for name, c in result.comparisons.items()
    ]
    header = ["column", "rms log10 error (-)", "rms error (dB)", "largest |measured/model - 1|"]
    return with_hand(hand, result.to_dict(), table(header, rows))


COMMAND = Command(
    "compare",
    "compare the model with measured transmissibility",
    "Read frequency_hz and any of palm_relative, finger_relative, palm, finger, palm_ungloved, "
    "finger_ungloved; report r.m.s. log error and the largest deviation per band.",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove compare`` command: its options and what it runs."""
