"""``avglove absorber``: a vibration absorber on the steering wheel, evaluated or optimized."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ..limits import (
    ABSORBER_LIMITS,
    EU_ACTION_VALUE_M_S2,
    MAX_HARMONIC,
    MIN_DAMPING_RATIO,
    RANDOM_STARTS,
    VARIANTS,
)
from ._common import (
    INPUT_FILE,
    Command,
    add_nsga2_options,
    add_output_options,
    add_parameter_options,
    add_range_option,
    add_report_options,
    choice,
    integer,
    inward,
    or_default,
    output_folder,
    parameters,
    real,
    refuse_with,
    stop_settings,
    table,
)

__all__ = ["COMMAND"]

FINISHED = ("absorber_transmissibility.csv", "absorber_joint_front_*.csv")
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

_EVALUATE_ONLY = (
    "mass_ratio",
    "tuning_hz",
    "damping_ratio",
    "inertance_ratio",
    "k_nl",
    "levels",
    "f_range",
    "at",
    "harmonics",
    "starts",
    "handle_accel",
    "handle_spectrum",
)
_NONLINEAR_ONLY = ("k_nl", "levels", "f_range", "harmonics", "starts", "seed")

_OPTIMIZE_ONLY = ("range_name", "max_mass_ratio", "pop", "generations", "stop_tolerance", "stop_window")
"""(``--seed`` seeds NSGA-II with ``--optimize`` and the basin check's random starts of a nonlinear variant.)"""
"""(``--min-damping-ratio`` applies in both modes: the optimizer's bound, or the check of ``--damping-ratio``.)"""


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


def _value(args: argparse.Namespace, name: str) -> Any:
    return or_default(args, name, DEFAULTS)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    if args.optimize:
        refuse_with(args, _EVALUATE_ONLY, "with --optimize (the design is optimized, attached to the handle)")
        if args.variant.startswith("nl"):
            raise AvgloveError(
                f"--variant {args.variant} does not apply with --optimize: "
                "the optimized absorber is linear (tva or tva-inerter)"
            )
        out = output_folder(args)
        return _optimize(args, out)
    refuse_with(args, _OPTIMIZE_ONLY, "without --optimize")
    if "inerter" not in args.variant:
        refuse_with(args, ("inertance_ratio",), f"to --variant {args.variant} (it has no inerter)")
    if not args.variant.startswith("nl"):
        refuse_with(
            args,
            _NONLINEAR_ONLY,
            f"to --variant {args.variant} (it is linear: no cubic spring, no harmonic balance)",
        )
    if args.handle_spectrum is not None:
        refuse_with(args, ("handle_accel",), "with --handle-spectrum (the spectrum states the acceleration)")
    lo, hi = _value(args, "f_range")
    if not lo < hi:
        raise AvgloveError(f"--f-range {lo:g} {hi:g} is not allowed: need LO < HI")
    params = parameters(args)
    out = output_folder(args)
    return _evaluate(args, params, out)


def _optimize(args: argparse.Namespace, out: Any) -> tuple[dict[str, Any], str]:
    from ..metrics.weighting import RANGES
    from ..optimize.settings import OptimizationSettings
    from ..results import write_csv
    from ..studies.absorber.evaluation import optimized_absorbers

    if args.assignments or args.config:
        option = "--set" if args.assignments else "--config"
        raise AvgloveError(
            f"{option} does not apply with --optimize: it designs for the gel glove of Table 4.1"
        )
    settings = OptimizationSettings(
        pop_size=_value(args, "pop"),
        n_generations=_value(args, "generations"),
        seed=_value(args, "seed"),
        **stop_settings(args),
    )
    range_name = _value(args, "range_name")
    done = optimized_absorbers(
        list(RANGES) if range_name == "all" else [range_name],
        settings,
        inerter="inerter" in args.variant,
        max_mass_ratio=_value(args, "max_mass_ratio"),
        min_damping_ratio=_value(args, "min_damping_ratio"),
    )
    data = {name: entry for name, (_, entry) in done.items()}
    rows = [[name, *r] for name, (benefit, _) in done.items() for r in benefit.rows()]
    if out is not None:
        for name, (benefit, _) in done.items():
            write_csv(benefit.joint.columns(), out / f"absorber_joint_front_{name}.csv")
    header = ["range", "design", "least T_pw", "least T_fw", "Set 2 T_pw", "Set 2 T_fw", "hypervolume"]
    gains = "\n".join(
        f"{n}: the absorber lowers the least T_pw by {d['gain_beyond_optimized_glove']['T_pw']:.1%} "
        f"and the least T_fw by {d['gain_beyond_optimized_glove']['T_fw']:.1%} beyond the "
        f"optimized glove, {d['rigid_mass_baseline']['gain_of_the_absorber_beyond_it']['T_pw']:.1%} and "
        f"{d['rigid_mass_baseline']['gain_of_the_absorber_beyond_it']['T_fw']:.1%} beyond the glove "
        f"optimized with its mass ({d['rigid_mass_baseline']['mass_kg']:.4g} kg) rigid on the handle"
        for n, d in data.items()
    )
    return data, table(header, rows) + "\n" + gains


def _evaluate(args: argparse.Namespace, params: Any, out: Any) -> tuple[dict[str, Any], str]:
    from ..studies.absorber import evaluation

    nonlinear = args.variant.startswith("nl")
    design = evaluation.absorber_design(
        params,
        args.variant,
        mass_ratio=_value(args, "mass_ratio"),
        tuning_hz=_value(args, "tuning_hz"),
        damping_ratio=_value(args, "damping_ratio"),
        inertance_ratio=_value(args, "inertance_ratio") if "inerter" in args.variant else 0.0,
        k_nl=_value(args, "k_nl") if nonlinear else 0.0,
        at=_value(args, "at"),
    )
    ranges, rigid = evaluation.linear_ranges(params, design)
    data: dict[str, Any] = {
        "absorber": design.absorber.as_dict(),
        "variant": args.variant,
        "at": design.at,
        "ranges_model": "linear (k_nl = 0)" if nonlinear else "linear",
        "ranges": ranges,
        "rigid_mass_baseline": rigid,
    }
    data["verdict"] = _verdict(evaluation.verdict(ranges, rigid), ranges, nonlinear)
    text = data["verdict"] + "\n" + _ranges_table(data, design)
    text += _designer(args, data, design)
    responses = None
    if nonlinear:
        responses, balanced = _balanced(args, data, design)
        text += balanced
    if out is not None:
        evaluation.write_curves(out, params, design, responses)
    return data, text


def _verdict(found: dict[str, Any], ranges: dict[str, Any], nonlinear: bool) -> str:
    """First, in words: where the absorber lowers both T_pw and T_fw, and where its mass alone does better."""
    worse = []
    for name, raised in found["raised"].items():
        with_, without = ranges[name]["with"], ranges[name]["without"]
        worse.append(f"{name} ({', '.join(f'{o} {with_[o]:.6g} against {without[o]:.6g}' for o in raised)})")
    model = " (linearised, k_nl = 0)" if nonlinear else ""
    if not worse:
        text = f"the absorber lowers T_pw and T_fw in every range{model}"
    else:
        text = f"the absorber does not lower both T_pw and T_fw in {'; '.join(worse)}{model}"
    if found["rigid_better"]:
        text += (
            f"; its mass bolted rigidly on does better in {', '.join(found['rigid_better'])}: tune it "
            "(--tuning-hz, --damping-ratio) or design it (--optimize)"
        )
    return text


def _ranges_table(data: dict[str, Any], design: Any) -> str:
    """T_pw, T_fw per range without, with the absorber's mass rigid, and with the (linear) absorber."""
    rows = []
    for name, entry in data["ranges"].items():
        without, with_ = entry["without"], entry["with"]
        rigid = data["rigid_mass_baseline"]["ranges"][name]["with"]
        rows.append(
            [
                name,
                without["T_pw"],
                rigid["T_pw"],
                with_["T_pw"],
                without["T_fw"],
                rigid["T_fw"],
                with_["T_fw"],
            ]
        )
    text = table(
        [
            "range",
            "T_pw glove",
            "T_pw + rigid mass",
            "T_pw + absorber",
            "T_fw glove",
            "T_fw + rigid mass",
            "T_fw + absorber",
        ],
        rows,
    )
    return text + (
        f"\nrigid mass: the absorber's {design.absorber.m_a:.4g} kg bolted onto the handle"
        if design.at == "handle"
        else "\nrigid mass: a mass bolted onto the moving base changes nothing (the base motion is imposed)"
    )


def _designer(args: argparse.Namespace, data: dict[str, Any], design: Any) -> str:
    """The stroke per range, the static deflection and the damping-ratio check: into ``data``, and as text."""
    from ..studies.absorber.evaluation import designer_checks

    spectrum = None
    if args.handle_spectrum is not None:
        from ..io import read_band_spectrum

        spectrum = read_band_spectrum(args.handle_spectrum, "--handle-spectrum")
    try:
        checks, strokes = designer_checks(
            design,
            damping_ratio=_value(args, "damping_ratio"),
            min_damping_ratio=_value(args, "min_damping_ratio"),
            spectrum=spectrum,
            handle_acceleration_m_s2=_value(args, "handle_accel"),
        )
    except AvgloveError as error:
        if spectrum is None:
            raise
        raise AvgloveError(f"--handle-spectrum {args.handle_spectrum!r}: {error}") from None
    data.update(checks)
    first = next(iter(strokes.values()))
    lines = [
        f"stroke ({first.basis}): largest amplitude "
        + ", ".join(
            f"{n} {s.to_dict()['max_stroke_amplitude_m'] * 1e3:.3g} mm at {s.to_dict()['max_at_hz']:.4g} Hz"
            for n, s in strokes.items()
        ),
        f"static deflection under the absorber's weight: {data['static_deflection_m'] * 1e3:.3g} mm",
    ]
    check = data["damping_ratio"]
    if not check["within"]:
        lines.append(
            f"damping ratio {check['value']:g} is below {check['lower_bound']:g}, the least an elastomer "
            "or a fluid damper reaches (--min-damping-ratio)"
        )
    return "\n" + "\n".join(lines)


def _balanced(args: argparse.Namespace, data: dict[str, Any], design: Any) -> tuple[dict[float, Any], str]:
    """The nonlinear variants: the balanced branches per level and the level-dependent T_pw, T_fw per range."""
    import numpy as np

    from ..metrics.balanced import BRANCH_MARGIN
    from ..studies.absorber.evaluation import LEVEL_DEFINITION, balanced_levels, level_by_level

    levels = _value(args, "levels")
    responses, data["nonlinear"] = balanced_levels(design, _value(args, "f_range"), levels, args.harmonics)
    text = "\nT_pw and T_fw above are of the linearised absorber (k_nl = 0); the balanced ones follow"
    text += "\nharmonic balance:\n" + "\n".join(
        f"  Z0 = {z:g} m: H = {r.harmonics}, {sum(len(b.omega_rad_s) for b in r.branches)} points "
        f"({sum(int(np.sum(~b.stable)) for b in r.branches)} unstable), folds at "
        f"{', '.join(f'{f:.4g}' for f in r.folds_hz) or 'none'} Hz; {r.end_state}"
        for z, r in responses.items()
    )
    by_range = level_by_level(
        design.model,
        design.values,
        levels,
        starts=_value(args, "starts"),
        seed=_value(args, "seed"),
        harmonics=args.harmonics,
    )
    data["level_dependent"] = {"definition": LEVEL_DEFINITION.format(margin=BRANCH_MARGIN), "ranges": {}}
    level_rows = []
    for name, levels_of in by_range.items():
        linear = data["ranges"][name]["with"]
        entry: dict[str, Any] = {"linear": linear, "levels": {}}
        for z, level in levels_of.items():
            entry["levels"][str(z)] = level.to_dict()
            level_rows.append(
                {"range": name, "Z0 (m)": z, "T_pw linear": linear["T_pw"], "T_fw linear": linear["T_fw"]}
                | level.summary()
            )
        data["level_dependent"]["ranges"][name] = entry
    return responses, text + (
        "\nbalanced weighted transmissibility per level (each band centre at base amplitude Z0; best and "
        "worst: every band on its stable response of least and largest value):\n"
        + table(list(level_rows[0]), [list(row.values()) for row in level_rows])
        + "\n"
        + _level_notes(level_rows)
    )


def _level_notes(rows: list[dict[str, Any]]) -> str:
    """What the last columns of the rows mean, for those that have entries."""
    notes = [
        "bands with several: more than one stable response (balanced or found by the time integration); "
        "which one a hand meets depends on the history"
    ]
    if any(row["bands not period-1"] != "-" for row in rows):
        notes.append(
            "bands not period-1: a response found by the time integration that repeats only every k forcing "
            "periods (1/k subharmonic) or not at all; its value is every frequency of the time series at its "
            "own W_h weight"
        )
    if any(row["bands without a stable balanced solution"] != "-" for row in rows):
        notes.append(
            "bands without a stable balanced solution: every odd-harmonic solution there is unstable (the "
            "response breaks symmetry: even harmonics); the band is described by the time series"
        )
    return "\n".join(notes)


COMMAND = Command(
    "absorber",
    "a vibration absorber on the steering wheel (TVA, inerter, nonlinear), or its optimization",
    "Evaluate an absorber on the handle (linear variants by the harmonic solver, nonlinear ones by multi-harmonic "
    "balance with continuation and Floquet stability at several excitation levels, and their level-dependent "
    "T_pw, T_fw), with its stroke, static deflection and damping against what a damper reaches; or with "
    "--optimize design it alone and jointly with the glove (NSGA-II) and report its benefit beyond the optimized "
    "glove and beyond its mass bolted on rigidly.",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove absorber`` command: its options and what it runs."""
