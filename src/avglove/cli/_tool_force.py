"""The operating force of ``avglove tool`` from its options: a pulse train, a rotating unbalance (on one axis or
turning across ``--rotation-axis``) or measured tones (one column or one per axis), by axis."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ..limits import MAX_FORCED_HARMONIC, MAX_FREQUENCY_HZ
from ._common import or_default, refuse_with
from ._tool_options import DEFAULTS, NONLINEAR_HARMONICS

__all__ = ["force_from"]


def force_from(args: argparse.Namespace) -> tuple[dict[str | None, Any], float | None]:
    """The force's harmonics by axis (None: one force, its axis not named) and the spacing of those left
    out (a blow frequency), from the options."""
    from ..excitation import PulseRecord, PulseTrain, RotatingUnbalance
    from ..io import read_csv_columns

    kind = or_default(args, "excitation", DEFAULTS)
    pulse = ("blow_hz", "peak_force_n", "pulse_ms", "pulse_shape", "pulse_record", "harmonics")
    if kind != "pulse":
        refuse_with(args, pulse, f"to --excitation {kind} (it is for pulse)")
    if kind != "unbalance":
        refuse_with(
            args,
            ("unbalance_kg_m", "rotation_hz", "rotation_axis"),
            f"to --excitation {kind} (it is for unbalance)",
        )
    if kind != "spectrum":
        refuse_with(args, ("force_spectrum",), f"to --excitation {kind} (it is for spectrum)")
    if args.rotation_axis is not None:
        refuse_with(args, ("force_axis",), "with --rotation-axis (the unbalance turns across it)")
    axis = args.force_axis
    if kind == "unbalance":
        from ..studies.tool.axes import unbalance_forces

        rotor = RotatingUnbalance(
            or_default(args, "unbalance_kg_m", DEFAULTS), or_default(args, "rotation_hz", DEFAULTS)
        )
        if args.rotation_axis is not None:
            return unbalance_forces(rotor, args.rotation_axis), None
        return {axis: rotor.harmonics()}, None
    if kind == "spectrum":
        return _spectrum(args), None
    blow = or_default(args, "blow_hz", DEFAULTS)
    nonlinear = (args.absorber or "").startswith("nl")
    n = (
        args.harmonics
        if args.harmonics is not None
        else NONLINEAR_HARMONICS
        if nonlinear
        else DEFAULTS["harmonics"]
    )
    if nonlinear and n > MAX_FORCED_HARMONIC:
        raise AvgloveError(
            f"--harmonics {n} with --absorber {args.absorber}: a nonlinear absorber is balanced with at most "
            f"{MAX_FORCED_HARMONIC} harmonics"
        )
    if (n + 1) * blow >= MAX_FREQUENCY_HZ:
        most = int(MAX_FREQUENCY_HZ / blow) - 2
        which = f"--harmonics {n}" if args.harmonics is not None else f"the default {n} harmonics"
        raise AvgloveError(
            f"--blow-hz {blow:g} with {which}: the harmonics and the first left out must stay below "
            f"{MAX_FREQUENCY_HZ:g} Hz; give --harmonics {most} or fewer"
        )
    if args.pulse_record is not None:
        refuse_with(
            args, ("peak_force_n", "pulse_ms", "pulse_shape"), "with --pulse-record (the record is the pulse)"
        )
        samples = read_csv_columns(
            args.pulse_record, ["force_n"], required=["force_n"], option="--pulse-record"
        )["force_n"]
        try:
            return {axis: PulseRecord(blow, samples).harmonics(n)}, blow
        except AvgloveError as error:
            raise AvgloveError(f"--pulse-record {args.pulse_record!r}: {error}") from None
    pulse_ms = or_default(args, "pulse_ms", DEFAULTS)
    if pulse_ms / 1e3 > 1 / blow:
        raise AvgloveError(
            f"--pulse-ms {pulse_ms:g} is longer than a blow period at --blow-hz {blow:g} ({1e3 / blow:g} ms)"
        )
    train = PulseTrain(
        blow,
        or_default(args, "peak_force_n", DEFAULTS),
        pulse_ms / 1e3,
        or_default(args, "pulse_shape", DEFAULTS),
    )
    return {axis: train.harmonics(n)}, blow


def _spectrum(args: argparse.Namespace) -> dict[str | None, Any]:
    """``--force-spectrum``: one force (``amplitude_n``, along ``--force-axis``) or a column per axis."""
    import numpy as np

    from ..excitation import force_spectrum
    from ..io import read_csv_columns
    from ..limits import AXES

    if args.force_spectrum is None:
        raise AvgloveError(
            "--excitation spectrum needs --force-spectrum CSV (columns frequency_hz,amplitude_n)"
        )
    per_axis = {f"amplitude_{axis}_n": axis for axis in AXES}
    columns = read_csv_columns(
        args.force_spectrum,
        ["frequency_hz", "amplitude_n", *per_axis],
        required=["frequency_hz"],
        option="--force-spectrum",
    )
    where = f"--force-spectrum {args.force_spectrum!r}"
    f_hz = columns["frequency_hz"]
    if np.any((f_hz <= 0) | (f_hz > MAX_FREQUENCY_HZ)):
        raise AvgloveError(f"{where}: every frequency_hz must be > 0 and <= {MAX_FREQUENCY_HZ:g} Hz")
    named = {axis: columns[name] for name, axis in per_axis.items() if name in columns}
    if "amplitude_n" in columns and named:
        raise AvgloveError(f"{where}: amplitude_n (one axis) beside a column per axis: give one or the other")
    if "amplitude_n" not in columns and not named:
        raise AvgloveError(f"{where}: give amplitude_n or a column per axis ({', '.join(per_axis)})")
    if named:
        refuse_with(args, ("force_axis",), f"with {where}: its columns name their axes")
        named = {axis: values for axis, values in named.items() if np.any(values != 0)} or named
    try:
        if named:
            return {axis: force_spectrum(f_hz, values) for axis, values in named.items()}
        return {args.force_axis: force_spectrum(f_hz, columns["amplitude_n"])}
    except AvgloveError as error:
        raise AvgloveError(f"{where}: {error}") from None
