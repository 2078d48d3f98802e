"""``avglove reproduce``: every study of the thesis and the report."""

from __future__ import annotations

import argparse
from typing import Any

from ._common import Command, folder_name, integer
from ._options import add_output_options, add_report_options, output_folder

__all__ = ["COMMAND"]

FINISHED = ("report.html", "comparison.csv")
MAX_PROCESSES = 64
"""The most worker processes ``--processes`` takes."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_output_options(
        parser, required=True, what="report.html, report.md, figures/, data/, comparison.csv and claims.csv"
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="smaller optimization budget and coarser grids (default: the full run)",
    )
    parser.add_argument(
        "--processes",
        type=integer(1, MAX_PROCESSES),
        metavar="N",
        help="worker processes for the sections that do not read each other, 1 to "
        f"{MAX_PROCESSES}; 1 runs them one after the other, with the same report "
        "(default: the cores)",
    )
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..progress import Progress
    from ..reproduce import STEPS, reproduce

    out = output_folder(args)
    bar = Progress(STEPS, "reproduce", "steps", enabled=False if args.quiet else None)
    try:
        result = reproduce(
            out, quick=args.quick, on_step=lambda i, n, label: bar.update(i, label), processes=args.processes
        )
    finally:
        bar.close()
    worst = max(
        (abs(r["rel_diff"]) for r in result.comparison if "tabulated parameters" in r["quantity"]),
        default=0.0,
    )
    data = {
        "out": str(out),
        "report": str(out / "report.html"),
        "markdown": str(out / "report.md"),
        "comparison": str(out / "comparison.csv"),
        "comparison_rows": len(result.comparison),
        "claims": str(out / "claims.csv"),
        "claims_checked": len(result.claims),
        "claims_that_do_not_hold": sum(not c.holds for c in result.claims),
        "figures": [str(f) for f in result.figures],
        "quick": args.quick,
        "processes": args.processes,
        "tables_5_1_to_5_3_largest_abs_rel_diff": worst,
    }
    text = (
        f"wrote {len(result.figures)} figures, {len(result.comparison)} comparison rows and "
        f"{len(result.claims)} checked claims ({data['claims_that_do_not_hold']} do not hold) to {folder_name(out)}\n"
        f"  open {out / 'report.html'}\n"
        f"  Tables 5.1-5.3 objectives at the tabulated parameters: largest |rel_diff| {worst:.3%}"
    )
    return data, text


COMMAND = Command(
    "reproduce",
    "run every study of the thesis and write the report",
    "Write DIR/report.html, DIR/report.md, DIR/figures/*.png, DIR/data/*.csv, DIR/comparison.csv "
    "(every number the thesis states against avglove) and DIR/claims.csv (every statement its text makes about "
    "a figure, checked against the model).",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove reproduce`` command: its options and what it runs."""
