"""``avglove power``: vibration power absorbed by each substructure, without and with the glove."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ..limits import MAX_FREQUENCY_HZ, MIN_FREQUENCY_HZ, SPECTRA
from ._common import INPUT_FILE, Command, choice, real, refuse_with, table
from ._options import (
    add_hand_option,
    add_output_options,
    add_parameter_options,
    add_range_option,
    add_report_options,
    hand_on_wheel,
    output_folder,
    with_hand,
)

__all__ = ["COMMAND"]

FINISHED = ("power.json",)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument(
        "--freq",
        nargs="+",
        type=real(MIN_FREQUENCY_HZ, MAX_FREQUENCY_HZ, unit="Hz"),
        metavar="F",
        help=f"frequencies in Hz, {MIN_FREQUENCY_HZ:g} to {MAX_FREQUENCY_HZ:g}",
    )
    add_range_option(
        where,
        every=False,
        more=": the band centres, with band powers, totals and the VPA-based transmissibility for --spectrum",
    )
    parser.add_argument(
        "--spectrum",
        type=choice(*SPECTRA),
        metavar="SPECTRUM",
        help="with --range: flat, unweighted (1 m/s^2 rms per band, or the --measured values), or "
        "wh, the same W_h-weighted (default: flat)",
    )
    parser.add_argument(
        "--measured",
        metavar="CSV",
        help="with --range: a measured one-third-octave spectrum, columns "
        "frequency_hz,acceleration_rms_m_s2 as for avglove exposure, one row per band of the "
        "range; " + INPUT_FILE + " (default: 1 m/s^2 rms per band)",
    )
    parser.add_argument(
        "--at",
        type=choice("handle", "base"),
        metavar="PLACE",
        help="where --measured was measured: the steering wheel (handle; the base motion follows "
        "from the ungloved model) or the column base (default: handle)",
    )
    add_output_options(parser, required=False, what="power.json and power.csv")
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import json

    from ..files import atomic_write_text
    from ..metrics.power import hand_groups, power_conventions, vibration_power, vpa_transmissibility

    if args.range_name is None:
        refuse_with(args, ("spectrum", "measured"), "with --freq (a band spectrum needs --range)")
    if args.measured is None:
        refuse_with(args, ("at",), "without --measured")
    hand, params, models = hand_on_wheel(args)
    out = output_folder(args)
    spectrum = None if args.range_name is None else (args.spectrum or "flat")
    if args.range_name is not None:
        result = vibration_power(params, bands=args.range_name, groups=hand_groups(hand), **models)
    else:
        result = vibration_power(params, f_hz=args.freq, groups=hand_groups(hand), **models)
    data = result.to_dict()
    names = list(data["groups"])
    rows = []
    for i, f in enumerate(result.frequency_hz):
        row: list[Any] = [float(f), data["input"]["ungloved"][i], data["input"]["gloved"][i]]
        row += [data["groups"][n]["ratio"][i] if "ratio" in data["groups"][n] else "-" for n in names]
        rows.append(row)
    unit = "W per (m/s^2)^2"
    text = table(
        ["f (Hz)", f"input ungloved ({unit})", f"input gloved ({unit})", *(f"{n} ratio (-)" for n in names)],
        rows,
    )
    if spectrum is not None:
        values: Any = spectrum
        if args.measured is not None:
            from ..io import read_band_spectrum
            from ..metrics.power import band_spectrum, measured_band_spectrum

            f_hz, a_rms = read_band_spectrum(args.measured, "--measured")
            try:
                base = measured_band_spectrum(
                    params,
                    f_hz,
                    a_rms,
                    args.range_name,
                    at=args.at or "handle",
                    reference=models["reference"],
                )
            except AvgloveError as error:
                raise AvgloveError(f"--measured {args.measured!r}: {error}") from None
            values = base * band_spectrum(spectrum, args.range_name)
        bands = vpa_transmissibility(result, values, args.range_name)
        data["range"] = {"name": args.range_name, **bands}
        summary_rows = [
            [n, g.get("ungloved_total_w", "-"), g.get("gloved_total_w", "-"), g.get("transmissibility", "-")]
            for n, g in bands["groups"].items()
        ]
        text += (
            f"\n\n{args.range_name} range, {spectrum} spectrum: total power (W) and VPA-based transmissibility\n"
            + table(["group", "ungloved (W)", "gloved (W)", "gloved/ungloved (-)"], summary_rows)
        )
    data["settings"] = power_conventions(spectrum)
    if args.measured is not None:
        data["settings"]["measured"] = {
            "file": args.measured,
            "at": args.at or "handle",
            "base_band_rms_m_s2": base.tolist(),
        }
    data, text = with_hand(hand, data, text)
    if out is not None:
        result.to_csv(out / "power.csv")
        atomic_write_text(out / "power.json", json.dumps(data, indent=2, allow_nan=False) + "\n")
    return data, text


COMMAND = Command(
    "power",
    "vibration power absorbed by the fingers, palm, arm, glove and pad, without and with the glove",
    "Mean power dissipated in every damper and substructure per unit base acceleration amplitude, in W per "
    "(m/s^2)^2, ungloved and gloved, with their ratio and the input power of the base; with --range, per "
    "one-third-octave band, in total and as a VPA-based glove transmissibility.",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove power`` command: its options and what it runs."""
