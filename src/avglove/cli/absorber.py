"""``avglove absorber``: a vibration absorber on the steering wheel, evaluated or optimized."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ._absorber_options import DEFAULTS, add_arguments
from ._common import Command, or_default, refuse_with, table
from ._options import output_folder, parameters, stop_settings

__all__ = ["COMMAND"]

FINISHED = ("absorber_transmissibility.csv", "absorber_joint_front_*.csv")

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
