"""``avglove optimize``: NSGA-II glove optimization over the thesis's named ranges (:data:`~avglove.limits.RANGES`)."""

from __future__ import annotations

import argparse
import dataclasses
from typing import Any

from ..errors import AvgloveError
from ..limits import OBJECTIVE_SETS
from ..optimize.settings import LIMITS, STOP_TOLERANCE_LIMITS, OptimizationSettings
from ._common import INPUT_FILE, Command, choice, folder_name, integer, table
from ._options import (
    add_hand_option,
    add_nsga2_options,
    add_output_options,
    add_range_option,
    add_report_options,
    output_folder,
    ranges_in_words,
    with_hand,
)

__all__ = ["COMMAND"]

FINISHED = ("*/summary.json", "*/checkpoint.*")

_DEFAULTS = OptimizationSettings()


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_range_option(parser, default="all", also="a range of --config")
    add_nsga2_options(
        parser,
        {"pop": _DEFAULTS.pop_size, "generations": _DEFAULTS.n_generations, "seed": _DEFAULTS.seed},
        from_config=True,
    )
    parser.add_argument(
        "--checkpoint-every",
        type=integer(*LIMITS["checkpoint_every"]),
        dest="checkpoint_every",
        help=f"generations between checkpoints (default: {_DEFAULTS.checkpoint_every})",
    )
    parser.add_argument(
        "--objectives",
        type=choice(*OBJECTIVE_SETS),
        metavar="OBJECTIVES",
        help="weighted: (T_pw, T_fw); vpa: the VPA-based palm and finger transmissibility, "
        "gloved over ungloved absorbed power, flat band spectrum (default: weighted)",
    )
    parser.add_argument(
        "--config",
        metavar="FILE",
        help="TOML: pop, generations, seed, checkpoint_every, stop_tolerance, stop_window, [parameters], "
        "[variables], "
        "[ranges], [reference_points]; " + INPUT_FILE + " (default: none)",
    )
    parser.add_argument(
        "--set",
        dest="assignments",
        nargs="+",
        action="extend",
        default=[],
        metavar="NAME=VALUE",
        help="change fixed parameters of the gel glove, after the --config file's "
        "[parameters], SI units (default: none)",
    )
    add_hand_option(parser)
    add_output_options(
        parser, required=True, what="<range>/pareto.csv, summary.json and figures", resume=True
    )
    add_report_options(parser)


_FIELDS = {
    "pop": "pop_size",
    "generations": "n_generations",
    "seed": "seed",
    "checkpoint_every": "checkpoint_every",
    "stop_window": "stop_window",
    "stop_tolerance": "stop_tolerance",
}
"""The configuration file's keys and the :class:`OptimizationSettings` fields they set."""


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..config import as_typed, hand_change, parse_assignments, read_optimize_config
    from ..core.hands import get_hand
    from ..core.parameters import GEL_GLOVE
    from ..optimize.runs import plan_ranges, run_range
    from ..optimize.space import DesignSpace
    from ..progress import Progress

    config = read_optimize_config(args.config) if args.config else None
    chosen = dict(config.settings) if config else {}
    for key, value in chosen.items():  # the file's own key in the message, not the setting's field
        if key == "stop_tolerance":
            least, most = STOP_TOLERANCE_LIMITS
            if not least <= value <= most:
                raise AvgloveError(
                    f"--config {args.config!r}: {key} = {value} is not allowed: a number from {least:g} to "
                    f"{most:g}"
                )
            continue
        least, most = LIMITS[_FIELDS[key]]
        if not least <= value <= most:
            raise AvgloveError(
                f"--config {args.config!r}: {key} = {value} is not allowed: a whole number from {least} to {most}"
            )
    for key in _FIELDS:  # the options, named as the file's keys, over the file
        if getattr(args, key) is not None:
            chosen[key] = getattr(args, key)
    settings = dataclasses.replace(_DEFAULTS, **{_FIELDS[key]: value for key, value in chosen.items()})
    fixed = {**(config.parameters if config else {}), **parse_assignments(args.assignments)}
    typed = as_typed(args.assignments)
    hand, base = get_hand(args.hand), GEL_GLOVE
    for name, value in fixed.items():
        try:
            hand, base = hand_change(hand, base, name, value)
        except AvgloveError as error:
            raise AvgloveError(f"{typed.get(name, f'--config {args.config!r}')}: {error}") from None
    space = DesignSpace.from_bounds(config.variables) if config and config.variables is not None else None
    jobs = plan_ranges(
        args.range_name,
        settings,
        space=space,
        base=base,
        extra_ranges=config.ranges if config else None,
        reference_points=config.reference_points if config else None,
        objectives=args.objectives or "weighted",
        hand=hand,
    )
    optimized = {n for job in jobs for n in job.problem.space.names}
    for name in fixed:
        if name in optimized:
            where = f"--set {name}" if name in typed else f"--config {args.config!r}: {name}"
            raise AvgloveError(
                f"{where} does not apply: {name} is optimized (fix it by leaving it out of the config's "
                "[variables])"
            )
    objectives = jobs[0].problem.objectives
    out = output_folder(args)
    rows = []
    data: dict[str, Any] = {"out": str(out), "settings": settings.as_dict(), "ranges": {}}
    for job in jobs:
        bar = Progress(
            settings.n_generations, f"{job.name:>8s}", "generations", enabled=False if args.quiet else None
        )
        try:
            summary, skipped = run_range(
                job, out, resume=args.resume, on_generation=lambda g, n, bar=bar: bar.update(g)
            )
        finally:
            bar.close()
        sets = summary["sets"]
        folder = out / job.name
        data["ranges"][job.name] = {
            "folder": str(folder),
            "skipped": skipped,
            "files": sorted(p.name for p in folder.iterdir() if not p.name.startswith(".")),
            "n_front": summary["n_front"],
            "hypervolume": summary["hypervolume"],
            "reference_point": summary["reference_point"],
            "wall_time_s": summary["wall_time_s"],
            "stopped": summary.get("stopped"),
            "objectives": list(objectives),
            "sets": {
                k: {o: v[o] for o in dict.fromkeys((*objectives, "T_pw", "T_fw"))} for k, v in sets.items()
            },
        }
        rows.append(
            [
                job.name,
                "done before" if skipped else f"{summary['wall_time_s']:.1f} s",
                _stopped(summary.get("stopped")),
                summary["n_front"],
                f"{summary['hypervolume']:.6g}",
                *(
                    f"{sets[k][objectives[0]]:.4f}/{sets[k][objectives[1]]:.4f}"
                    for k in ("set1", "set2", "set3")
                ),
            ]
        )
    header = [
        "range",
        "time",
        "generations",
        "front",
        "hypervolume",
        f"Set 1 {'/'.join(objectives)}",
        "Set 2",
        "Set 3",
    ]
    return with_hand(hand, data, table(header, rows) + f"\nwritten to {folder_name(out)}<range>/")


def _stopped(stopped: dict[str, Any] | None) -> str:
    """The generations a run took and why it stopped there, as the table says it."""
    if not stopped or stopped.get("generation") is None:
        return "-"
    return f"{stopped['generation']} ({'converged' if stopped['reason'] == 'converged' else 'limit'})"


COMMAND = Command(
    "optimize",
    f"NSGA-II optimization of the glove over the {ranges_in_words(last='and')} ranges",
    "Minimise (T_pw, T_fw) with pymoo's NSGA-II over the nine glove variables of Sec. 5.2 "
    "(or those of --config), and write DIR/<range>/pareto.csv, summary.json and figures.",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove optimize`` command: its options and what it runs."""
