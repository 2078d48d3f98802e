"""``avglove sample NAME``: the path of a shipped sample input (``fit``, ``compare``, ``exposure``, ``exposure-3axis``, ``impedance-*``)."""

from __future__ import annotations

import argparse
from typing import Any

from ._common import Command, choice
from ._options import add_report_options

__all__ = ["COMMAND"]

NAMES = ("fit", "compare", "exposure", "exposure-3axis", "impedance-x", "impedance-y", "impedance-z")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "name",
        type=choice(*NAMES),
        metavar="NAME",
        help="fit (a measured T_p, T_f with std columns), compare (measured palm_relative, finger_relative), "
        "exposure (a one-third-octave handle spectrum), exposure-3axis (a triaxial handle record, for "
        "exposure --signal) or impedance-x, impedance-y, impedance-z (the ISO 10068 "
        "mean driving-point impedance of that axis, for fit-hand)",
    )
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..studies.samples import SAMPLES, sample_path

    path = sample_path(args.name)
    header = path.read_text(encoding="utf-8").splitlines()[0].split(",")
    return {"name": args.name, "path": str(path), "columns": header, "what": SAMPLES[args.name]}, str(path)


COMMAND = Command(
    "sample",
    "the path of a sample input file: fit, compare, exposure, exposure-3axis or impedance-x|y|z",
    "Print the path of a sample CSV shipped with avglove, made by the model (seeded): for a first run, e.g. "
    'avglove fit --measured "$(avglove sample fit)" --out fit_out.',
    add_arguments,
    run,
)
"""The ``avglove sample`` command: its options and what it runs."""
