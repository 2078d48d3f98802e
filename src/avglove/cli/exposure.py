"""``avglove exposure``: ISO 5349-1 a_hw and A(8) at the handle, palm and fingers."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ..limits import MIN_SIGNAL_RATE_HZ
from ._axes import add_axis_options, axes_given, axis_hands, axis_notes
from ._common import INPUT_FILE, Command, choice, integer, real, refuse_with, table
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
        help="acceleration record: one axis, column acceleration_m_s2 (the --hand's axis), or triaxial, "
        "columns acceleration_x_h_m_s2,acceleration_y_h_m_s2,acceleration_z_h_m_s2 (a_hv of ISO 5349-1 over "
        "the three); with time_s or --fs; or a Universal File (.uff, .unv: data-set 58 time records, their "
        "units converted to SI, see --record, --node); " + INPUT_FILE,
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
    parser.add_argument(
        "--record",
        type=integer(1, 100000),
        metavar="N",
        help="a Universal File --signal (.uff, .unv, data-set 58): its time record N, from 1 (default: its only "
        "record, or a node's three directions)",
    )
    parser.add_argument(
        "--node",
        type=integer(0, 10**9),
        metavar="N",
        help="a Universal File --signal: the records of response node N (x, y, z: a triaxial record), or one "
        "with --direction (default: none)",
    )
    parser.add_argument(
        "--direction",
        type=choice("x", "y", "z"),
        metavar="DIR",
        help="a Universal File --signal: with --node, the record of this direction, x, y or z (default: none)",
    )
    add_hand_option(parser)
    add_axis_options(parser, "a triaxial --signal")
    add_parameter_options(parser)
    add_report_options(parser)


def _hours(value: float | None) -> str:
    if value is None or value > 24:
        return "> 24"
    return f"{value:.3g}"


def _uff(args: argparse.Namespace) -> tuple[dict[Any, Any], float]:
    """A UFF ``--signal``: one time record (one axis) or a node's three (x, y, z: x_h, y_h, z_h), in m/s^2."""
    import numpy as np

    from ..limits import AXES
    from ..uff import read_uff, select_records

    if args.fs is not None:
        raise AvgloveError(f"--fs does not apply: the Universal File {args.signal!r} states its sample rate")
    where = f"--signal {args.signal!r}"
    chosen = select_records(
        read_uff(args.signal, "--signal"), where, number=args.record, node=args.node, direction=args.direction
    )
    samples = [record.time_record(where) for record in chosen]
    if len(chosen) == 1:
        return {None: samples[0][0]}, samples[0][1]
    by_axis = {abs(r.rsp_dir): sample for r, sample in zip(chosen, samples, strict=True)}
    if len({r.rsp_node for r in chosen}) > 1 or sorted(by_axis) != [1, 2, 3] or len(chosen) != 3:
        have = ", ".join(r.where for r in chosen)
        raise AvgloveError(
            f"{where}: {have}: give --record N (one record) or --node N with one record per direction x, y, z"
        )
    rates = [fs for _, fs in by_axis.values()]
    if np.ptp(rates) > 1e-9 * max(rates):
        raise AvgloveError(
            f"{where}: the three directions are sampled at different rates ({sorted(rates)} Hz)"
        )
    # records of unequal length are refused by predict_triaxial_exposure, as a CSV's would be
    return {axis: by_axis[i + 1][0] for i, axis in enumerate(AXES)}, rates[0]


def _record(args: argparse.Namespace) -> tuple[dict[Any, Any], Any, float | None]:
    """The ``--signal`` record by axis, its times and its sample rate (``--fs``, or a Universal File's)."""
    from ..io import read_acceleration_record
    from ..uff import is_uff

    if is_uff(args.signal):
        records, fs = _uff(args)
        return records, None, fs
    refuse_with(
        args, ("record", "node", "direction"), "to a CSV --signal (they choose a Universal File's records)"
    )
    records, t_s = read_acceleration_record(args.signal, "--signal")
    if t_s is not None and args.fs is not None:
        raise AvgloveError("--fs does not apply: --signal has a time_s column")
    if t_s is None and args.fs is None:
        raise AvgloveError(f"--signal {args.signal!r} has no time_s column: give its sample rate with --fs")
    size = next(iter(records.values())).size
    if size < 2:
        raise AvgloveError(f"--signal {args.signal!r} has {size} sample: need at least 2")
    if args.fs is not None and args.fs < MIN_SIGNAL_RATE_HZ:
        raise AvgloveError(
            f"--fs {args.fs:g} is not allowed: W_h weights content up to 1250 Hz, "
            f"so the record must be sampled at >= {MIN_SIGNAL_RATE_HZ:g} Hz"
        )
    return records, t_s, args.fs


def _columns(hours: float) -> list[str]:
    from ..metrics.exposure import ACTION_VALUE, LIMIT_VALUE

    return [
        f"A(8) for {hours:g} h (m/s^2)",
        f"hours to {ACTION_VALUE:g} m/s^2",
        f"hours to {LIMIT_VALUE:g} m/s^2",
    ]


def _eu_lines() -> str:
    from ..metrics.exposure import ACTION_VALUE, LIMIT_VALUE

    return (
        f"\nEU 2002/44/EC: action value {ACTION_VALUE} m/s^2, limit value {LIMIT_VALUE} m/s^2"
        "\n'> 24': not reached within a day"
    )


def _triaxial(
    args: argparse.Namespace, hand: Any, params: Any, records: dict, t_s: Any, fs: float | None
) -> tuple[dict, str]:
    """``exposure`` of a record that names its axes: each axis's a_hw, a_hv, A(8)."""
    from ..metrics.triaxial import AxisHand, predict_triaxial_exposure

    hands, glove = axis_hands(args, hand)
    unrecorded = [axis for axis in hands if axis not in records and axis != hand.axis]
    if unrecorded:
        raise AvgloveError(
            f"--hand-{unrecorded[0][0]} does not apply: --signal {args.signal!r} does not record {unrecorded[0]}"
        )
    chosen = {
        axis: AxisHand.of(h, params, glove=axis in glove) for axis, h in hands.items() if axis in records
    }
    result = predict_triaxial_exposure(
        records, fs_hz=fs, t_s=t_s, at=args.at, hours=args.hours, hands=chosen, option="--signal"
    )
    data = result.to_dict()
    axes = result.recorded
    rows = [
        ["handle", "(measured)" if args.at == "handle" else "(predicted)", result.handle_a_hw, result.handle]
    ]
    for site in ("palm", "finger"):
        for condition, total in getattr(result, site).items():
            per_axis = {
                axis: values[site][condition] for axis, values in result.axes.items() if values is not None
            }
            rows.append([site, condition, per_axis, total])
    text = table(
        [
            "place",
            "condition",
            *(f"a_hw {axis} (m/s^2)" for axis in axes),
            "a_hv (m/s^2)",
            *_columns(args.hours),
        ],
        [
            [
                p,
                c,
                *(values.get(axis, "-") for axis in axes),
                v.a_hw,
                v.A8,
                _hours(v.hours_to_action),
                _hours(v.hours_to_limit),
            ]
            for p, c, values, v in rows
        ],
    )
    gloved = bool(result.palm)
    lines = [f"dominant axis at the handle: {result.dominant}"]
    if len(axes) == 1:
        lines.append(f"one axis ({axes[0]}): a_hv = its a_hw, the other two taken as zero")
    if result.palm and len(result.hand_axes) < len(axes):
        lines.append(f"palm and finger a_hv over {', '.join(result.hand_axes)} only")
    lines += axis_notes(axes, {a: h for a, h in hands.items() if a in records}, glove, gloved)
    data["notes"] = lines
    text += "\n" + "\n".join(lines) + _eu_lines()
    return data, text


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..io import read_band_spectrum
    from ..metrics.exposure import predict_exposure
    from ..metrics.transmissibility import SITES

    hand, params, models = hand_on_wheel(args)
    one_axis = ""
    if args.spectrum is not None:
        if args.fs is not None:
            raise AvgloveError("--fs does not apply with --spectrum, only with --signal")
        if axes_given(args):
            raise AvgloveError(
                "--hand-x, --hand-y, --hand-z and --glove-axes apply to a triaxial --signal only"
            )
        f_hz, a_rms = read_band_spectrum(args.spectrum, "--spectrum")
        result = predict_exposure(params, spectrum=(f_hz, a_rms), at=args.at, hours=args.hours, **models)
    else:
        records, t_s, fs = _record(args)
        if None not in records:
            return with_hand(hand, *_triaxial(args, hand, params, records, t_s, fs))
        if axes_given(args):
            raise AvgloveError(
                f"--hand-x, --hand-y, --hand-z and --glove-axes apply to a triaxial --signal; {args.signal!r} "
                "has one column, acceleration_m_s2"
            )
        result = predict_exposure(
            params,
            signal=records[None],
            t_s=t_s,
            fs_hz=fs,
            at=args.at,
            hours=args.hours,
            option="--signal",
            **models,
        )
        from ..uff import is_uff

        triaxial = (
            "a node's x, y and z records (--node N) are a triaxial record"
            if is_uff(args.signal)
            else "a triaxial record names its columns (acceleration_x_h_m_s2, ...)"
        )
        one_axis = f"\none axis, taken as {hand.axis} (the hand's): a_hv = its a_hw, the other two taken as zero; {triaxial}"
    rows = [["handle", "(measured)" if args.at == "handle" else "(predicted)", result.handle]]
    for site in SITES:
        for condition, value in getattr(result, site).items():
            rows.append([site, condition, value])
    text = table(
        ["place", "condition", "a_hw (m/s^2)", *_columns(args.hours)],
        [[p, c, v.a_hw, v.A8, _hours(v.hours_to_action), _hours(v.hours_to_limit)] for p, c, v in rows],
    )
    text += one_axis + _eu_lines()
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
