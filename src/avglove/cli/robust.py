"""``avglove robust evaluate|optimize``: glove design across hand-arm variability, optionally on Dask."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ..limits import HAND_ARM_NAMES
from ..optimize.settings import LIMITS
from ..parallel.scheduler import check_scheduler
from ._common import INPUT_FILE, Command, integer, or_default, real, refuse_with, table
from ._options import (
    add_hand_option,
    add_nsga2_options,
    add_output_options,
    add_parameter_options,
    add_range_option,
    add_report_options,
    hand_and_parameters,
    output_folder,
    stop_settings,
    with_hand,
)
from ._population import population

__all__ = ["EVALUATE", "OPTIMIZE"]

DEFAULTS = {
    "subjects": 1000,
    "cv": 0.2,
    "correlation": 0.0,
    "seed": 1,
    "workers": 2,
    "pop": 60,
    "generations": 100,
    "range_name": "all",
}
MAX_SUBJECTS = 1_000_000
MAX_WORKERS = 64

_LEAST_CORRELATION = -1.0 / (len(HAND_ARM_NAMES) - 1)
FINISHED = {
    "evaluate": ("population.json",),
    "optimize": ("*/summary.json", "*/checkpoint*", "*/nominal/*", "*/nominal_front.npz"),
}


def _add_common(parser: argparse.ArgumentParser, mode: str) -> None:
    d = DEFAULTS
    parser.add_argument(
        "--subjects",
        type=integer(1, MAX_SUBJECTS),
        help=f"number of subjects drawn, 1 to {MAX_SUBJECTS:,} (default: {d['subjects']})",
    )
    parser.add_argument(
        "--cv",
        type=real(0, 1),
        help=f"coefficient of variation of each drawn hand-arm parameter, 0 to 1 (default: {d['cv']:g})",
    )
    parser.add_argument(
        "--correlation",
        type=real(_LEAST_CORRELATION, 1, low_open=True, high_open=True),
        help=f"correlation between the drawn log-parameters, above {_LEAST_CORRELATION:.4g} "
        f"and below 1 (default: {d['correlation']:g})",
    )
    parser.add_argument(
        "--samples",
        metavar="CSV",
        help="subjects from a CSV of hand-arm parameters instead of drawing them, "
        + INPUT_FILE
        + " (default: draw)",
    )
    seed_help = "random seed of the subjects drawn" + (" and of NSGA-II" if mode == "optimize" else "")
    parser.add_argument("--seed", type=integer(*LIMITS["seed"]), help=f"{seed_help} (default: {d['seed']})")
    where = parser.add_mutually_exclusive_group()
    default_place = (
        "none: it runs in this process unless --workers is given"
        if mode == "evaluate"
        else f"a LocalCluster of {d['workers']} workers"
    )
    where.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help=f"an existing Dask scheduler, tcp://HOST:PORT (default: {default_place})",
    )
    where.add_argument(
        "--in-process",
        action="store_true",
        help="no Dask: evaluate in this process"
        + (" (the default)" if mode == "evaluate" else " (default: off)"),
    )
    parser.add_argument(
        "--workers",
        type=integer(1, MAX_WORKERS),
        help=f"LocalCluster workers, 1 to {MAX_WORKERS} (default: "
        + ("none: in this process" if mode == "evaluate" else str(d["workers"]))
        + ")",
    )


def add_evaluate_arguments(parser: argparse.ArgumentParser) -> None:
    _add_common(parser, "evaluate")
    add_output_options(parser, required=False, what="population.json and population.csv")
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def add_optimize_arguments(parser: argparse.ArgumentParser) -> None:
    d = DEFAULTS
    _add_common(parser, "optimize")
    add_range_option(parser, shown="all")
    parser.add_argument(
        "--statistic",
        default="mean",
        help="statistic over the subjects (or the --hands): mean or a percentile p0 ... p100, e.g. p95; p100 is "
        "the worst (default: mean)",
    )
    from ..limits import HANDS

    parser.add_argument(
        "--hands",
        metavar="HAND,HAND,...",
        help=f"design against these hands at once instead of drawn subjects: presets ({', '.join(HANDS)}) or "
        "hand files, comma-separated; evaluated in this process (default: none, the subjects)",
    )
    add_nsga2_options(parser, d, seed="")
    add_output_options(
        parser, required=True, what="<range>/robust_pareto.csv, nominal_pareto.csv, summary.json", resume=True
    )
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def _value(args: argparse.Namespace, name: str) -> Any:
    return or_default(args, name, DEFAULTS)


def _client(args: argparse.Namespace) -> tuple[Any, Any]:
    """A client for --scheduler, a LocalCluster (--workers; optimize's default), or none: --in-process and
    evaluate's default (one evaluation of the subjects: starting workers takes longer than the work)."""
    if (
        args.in_process
        or getattr(args, "hands", None) is not None
        or (args.mode == "evaluate" and args.scheduler is None and args.workers is None)
    ):
        return None, None
    from dask.distributed import Client

    from ..parallel.cluster import local_cluster

    if args.scheduler is not None:
        from ..parallel.scheduler import connect_scheduler

        return connect_scheduler(args.scheduler), None
    cluster = local_cluster(_value(args, "workers"))
    return Client(cluster), cluster


def _where(runner: Any, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    """Where the work ran, for the summary (JSON) and in plain words."""
    if runner is None:
        why = (
            "--in-process"
            if args.in_process
            else "--hands: a few hands, no cluster"
            if getattr(args, "hands", None) is not None
            else "the default of robust evaluate; --workers N runs it on Dask"
        )
        return {"in_process": True}, f"ran in this process ({why})"
    data = runner.summary()
    spread = ", ".join(str(n) for n in data["tasks_per_worker"].values()) or "none"
    calls = data["calls_on_cluster"] + data["calls_in_process"]
    text = (
        f"ran on Dask, {data['workers']} worker(s): {data['calls_on_cluster']} of {calls} evaluation(s) "
        f"there (tasks per worker: {spread})"
    )
    if data["calls_in_process"]:
        text += f", {data['calls_in_process']} here (too small to pay for sending them)"
    return {"in_process": False, **data}, text


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    if args.scheduler is not None or args.in_process:
        refuse_with(args, ("workers",), "with --scheduler or --in-process (no LocalCluster is started)")
    if args.scheduler is not None:
        check_scheduler(args.scheduler)
    hand, params = hand_and_parameters(args)
    if args.mode == "optimize":
        import numpy as np

        from ..optimize.settings import OptimizationSettings
        from ..studies.robust import statistic

        try:
            statistic(np.zeros((1, 2)), args.statistic)
        except AvgloveError:
            raise AvgloveError(
                f"--statistic {args.statistic!r} is not allowed: mean or p0 ... p100 (e.g. p95)"
            ) from None
        from ..core.parameters import GEL_GLOVE

        fixed = [n for n in params if n not in HAND_ARM_NAMES and params[n] != GEL_GLOVE[n]]
        if fixed:
            raise AvgloveError(
                f"--set/--config {fixed[0]} does not apply to robust optimize: it designs the "
                "glove; only hand-arm parameters (the subjects' medians) may be set"
            )
        settings = OptimizationSettings(
            pop_size=_value(args, "pop"),
            n_generations=_value(args, "generations"),
            seed=_value(args, "seed"),
            **stop_settings(args),
        )
    subjects = population(args, params, _value, hand)
    out = output_folder(args)
    client, cluster = _client(args)
    runner = None
    try:
        if client is not None:
            from ..parallel.cluster import DaskRunner

            runner = DaskRunner(client)
        if args.mode == "evaluate":
            return with_hand(hand, *_evaluate(args, params, subjects, out, runner))
        return with_hand(hand, *_optimize(args, subjects, settings, out, runner))
    finally:
        if runner is not None:
            runner.close()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _evaluate(
    args: argparse.Namespace, params: Any, subjects: Any, out: Any, client: Any
) -> tuple[dict[str, Any], str]:
    import json

    import numpy as np

    from ..files import atomic_write_text
    from ..metrics.weighting import RANGES
    from ..results import write_csv
    from ..studies.robust import evaluate_population
    from ..thesis import thesis_values

    names = thesis_values()["optimization"]["variables"]
    X = np.array([[params[n] for n in names]])
    result = evaluate_population(X, names, subjects, base=params, client=client)
    data = result.summary(0)
    rows = [[r, o, *data[r][o].values()] for r in RANGES for o in ("T_pw", "T_fw")]
    text = table(["range", "objective", "mean", "P5", "P50", "P95"], rows)
    text += f"\nscreening estimate passes for {data['screening_pass_share']:.1%} of {subjects.n} subjects"
    data["cluster"], where = _where(client, args)
    text += f"\n{where}"
    if out is not None:
        atomic_write_text(out / "population.json", json.dumps(data, indent=2, allow_nan=False) + "\n")
        write_csv(
            {
                "subject": np.arange(subjects.n),
                **{f"{r}_{o}": result.F[r][0, :, j] for r in RANGES for j, o in enumerate(("T_pw", "T_fw"))},
            },
            out / "population.csv",
        )
    return data, text


def _optimize(
    args: argparse.Namespace, subjects: Any, settings: Any, out: Any, client: Any
) -> tuple[dict[str, Any], str]:
    import json

    from .._version import __version__
    from ..files import atomic_write_text, remove_partial_writes
    from ..metrics.weighting import RANGES
    from ..optimize.runs import completed_summary
    from ..progress import Progress
    from ..results import write_csv
    from ..studies.hands import HandSet
    from ..studies.robust import robust_comparison

    range_name = _value(args, "range_name")
    names = list(RANGES) if range_name == "all" else [range_name]
    data = {}
    lines = []
    for name in names:
        folder = out / name
        fingerprint = {
            "range": name,
            "statistic": args.statistic,
            "settings": settings.as_dict(),
            "subjects_sha256": subjects.sha256,
            "avglove_version": __version__,
        }
        hands = subjects.names if isinstance(subjects, HandSet) else None
        if hands is not None:  # a population of hands: named apart, so no run of subjects is taken for it
            fingerprint = {**fingerprint, "hands": list(hands)}
        if args.resume:
            remove_partial_writes(folder)
            done = completed_summary(folder, fingerprint, ("robust_pareto.csv", "nominal_pareto.csv"))
            if done is not None:
                data[name] = done
                lines.append(f"{name}: done before (summary.json kept)")
                continue
        if client is not None:
            client.reset_counts()
        bar = Progress(
            settings.n_generations, f"{name:>8s}", "generations", enabled=False if args.quiet else None
        )
        try:
            comparison = robust_comparison(
                name,
                subjects,
                settings,
                statistic_name=args.statistic,
                client=client,
                checkpoint_dir=folder,
                resume=args.resume,
                on_generation=lambda g, n, bar=bar: bar.update(g),
            )
        finally:
            bar.close()
        robust = comparison["robust"]
        write_csv(robust.columns(), folder / "robust_pareto.csv")
        write_csv(comparison["nominal"].columns(), folder / "nominal_pareto.csv")
        cluster_summary, where = _where(client, args)
        summary = {
            "range": name,
            "statistic": args.statistic,
            "subjects": subjects.n,
            "cv": None if args.samples or hands is not None else _value(args, "cv"),
            "samples": args.samples,
            "seed": _value(args, "seed"),
            "settings": settings.as_dict(),
            "comparison": comparison["rows"],
            "dominance": comparison["dominance"],
            "robust_hypervolume": robust.hypervolume,
            "reference_point": list(robust.reference_point),
            "fingerprint": fingerprint,
            "cluster": cluster_summary,
        }
        if hands is not None:
            summary["hands"] = subjects.as_data()
        atomic_write_text(folder / "summary.json", json.dumps(summary, indent=2, allow_nan=False) + "\n")
        data[name] = summary
        lines.append(
            table(
                [
                    "range",
                    "design",
                    f"{args.statistic} T_pw",
                    f"{args.statistic} T_fw",
                    "nominal T_pw",
                    "nominal T_fw",
                ],
                [[name, *(v for k, v in r.items() if k != "on_each_hand")] for r in comparison["rows"]],
            )
        )
        lines.append(f"{name}: {where}")
    return data, "\n".join(lines)


EVALUATE = Command(
    "evaluate",
    "distribution of T_pw, T_fw of one glove over a population of subjects",
    "Hand-arm parameters drawn lognormal (median nominal, --cv) or read from --samples; the glove of "
    "--set/--config evaluated for every subject, on a Dask LocalCluster by default.",
    add_evaluate_arguments,
    run,
    FINISHED["evaluate"],
)
"""The ``avglove robust evaluate`` command: its options and what it runs."""

OPTIMIZE = Command(
    "optimize",
    "robust against nominal optimum, NSGA-II",
    "NSGA-II on a statistic of (T_pw, T_fw) over the population, beside the nominal optimum evaluated on "
    "the same population; designs evaluated in chunks, on a Dask LocalCluster by default.",
    add_optimize_arguments,
    run,
    FINISHED["optimize"],
)
"""The ``avglove robust optimize`` command: its options and what it runs."""
