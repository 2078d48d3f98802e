"""``avglove fit-hand``: identify a hand-arm model from a measured driving-point impedance."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ..limits import AXES
from ._common import INPUT_FILE, Command, choice, folder_name
from ._fit_options import add_fit_options, checked_space, enough_values, fit_value, parameter_table, run_fit
from ._options import (
    add_hand_option,
    add_output_options,
    add_parameter_options,
    add_record_option,
    add_report_options,
    hand_and_parameters,
    output_folder,
    records_of,
)

__all__ = ["COMMAND"]

FINISHED = ("fit-hand.json", "hand.toml")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--measured",
        required=True,
        metavar="CSV",
        help="the measured driving-point impedance: columns frequency_hz, modulus (|Z|, N s/m), phase_deg, "
        "optionally modulus_std and phase_std_deg (standard deviations, used as weights); increasing "
        "frequencies; or a Universal File (.uff, .unv) with one FRF record named Z in force per velocity units "
        "(as impedance --uff writes it); " + INPUT_FILE + " (a sample: avglove sample impedance-z)",
    )
    add_record_option(parser, "Z", single="Z")
    add_hand_option(parser)
    parser.add_argument(
        "--params",
        nargs="+",
        metavar="NAME",
        help="the hand's parameters fitted (default: all of them; each spans its value / 3 to x 3 unless "
        "--bounds gives it; avglove params --hand lists them)",
    )
    add_fit_options(parser, seed="the sample and the bootstrap", example="k1=1e3,1e4")
    parser.add_argument(
        "--name",
        metavar="NAME",
        help="the fitted hand's name, as its file states it (default: the --hand preset's name + '-fitted')",
    )
    parser.add_argument(
        "--axis",
        type=choice(*AXES),
        metavar="AXIS",
        help=f"the fitted hand's axis, {', '.join(AXES)}: the ISO 10068 range it is checked against "
        "(default: the --hand preset's axis)",
    )
    add_output_options(
        parser,
        required=True,
        what="hand.toml (the fitted hand, for --hand), fit-hand.json, fit-hand.csv and fit-hand.png",
    )
    add_parameter_options(parser)
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import json

    from ..files import atomic_write_text
    from ..plotting import save_figure
    from ..studies.fit import ImpedanceMeasurement, fit_hand, hand_fit_space

    measurement = ImpedanceMeasurement.from_csv(args.measured, "--measured", records_of(args, "Z"))
    hand, params = hand_and_parameters(args)
    space, bounds = checked_space(
        args, lambda names, pairs: hand_fit_space(hand, names, pairs, params), "k1=1e3,1e4"
    )
    if args.name is not None and (not args.name.strip() or "\n" in args.name):
        raise AvgloveError(f"--name {args.name!r} is not allowed: give a name on one line")
    enough_values(args, measurement.n_values, len(space.names))
    out = output_folder(args)
    fit = run_fit(
        args,
        "fit-hand",
        len(space.names),
        lambda **settings: fit_hand(
            measurement,
            hand,
            params=space.names,
            bounds=bounds,
            base=params,
            name=args.name,
            axis=args.axis,
            **settings,
        ),
    )
    data = fit.to_dict()
    data["settings"].update({"measured": args.measured, "seed": fit_value(args, "seed")})
    iso = data["iso"]
    text = parameter_table(data["parameters"], data["settings"]["bootstrap"])
    goodness = data["goodness_of_fit"]
    text += (
        f"\nresidual RMS {fit.residual_rms_log10:.4g} in log10 over {measurement.n_values} values (|Z| and phase)"
        f"\nmodel adequate: {'yes' if goodness['model_adequate'] else 'no'}: {goodness['reason']}"
        f"\nthe fitted hand's |Z| lies inside the ISO 10068 {iso['axis']} range at {iso['modulus_inside']} of "
        f"{iso['n']} centres (the phase at {iso['phase_inside']})"
    )
    fit.to_csv(out / "fit-hand.csv")
    save_figure(fit.plot(), out / "fit-hand.png")
    atomic_write_text(out / "hand.toml", fit.hand.to_toml())
    atomic_write_text(out / "fit-hand.json", json.dumps(data, indent=2, allow_nan=False) + "\n")
    text += f"\nwritten to {folder_name(out)} (the hand: --hand {out / 'hand.toml'})"
    return data, text


COMMAND = Command(
    "fit-hand",
    "identify a hand-arm model from a measured driving-point impedance",
    "Least squares on the complex log of the impedance (log10 |Z| and phase / ln 10) of a preset's topology "
    "(--hand), from a seeded Sobol sample, with fit's intervals, adequacy test, identifiability and outliers; "
    "writes the fitted hand as a file --hand reads, and says where its |Z| lies against the ISO 10068 range.",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove fit-hand`` command: its options and what it runs."""
