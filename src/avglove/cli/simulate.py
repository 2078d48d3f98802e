"""``avglove simulate random``: relative transmissibility from random base excitation."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ..limits import RANDOM_DEFAULTS as DEFAULTS
from ._common import Command, integer, real, table
from ._options import add_output_options, add_parameter_options, add_report_options, output_folder, parameters

__all__ = ["COMMAND"]

FINISHED = ("random_transmissibility.csv",)

MAX_SAMPLES = 5_000_000
"""The longest record simulated (samples, settling included): 1,000 s at 5 kHz."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--duration",
        type=real(0, 3600, unit="s", low_open=True),
        default=DEFAULTS["duration_s"],
        metavar="S",
        help=f"record length in s, up to 3600 (default: {DEFAULTS['duration_s']:g})",
    )
    parser.add_argument(
        "--fs",
        type=real(0, 1e6, unit="Hz", low_open=True),
        default=DEFAULTS["fs_hz"],
        metavar="HZ",
        help=f"sample rate in Hz, above twice the band's top (default: {DEFAULTS['fs_hz']:g})",
    )
    parser.add_argument(
        "--psd",
        type=real(1e-9, 1e6, unit="(m/s^2)^2/Hz"),
        default=DEFAULTS["psd"],
        metavar="V",
        help=f"one-sided PSD in (m/s^2)^2/Hz, 1e-9 to 1e6 (default: {DEFAULTS['psd']:g})",
    )
    parser.add_argument(
        "--band",
        type=real(0, 1e5, unit="Hz"),
        nargs=2,
        default=DEFAULTS["band_hz"],
        metavar=("LO", "HI"),
        help="excitation band in Hz, LO < HI (default: 4 1250)",
    )
    parser.add_argument(
        "--resolution",
        type=real(0, 1e4, unit="Hz", low_open=True),
        default=DEFAULTS["resolution_hz"],
        metavar="HZ",
        help=f"largest frequency spacing of the estimate in Hz (default: {DEFAULTS['resolution_hz']:g})",
    )
    parser.add_argument("--seed", type=integer(0, 2**63 - 1), default=1, help="random seed (default: 1)")
    add_output_options(parser, required=False, what="random_transmissibility.csv and .png")
    add_parameter_options(parser)
    add_report_options(parser)


def check(args: argparse.Namespace) -> None:
    """The limits that tie options together, said in the options' names."""
    from ..metrics.spectral import MIN_AVERAGES, segment_length

    lo, hi = args.band
    if lo >= hi:
        raise AvgloveError(f"--band {lo:g} {hi:g} is not allowed: need LO < HI")
    if hi >= args.fs / 2:
        raise AvgloveError(
            f"--fs {args.fs:g} is not allowed with --band up to {hi:g} Hz: need --fs > {2 * hi:g} (Nyquist)"
        )
    n = (args.duration + DEFAULTS["settle_s"]) * args.fs
    if n > MAX_SAMPLES:
        raise AvgloveError(
            f"--duration {args.duration:g} at --fs {args.fs:g} is {n:.4g} samples: "
            f"at most {MAX_SAMPLES:,} are simulated"
        )
    if args.resolution >= hi - lo:
        raise AvgloveError(
            f"--resolution {args.resolution:g} is not allowed: it must be finer than the band "
            f"({hi - lo:g} Hz)"
        )
    nperseg = segment_length(args.fs, args.resolution)
    need = (MIN_AVERAGES + 1) * nperseg / 2 / args.fs
    if args.duration < need:
        raise AvgloveError(
            f"--duration {args.duration:g} is too short for --resolution {args.resolution:g}: "
            f"need at least {need:.6g} s ({MIN_AVERAGES} averages)"
        )


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import numpy as np

    from ..metrics.transmissibility import SITES
    from ..metrics.weighting import band_centre_hz
    from ..progress import Progress
    from ..results import write_csv
    from ..studies.random_excitation import random_transmissibility

    params = parameters(args)
    check(args)
    out = output_folder(args)
    bar = Progress(4, "simulate", "stages", enabled=False if args.quiet else None)
    try:
        result = random_transmissibility(
            params,
            rng=np.random.default_rng(args.seed),
            duration_s=args.duration,
            fs_hz=args.fs,
            psd=args.psd,
            band_hz=tuple(args.band),
            resolution_hz=args.resolution,
            on_stage=lambda i, label: bar.update(i, label),
        )
    finally:
        bar.close()
    if result.frequency_hz.size == 0:
        raise AvgloveError(
            f"--band {args.band[0]:g} {args.band[1]:g} holds no frequency of the estimate at "
            f"--resolution {args.resolution:g}"
        )
    if out is not None:
        from ..plotting import save_figure

        write_csv(result.columns(), out / "random_transmissibility.csv")
        save_figure(result.plot(), out / "random_transmissibility.png")
    f = result.frequency_hz
    rows = []
    for centre in band_centre_hz(np.arange(0, 44)):
        if f[0] <= centre <= f[-1]:
            i = int(np.argmin(np.abs(f - centre)))
            rows.append(
                [float(f[i])]
                + [
                    float(getattr(result.site(site), k)[i])
                    for site in SITES
                    for k in ("estimated", "analytical", "coherence")
                ]
            )
    header = ["f (Hz)"] + [f"{site} {k}" for site in SITES for k in ("T est.", "T anal.", "coh.")]
    worst = result.worst_error()
    text = table(header, rows) + (
        f"\nlargest |estimated/analytical - 1|, 10-500 Hz, coherence > 0.99: {worst:.3%}"
        if np.isfinite(worst)
        else "\nno estimate with coherence > 0.99 within 10-500 Hz"
    )
    return result.to_dict(), text


COMMAND = Command(
    "random",
    "relative transmissibility from random base acceleration (H1), beside the analytical one",
    "Band-limited Gaussian base acceleration of flat PSD (Sec. 3.2), both models simulated by exact "
    "discretization, relative transmissibility estimated as |H1_gloved| / |H1_ungloved|.",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove simulate`` command: its options and what it runs."""
