"""``avglove exposure``: ISO 5349-1 a_hw and A(8) at the handle, palm and fingers."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ..limits import MIN_SIGNAL_RATE_HZ
from ._common import INPUT_FILE, Command, choice, real, table
from ._options import add_hand_option, add_parameter_options, add_report_options, hand_on_wheel, with_hand

__all__ = ["COMMAND"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument(
        "--spectrum",
        metavar="CSV",
        help="one-third-octave spectrum, columns frequency_hz,acceleration_rms_m_s2 "
        "(" + INPUT_FILE + "; this or --signal is required)",
    )
    source.add_argument(
        "--signal",
        metavar="CSV",
        help="acceleration record, column acceleration_m_s2 (with --fs) or time_s,acceleration_m_s2; "
        + INPUT_FILE,
    )
    parser.add_argument(
        "--fs",
        type=real(0, 1e7, unit="Hz", low_open=True),
        metavar="HZ",
        help=f"sample rate in Hz of a --signal without a time_s column, at least "
        f"{MIN_SIGNAL_RATE_HZ:g} for W_h up to 1250 Hz (default: none)",
    )
    parser.add_argument(
        "--at",
        type=choice("handle", "base"),
        default="handle",
        metavar="PLACE",
        help="measured at the steering wheel (handle) or the column base (default: handle)",
    )
    parser.add_argument(
        "--hours",
        type=real(0, 24, unit="h", low_open=True),
        default=8.0,
        metavar="H",
        help="daily exposure in hours, up to 24 (default: 8)",
    )
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def _hours(value: float | None) -> str:
    if value is None or value > 24:
        return "> 24"
    return f"{value:.3g}"


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..io import read_band_spectrum, read_csv_columns
    from ..metrics.exposure import ACTION_VALUE, LIMIT_VALUE, predict_exposure
    from ..metrics.transmissibility import SITES

    hand, params, models = hand_on_wheel(args)
    if args.spectrum is not None:
        if args.fs is not None:
            raise AvgloveError("--fs does not apply with --spectrum, only with --signal")
        f_hz, a_rms = read_band_spectrum(args.spectrum, "--spectrum")
        result = predict_exposure(params, spectrum=(f_hz, a_rms), at=args.at, hours=args.hours, **models)
    else:
        data = read_csv_columns(
            args.signal, ("time_s", "acceleration_m_s2"), required=("acceleration_m_s2",), option="--signal"
        )
        if "time_s" in data and args.fs is not None:
            raise AvgloveError("--fs does not apply: --signal has a time_s column")
        if "time_s" not in data and args.fs is None:
            raise AvgloveError(
                f"--signal {args.signal!r} has no time_s column: give its sample rate with --fs"
            )
        if data["acceleration_m_s2"].size < 2:
            raise AvgloveError(
                f"--signal {args.signal!r} has {data['acceleration_m_s2'].size} sample: need at least 2"
            )
        if args.fs is not None and args.fs < MIN_SIGNAL_RATE_HZ:
            raise AvgloveError(
                f"--fs {args.fs:g} is not allowed: W_h weights content up to 1250 Hz, "
                f"so the record must be sampled at >= {MIN_SIGNAL_RATE_HZ:g} Hz"
            )
        result = predict_exposure(
            params,
            signal=data["acceleration_m_s2"],
            t_s=data.get("time_s"),
            fs_hz=args.fs,
            at=args.at,
            hours=args.hours,
            option="--signal",
            **models,
        )
    rows = [["handle", "(measured)" if args.at == "handle" else "(predicted)", result.handle]]
    for site in SITES:
        for condition, value in getattr(result, site).items():
            rows.append([site, condition, value])
    text = table(
        [
            "place",
            "condition",
            "a_hw (m/s^2)",
            f"A(8) for {args.hours:g} h (m/s^2)",
            f"hours to {ACTION_VALUE:g} m/s^2",
            f"hours to {LIMIT_VALUE:g} m/s^2",
        ],
        [[p, c, v.a_hw, v.A8, _hours(v.hours_to_action), _hours(v.hours_to_limit)] for p, c, v in rows],
    )
    text += (
        f"\nEU 2002/44/EC: action value {ACTION_VALUE} m/s^2, limit value {LIMIT_VALUE} m/s^2"
        "\n'> 24': not reached within a day"
    )
    return with_hand(hand, result.to_dict(), text)


COMMAND = Command(
    "exposure",
    "ISO 5349-1 a_hw and A(8) at the handle, palm and fingers, with and without the glove",
    "Predict the W_h-weighted acceleration and daily exposure A(8) from a measured acceleration record or "
    "one-third-octave spectrum, against the EU action (2.5) and limit (5 m/s^2) values.",
    add_arguments,
    run,
)
"""The ``avglove exposure`` command: its options and what it runs."""
