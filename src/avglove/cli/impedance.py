"""``avglove impedance``: a hand's driving-point impedance against the ISO 10068 reference range."""

from __future__ import annotations

import argparse
from typing import Any

from ..limits import AXES, ISO10068_SPAN_HZ, MAX_FREQUENCY_HZ
from ._common import Command, choice, real, table
from ._options import (
    add_hand_option,
    add_output_options,
    add_parameter_options,
    add_report_options,
    add_uff_option,
    hand_and_parameters,
    output_file,
    output_folder,
)

__all__ = ["COMMAND"]

FINISHED = ("impedance.json",)

_ISO_KEYS = (
    "modulus_lower",
    "modulus_upper",
    "phase_lower_deg",
    "phase_upper_deg",
    "inside",
    "modulus_inside",
    "phase_inside",
)
"""What each frequency's record takes from the ISO check's (:meth:`ImpedanceCheck.rows`)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_hand_option(parser)
    parser.add_argument(
        "--axis",
        type=choice(*AXES),
        metavar="AXIS",
        help=f"the ISO 10068 range compared with: {', '.join(AXES)} (default: the hand's own axis)",
    )
    low, high = ISO10068_SPAN_HZ
    parser.add_argument(
        "--freq",
        nargs="+",
        type=real(0, MAX_FREQUENCY_HZ, unit="Hz", low_open=True),
        metavar="F",
        help=f"frequencies in Hz, {low:g} to {high:g} for the ISO check (any > 0 with --no-iso) "
        "(default: the standard's 18 one-third-octave centres)",
    )
    parser.add_argument(
        "--no-iso",
        action="store_true",
        help="no comparison with the ISO 10068 range at --freq (the 18 centres are still compared)",
    )
    add_output_options(parser, required=False, what="impedance.csv, impedance.png and impedance.json")
    add_uff_option(parser, "the impedance Z = F/v (N s/m)")
    add_parameter_options(parser)
    add_report_options(parser)


def _words(check: Any) -> str:
    """One line: where the hand's |Z| and phase lie against the range, and the centres it leaves."""
    data = check.to_dict()
    n = data["n"]
    left = [
        f"{row['frequency_hz']:g} Hz ({row['modulus_excess']:+.0%})"
        for row in data["centres"]
        if not row["modulus_inside"]
    ]
    text = (
        f"|Z| inside the ISO 10068 {data['axis']} range at {data['modulus_inside']} of {n} centres, "
        f"the phase at {data['phase_inside']} of {n}, both at {data['inside']}"
    )
    return text + (f"; |Z| outside at {', '.join(left)}" if left else "")


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import json

    from ..files import atomic_write_text
    from ..metrics.impedance import driving_point

    uff = output_file(args, "uff", "--uff", (".uff",))
    hand, params = hand_and_parameters(args)
    out = output_folder(args)
    axis = args.axis or hand.axis
    result = driving_point(hand, args.freq, params)
    centres = result if args.freq is None else driving_point(hand, None, params)
    iso = centres.check(axis)
    at_freq = None if args.no_iso else (iso if args.freq is None else result.check(axis, option="--freq"))
    checked = at_freq.rows() if at_freq is not None else []
    rows = []
    records = []
    for i, f in enumerate(result.frequency_hz):
        record = {
            "frequency_hz": float(f),
            "modulus": float(result.modulus[i]),
            "phase_deg": float(result.phase_deg[i]),
            "real": float(result.Z.real[i]),
            "imag": float(result.Z.imag[i]),
            "apparent_mass_kg": float(result.apparent_mass_kg[i]),
            "absorbed_power": float(result.absorbed_power[i]),
        }
        row: list[Any] = [float(f), record["modulus"], record["phase_deg"], record["apparent_mass_kg"]]
        row.append(record["absorbed_power"])
        if checked:
            c = checked[i]  # the check's own record at this frequency (ImpedanceCheck.rows)
            record.update({key: c[key] for key in _ISO_KEYS})
            row += [
                f"{c['modulus_lower']:.4g} to {c['modulus_upper']:.4g}",
                "yes" if c["modulus_inside"] else "no",
                f"{c['phase_lower_deg']:.4g} to {c['phase_upper_deg']:.4g}",
                "yes" if c["phase_inside"] else "no",
            ]
        records.append(record)
        rows.append(row)
    header = ["f (Hz)", "|Z| (N s/m)", "phase (deg)", "|F/a| (kg)", "P/|v|^2 (W s^2/m^2)"]
    if at_freq is not None:
        header += [f"ISO {axis} |Z|", "inside", f"ISO {axis} phase", "inside"]
    data = {
        "hand": hand.describe(),
        "parameters": {name: float(value) for name, value in hand.parameter_values(params).items()},
        "axis": axis,
        "conventions": {
            "handle": "the handle's motion prescribed; the skin masses move with it (counted in F)",
            "Z": "F/v (N s/m), phase of F relative to v (deg)",
            "apparent_mass_kg": "|F/a| (kg)",
            "absorbed_power": "mean power per unit handle velocity amplitude squared, Re(Z)/2 (W s^2/m^2)",
        },
        "frequencies": records,
        "iso": iso.to_dict(),
    }
    note = (
        ""
        if axis == hand.axis
        else f"\nnote: hand {hand.name!r} is a {hand.axis} model, compared with the {axis} range"
    )
    text = table(header, rows) + "\n" + _words(iso) + note
    if uff is not None:
        from ..uff import write_frfs

        write_frfs(uff, result.frequency_hz, {"Z": result.Z}, quantity="impedance")
        data["uff"] = str(uff)
        text += f"\nwritten to {uff} (a UFF 58 FRF: Z in N s/m)"
    if out is not None:
        from ..plotting import save_figure

        result.to_csv(out / "impedance.csv")
        save_figure(result.plot(axis), out / "impedance.png")
        atomic_write_text(out / "impedance.json", json.dumps(data, indent=2, allow_nan=False) + "\n")
    return data, text


COMMAND = Command(
    "impedance",
    "a hand's driving-point impedance, apparent mass and absorbed power, against ISO 10068",
    "The mechanical impedance Z = F/v of a hand-arm model at the handle, its handle's motion prescribed and its "
    "skin masses moving with it, with the apparent mass F/a and the power absorbed per unit handle velocity "
    "squared; compared with the reference range of ISO 10068:2012 at its 18 one-third-octave centres, 10-500 Hz "
    "(the shipped values' source is in the JSON).",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove impedance`` command: its options and what it runs."""
