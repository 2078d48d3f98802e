"""``avglove sensitivity``: Sobol indices of T_pw and T_fw over the design space (SALib)."""

from __future__ import annotations

import argparse
from typing import Any

from ..limits import DEFAULT_SAMPLES, DEFAULT_TOLERANCE, MAX_SAMPLES
from ._common import Command, folder_name, integer, or_default, real, refuse_with, table
from ._options import (
    add_hand_option,
    add_output_options,
    add_parameter_options,
    add_range_option,
    add_report_options,
    hand_and_parameters,
    output_folder,
    with_hand,
)

__all__ = ["COMMAND"]

FINISHED = ("sensitivity.json",)
COLUMNS = ("range", "objective", "variable", "S1", "S1_conf", "ST", "ST_conf")
"""The columns of the table and of sensitivity.csv."""
DEFAULTS = {
    "range_name": "all",
    "samples": DEFAULT_SAMPLES,
    "seed": 1,
    "tolerance": DEFAULT_TOLERANCE,
    "max_samples": MAX_SAMPLES,
    "cv": 0.2,
}
_LIMIT = 2**20


def _power_of_two(text: str) -> int:
    value = integer(2, _LIMIT)(text)
    if value & (value - 1):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: a power of 2 from 2 to {_LIMIT}")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_range_option(parser, shown="all")
    parser.add_argument(
        "--variables",
        nargs="+",
        metavar="NAME",
        help="the glove variables sampled, among m_g3 k_4 k_5 k_6 k_7 c_4 c_5 c_6 c_7 (default: all "
        "nine); the others keep their --set/--config value",
    )
    parser.add_argument(
        "--include-hand",
        action="store_true",
        help="also sample the hand-arm parameters, lognormal (median the nominal value, --cv), and "
        "split the variance between the glove and the subject (default: off)",
    )
    parser.add_argument(
        "--cv",
        type=real(0, 1, low_open=True),
        help=f"coefficient of variation of the hand-arm parameters with --include-hand "
        f"(default: {DEFAULTS['cv']:g})",
    )
    parser.add_argument(
        "--samples",
        type=_power_of_two,
        metavar="N",
        help=f"first base sample N, a power of 2; the model runs N (k + 2) times a round "
        f"(default: {DEFAULT_SAMPLES})",
    )
    parser.add_argument(
        "--tolerance",
        type=real(0, 1, low_open=True),
        help=f"N is doubled until every ST_conf is below this (default: {DEFAULT_TOLERANCE:g})",
    )
    parser.add_argument(
        "--max-samples",
        dest="max_samples",
        type=_power_of_two,
        metavar="N",
        help=f"the largest base sample N (default: {MAX_SAMPLES})",
    )
    parser.add_argument(
        "--seed",
        type=integer(0, 2**63 - 1),
        help=f"random seed of the sampling and the bootstrap (default: {DEFAULTS['seed']})",
    )
    add_output_options(
        parser, required=False, what="sensitivity.json, sensitivity.csv and figures", resume=True
    )
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def _value(args: argparse.Namespace, name: str) -> Any:
    return or_default(args, name, DEFAULTS)


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import json

    import numpy as np

    from ..errors import AvgloveError
    from ..files import atomic_write_text
    from ..metrics.weighting import RANGES
    from ..plotting import plot_sobol, plot_sobol_heatmap, save_figure
    from ..progress import Progress
    from ..results import write_csv
    from ..studies.sensitivity import SobolCheckpoint, SobolResult, design_variables, glove_sensitivity

    if not args.include_hand:
        refuse_with(args, ("cv",), "without --include-hand (no hand-arm parameter is sampled)")
    samples, most = _value(args, "samples"), _value(args, "max_samples")
    if samples > most:
        raise AvgloveError(f"--samples {samples} is not allowed: at most --max-samples ({most})")
    sampled = [v.name for v in design_variables(args.variables)]
    hand, params = hand_and_parameters(args)
    from ..core.parameters import GEL_GLOVE

    fixed = [n for n in sampled if params[n] != GEL_GLOVE[n]]
    if fixed:
        raise AvgloveError(
            f"--set/--config {fixed[0]} does not apply: {fixed[0]} is sampled (leave it out of "
            "--variables to fix it)"
        )
    if args.resume and args.out is None:
        raise AvgloveError("--resume needs --out: the folder of the interrupted run")
    out = output_folder(args)
    range_name = _value(args, "range_name")
    names = list(RANGES) if range_name == "all" else [range_name]
    rng = np.random.default_rng(_value(args, "seed"))
    fingerprint = {
        "ranges": names,
        "variables": sampled,
        "include_hand": bool(args.include_hand),
        "cv": _value(args, "cv"),
        "samples": samples,
        "max_samples": most,
        "tolerance": _value(args, "tolerance"),
        "seed": _value(args, "seed"),
        "parameters": params.as_dict(),
    }
    if not hand.is_thesis:  # the thesis's hand adds nothing: its runs resume as they always did
        fingerprint["hand"] = {**hand.describe(), "values": hand.parameter_values(params)}
    saved = SobolCheckpoint(out, fingerprint, resume=args.resume)
    results = {}
    rounds = int(np.log2(most // samples)) + 1
    for name in names:
        if (
            name in saved.done
        ):  # finished before the interruption: the same numbers, and the generator after it
            results[name] = SobolResult.from_state(saved.done[name]["result"])
            rng.bit_generator.state = saved.done[name]["rng"]
            continue
        bar = Progress(rounds, f"{name:>8s}", "rounds", enabled=False if args.quiet else None)
        try:
            results[name] = glove_sensitivity(
                name,
                rng=rng,
                variables=args.variables,
                include_hand=args.include_hand,
                cv=_value(args, "cv"),
                base=params,
                samples=samples,
                tolerance=_value(args, "tolerance"),
                max_samples=most,
                on_round=lambda n, worst, bar=bar: bar.update(
                    int(np.log2(n // samples)) + 1, f"N {n}, largest ST_conf {worst:.3f}"
                ),
                state=saved.state_of(name),
                on_state=lambda state, name=name: saved.save_round(name, state),
                hand=hand,
            )
        finally:
            bar.close()
        saved.save_range(name, results[name].to_state(), rng.bit_generator.state)
    data: dict[str, Any] = {name: r.to_dict() for name, r in results.items()}
    data["settings"] = {
        "variables": sampled,
        "include_hand": bool(args.include_hand),
        "cv": _value(args, "cv") if args.include_hand else None,
        "first_samples": samples,
        "max_samples": most,
        "tolerance": _value(args, "tolerance"),
        "seed": _value(args, "seed"),
        "distributions": "m_g3 uniform, stiffness and damping log-uniform within the Sec. 5.2 "
        "bounds; hand-arm parameters lognormal (median nominal, cv)",
        "method": "SALib Sobol sequence (Saltelli), sobol.analyze, 95% bootstrap intervals",
    }
    rows = _rows(results)
    text = _readable_table(results)
    text += "\n" + "\n".join(
        f"{name}: N = {r.samples}, "
        + ("converged" if r.converged else f"not converged (largest ST_conf {r.history[-1][1]:.3f})")
        for name, r in results.items()
    )
    if args.include_hand:
        text += "\n" + "\n".join(
            f"{name} {output}: glove S1 {g['S1']['glove']:.3f} ST {g['ST']['glove']:.3f}; hand S1 {g['S1']['hand']:.3f}"
            f" ST {g['ST']['hand']:.3f}"
            for name, r in results.items()
            for output, g in r.groups.items()
        )
    data, text = with_hand(hand, data, text)
    if out is not None:
        write_csv(
            {c: np.array([row[i] for row in rows]) for i, c in enumerate(COLUMNS)}, out / "sensitivity.csv"
        )
        save_figure(
            plot_sobol(results, "Sobol indices of T_pw and T_fw (95% intervals)"), out / "sensitivity.png"
        )
        save_figure(plot_sobol_heatmap(results), out / "sensitivity_heatmap.png")
        atomic_write_text(out / "sensitivity.json", json.dumps(data, indent=2, allow_nan=False) + "\n")
        saved.finish()
        text += f"\nwritten to {folder_name(out)}"
    return data, text


def _readable_table(results: dict[str, Any]) -> str:
    """The indices for a person: a row per range and variable (largest total effect first), each index with
    its 95% half-width to two decimals; a negative first-order estimate is sampling noise around 0 and shows
    as such. ``sensitivity.csv`` and ``--json`` keep every digit."""

    def shown(value: float, conf: float) -> str:
        return (
            f"{max(value, 0.0):.2f} +- {conf:.2f}"
            if value > -max(conf, 0.005)
            else f"{value:.2f} +- {conf:.2f}"
        )

    header = ["range", "variable"] + [f"{o} {k}" for o in ("T_pw", "T_fw") for k in ("S1", "ST")]
    rows = []
    for name, r in results.items():
        order = sorted(range(len(r.names)), key=lambda j: -max(r.indices[o]["ST"][j] for o in r.indices))
        for j in order:
            rows.append(
                [name, r.names[j]]
                + [
                    shown(r.indices[o][k][j], r.indices[o][f"{k}_conf"][j])
                    for o in ("T_pw", "T_fw")
                    for k in ("S1", "ST")
                ]
            )
    return table(header, rows)


def _rows(results: dict[str, Any]) -> list[list[Any]]:
    """One row of :data:`COLUMNS` per range, objective and variable."""
    return [
        [name, output, variable, values["S1"][j], values["S1_conf"][j], values["ST"][j], values["ST_conf"][j]]
        for name, r in results.items()
        for output, values in r.indices.items()
        for j, variable in enumerate(r.names)
    ]


COMMAND = Command(
    "sensitivity",
    "global sensitivity (Sobol indices) of T_pw and T_fw over the design space, with SALib",
    "First-order and total Sobol indices (S1, ST, 95% bootstrap intervals, the largest second-order pairs) of T_pw "
    "and T_fw per range, over the design space of Sec. 5.2 (m_g3 uniform, stiffness and damping log-uniform), "
    "optionally with the hand-arm variability of the robust study; N doubled until every ST_conf is below "
    "--tolerance.",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove sensitivity`` command: its options and what it runs."""
