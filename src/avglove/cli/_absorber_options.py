"""The options of ``avglove absorber``: the design, the balance of the nonlinear variants, the stroke and
the optimization; each with its limits and default (:data:`DEFAULTS`)."""

from __future__ import annotations

import argparse

from ..limits import (
    ABSORBER_LIMITS,
    EU_ACTION_VALUE_M_S2,
    MAX_HARMONIC,
    MIN_DAMPING_RATIO,
    RANDOM_STARTS,
    VARIANTS,
)
from ._common import INPUT_FILE, choice, integer, inward, real
from ._options import (
    add_nsga2_options,
    add_output_options,
    add_parameter_options,
    add_range_option,
    add_report_options,
)

DEFAULTS = {
    "mass_ratio": 0.05,
    "tuning_hz": 10.0,
    "damping_ratio": 0.05,
    "inertance_ratio": 0.05,
    "k_nl": 1e8,
    "levels": (0.002, 0.005, 0.01),
    "f_range": (4.0, 40.0),
    "at": "handle",
    "range_name": "all",
    "max_mass_ratio": 0.1,
    "pop": 60,
    "generations": 100,
    "seed": 1,
    "handle_accel": EU_ACTION_VALUE_M_S2,
    "min_damping_ratio": MIN_DAMPING_RATIO,
    "starts": RANDOM_STARTS,
}


MAX_K_NL = 1e12
"""The largest cubic stiffness accepted (N/m^3)."""


MIN_LEVEL_M = 1e-6
"""The smallest base displacement amplitude of harmonic balance (m): 1 micrometre."""


MAX_LEVEL_M = 0.05
"""The largest base displacement amplitude of harmonic balance (m)."""


MAX_BALANCE_HZ = 1250.0
"""The top of the harmonic-balance frequency range (Hz)."""


MAX_STARTS = 1000
"""The most random starts per band of the basin check."""


MAX_HANDLE_ACCEL = 1000.0
"""The largest W_h-weighted handle acceleration accepted for the stroke (m/s^2)."""


def _harmonics(text: str) -> int:
    allowed = f"an odd whole number from 1 to {MAX_HARMONIC}"
    try:
        value = integer(1, MAX_HARMONIC)(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: {allowed}") from None
    if value % 2 == 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: {allowed}")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    _design_arguments(parser)
    _balance_arguments(parser)
    _stroke_arguments(parser)
    _optimize_arguments(parser)
    add_output_options(parser, required=False, what="the CSV data and figures")
    add_parameter_options(parser)
    add_report_options(parser)


def _design_arguments(parser: argparse.ArgumentParser) -> None:
    """The absorber evaluated: its variant, place, mass, tuning, damping, inertance and cubic stiffness."""
    d = DEFAULTS
    mass, tuning, zeta, inertance = (
        ABSORBER_LIMITS[k] for k in ("mass_ratio", "f_a_hz", "zeta_a", "inertance_ratio")
    )
    parser.add_argument(
        "--variant",
        type=choice(*VARIANTS),
        default="tva",
        metavar="VARIANT",
        help="tva (mass-spring-damper), tva-inerter, nltva or nltva-inerter (with a cubic "
        "spring); with --optimize tva or tva-inerter (default: tva)",
    )
    parser.add_argument(
        "--at",
        type=choice("handle", "base"),
        metavar="PLACE",
        help=f"attach to the handle or the base (default: {d['at']})",
    )
    parser.add_argument(
        "--mass-ratio",
        type=real(*mass),
        metavar="MU",
        help=f"absorber mass / handle mass m_a/m_H, {mass[0]:g} to {mass[1]:g} "
        f"(default: {d['mass_ratio']:g})",
    )
    parser.add_argument(
        "--tuning-hz",
        type=real(*tuning, unit="Hz"),
        metavar="HZ",
        help=f"absorber tuning frequency in Hz, {inward(*tuning)} (default: {d['tuning_hz']:g})",
    )
    parser.add_argument(
        "--damping-ratio",
        type=real(*zeta),
        metavar="ZETA",
        help=f"absorber damping ratio, {zeta[0]:g} to {zeta[1]:g} (default: {d['damping_ratio']:g})",
    )
    parser.add_argument(
        "--inertance-ratio",
        type=real(*inertance),
        metavar="R",
        help=f"inertance / handle mass b_a/m_H of the inerter variants, {inertance[0]:g} to "
        f"{inertance[1]:g} (default: {d['inertance_ratio']:g})",
    )
    parser.add_argument(
        "--k-nl",
        type=real(0, MAX_K_NL, unit="N/m^3"),
        metavar="K",
        help=f"cubic stiffness in N/m^3 of the nonlinear variants, 0 to {MAX_K_NL:g} "
        f"(default: {d['k_nl']:g})",
    )


def _balance_arguments(parser: argparse.ArgumentParser) -> None:
    """The harmonic balance of the nonlinear variants: levels, frequency range, harmonics."""
    parser.add_argument(
        "--levels",
        type=real(MIN_LEVEL_M, MAX_LEVEL_M, unit="m"),
        nargs="+",
        metavar="Z0",
        help=f"base displacement amplitudes in m for the harmonic balance of the nonlinear "
        f"variants, {MIN_LEVEL_M:g} to {MAX_LEVEL_M:g} (default: 0.002 0.005 0.01)",
    )
    parser.add_argument(
        "--f-range",
        type=real(0, MAX_BALANCE_HZ, unit="Hz", low_open=True),
        nargs=2,
        metavar=("LO", "HI"),
        help=f"frequency range in Hz of the harmonic balance of the nonlinear variants, "
        f"LO < HI <= {MAX_BALANCE_HZ:g} (default: 4 40)",
    )
    parser.add_argument(
        "--harmonics",
        type=_harmonics,
        metavar="H",
        help=f"highest harmonic of the balance of the nonlinear variants, odd, 1 to {MAX_HARMONIC} "
        "(default: chosen per level, H = 1, 3, .. until every peak amplitude changes by less "
        "than 1e-3 of its largest from H - 2 to H)",
    )
    parser.add_argument(
        "--starts",
        type=integer(0, MAX_STARTS),
        metavar="N",
        help="seeded random starts per band of the nonlinear variants' basin check (a time integration "
        "from rest and from N random states, each settled response matched to a balanced solution or "
        f"kept as a subharmonic or non-periodic attractor), 0 to {MAX_STARTS} (default: {RANDOM_STARTS})",
    )


def _stroke_arguments(parser: argparse.ArgumentParser) -> None:
    """What the stroke is computed for, and the least damping a damper reaches."""
    zeta = ABSORBER_LIMITS["zeta_a"]
    parser.add_argument(
        "--handle-accel",
        type=real(0, MAX_HANDLE_ACCEL, unit="m/s^2", low_open=True),
        metavar="A",
        help=f"W_h-weighted r.m.s. handle acceleration in m/s^2 at which each band alone gives the "
        f"absorber's stroke, above 0 and up to {MAX_HANDLE_ACCEL:g} (default: "
        f"{EU_ACTION_VALUE_M_S2:g}, the EU exposure action value)",
    )
    parser.add_argument(
        "--handle-spectrum",
        metavar="CSV",
        help="a measured one-third-octave spectrum of the handle for the stroke instead, columns "
        "frequency_hz, acceleration_rms_m_s2 (band r.m.s.), a row for every band 6-31; " + INPUT_FILE,
    )
    parser.add_argument(
        "--min-damping-ratio",
        type=real(*zeta, high_open=True),
        metavar="ZETA",
        help=f"the least damping ratio the absorber's damper can reach (an elastomer or a fluid "
        f"damper): the optimizer's lower bound, and the check of --damping-ratio, "
        f"{zeta[0]:g} to below {zeta[1]:g} (default: {MIN_DAMPING_RATIO:g})",
    )


def _optimize_arguments(parser: argparse.ArgumentParser) -> None:
    """``--optimize`` and its range, mass bound and NSGA-II budget."""
    d = DEFAULTS
    mass = ABSORBER_LIMITS["mass_ratio"]
    parser.add_argument(
        "--optimize",
        action="store_true",
        help="optimize the absorber alone and with the glove, NSGA-II (default: evaluate one)",
    )
    add_range_option(parser, shown="all", when="with --optimize: ")
    parser.add_argument(
        "--max-mass-ratio",
        type=real(mass[0], mass[1], low_open=True),
        metavar="MU",
        help=f"with --optimize: bound on m_a/m_H, above {mass[0]:g} and up to {mass[1]:g} "
        f"(default: {d['max_mass_ratio']:g})",
    )
    add_nsga2_options(
        parser,
        d,
        when="with --optimize: ",
        seed="random seed: of NSGA-II with --optimize, of the basin check's random starts with a nonlinear "
        "variant",
    )
