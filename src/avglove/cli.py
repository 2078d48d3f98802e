"""The ``avglove`` command line.

Human-readable tables by default, ``--json`` for scripts. Every user error is
one line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import Any

from . import __version__
from .config import parameters_from
from .errors import AvgloveError
from .metrics.screening import screening_estimate
from .metrics.transmissibility import SITES, transmissibility, weighted_transmissibility
from .metrics.weighting import RANGES

__all__ = ["main", "build_parser"]

EXIT_USAGE = 2


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _common(sub: argparse.ArgumentParser) -> None:
    sub.add_argument(
        "--set",
        dest="assignments",
        nargs="+",
        action="extend",
        default=[],
        metavar="NAME=VALUE",
        help="change parameters of the gel-glove preset (Table 4.1), e.g. --set m_g3=0.1302 k_4=1000",
    )
    sub.add_argument("--config", metavar="FILE", help="TOML file of NAME = value pairs (applied before --set)")
    sub.add_argument("--json", action="store_true", help="print JSON instead of a table")


def build_parser() -> argparse.ArgumentParser:
    """Return the ``avglove`` argument parser."""
    parser = _Parser(
        prog="avglove",
        description="Analyse anti-vibration gloves on a base-excited steering wheel "
        "(Dong et al. hand-arm model, 4 DOF without and 6 DOF with a glove).",
    )
    parser.add_argument("--version", action="version", version=f"avglove {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    t = commands.add_parser(
        "transmissibility",
        help="unweighted and relative palm/finger transmissibility at given frequencies",
        description="Unweighted t = |z|/Z_0 without and with the glove, and relative T = t_glove/t_no_glove.",
    )
    t.add_argument("--freq", nargs="+", type=float, required=True, metavar="F", help="frequencies in Hz")
    _common(t)

    w = commands.add_parser(
        "weighted",
        help="W_h-weighted relative transmissibility T_pw, T_fw over a band range",
        description="Relative W_h-weighted palm and finger transmissibility (thesis Eqs. 5.1-5.4).",
    )
    w.add_argument(
        "--range",
        dest="range_name",
        choices=(*RANGES, "all"),
        default="all",
        help="low (bands 6-14), medium (14-23), high (23-31) or all (default)",
    )
    _common(w)

    s = commands.add_parser(
        "screen",
        help="model-based ISO 10819 screening estimate and verdict",
        description="ISO 10819 screening estimate: palm transmissibility <= 0.90 (25-200 Hz) "
        "and <= 0.60 (200-1250 Hz), in the thesis's weighted form and the ISO 10819:2013 band-mean form.",
    )
    _common(s)

    o = commands.add_parser(
        "optimize",
        help="NSGA-II optimization of the glove over the low, medium and high ranges",
        description="Minimise (T_pw, T_fw) with pymoo's NSGA-II over the nine glove variables of Sec. 5.2 "
        "(or those of --config), and write DIR/<range>/pareto.csv, summary.json and figures.",
    )
    o.add_argument("--range", dest="range_name", default="all", metavar="RANGE",
                   help="low, medium, high, a range of --config, or all (default)")
    o.add_argument("--pop", type=int, help="population size (default 100)")
    o.add_argument("--generations", type=int, help="generations (default 250)")
    o.add_argument("--seed", type=int, help="random seed (default 1)")
    o.add_argument("--checkpoint-every", type=int, dest="checkpoint_every",
                   help="generations between checkpoints (default 10)")
    o.add_argument("--config", metavar="FILE", help="TOML: settings, [parameters], [variables], [ranges], "
                   "[reference_points]")
    o.add_argument("--out", required=True, metavar="DIR", help="output folder")
    o.add_argument("--resume", action="store_true", help="continue from checkpoints; skip completed ranges")
    o.add_argument("--quiet", action="store_true", help="no progress bar and no summary table")

    sim = commands.add_parser("simulate", help="time simulation of the models under base excitation")
    kinds = sim.add_subparsers(dest="simulation", metavar="KIND", required=True)
    r = kinds.add_parser(
        "random",
        help="relative transmissibility from random base acceleration (H1), beside the analytical one",
        description="Band-limited Gaussian base acceleration of flat PSD (Sec. 3.2), both models simulated by "
        "exact discretization, relative transmissibility estimated as |H1_gloved| / |H1_ungloved|.",
    )
    r.add_argument("--duration", type=float, default=60.0, metavar="S", help="record length in s (default 60)")
    r.add_argument("--fs", type=float, default=5000.0, metavar="HZ", help="sample rate in Hz (default 5000)")
    r.add_argument("--psd", type=float, default=3.0, metavar="V", help="PSD in (m/s^2)^2/Hz (default 3.0)")
    r.add_argument("--band", type=float, nargs=2, default=(4.0, 1250.0), metavar=("LO", "HI"),
                   help="excitation band in Hz (default 4 1250)")
    r.add_argument("--resolution", type=float, default=1.25, metavar="HZ",
                   help="largest frequency spacing of the estimate in Hz (default 1.25)")
    r.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    r.add_argument("--out", metavar="DIR", help="write random_transmissibility.csv and .png here")
    r.add_argument("--quiet", action="store_true", help="no progress")
    _common(r)

    e = commands.add_parser(
        "exposure",
        help="ISO 5349-1 a_hw and A(8) at the handle, palm and fingers, with and without the glove",
        description="Predict the W_h-weighted acceleration and daily exposure A(8) from a measured "
        "acceleration record or one-third-octave spectrum, against the EU action (2.5) and limit (5 m/s^2) values.",
    )
    source = e.add_mutually_exclusive_group(required=True)
    source.add_argument("--spectrum", metavar="CSV", help="columns frequency_hz,acceleration_rms_m_s2")
    source.add_argument("--signal", metavar="CSV", help="column acceleration_m_s2 (with --fs) or time_s,acceleration_m_s2")
    e.add_argument("--fs", type=float, metavar="HZ", help="sample rate of --signal without a time_s column")
    e.add_argument("--at", choices=("handle", "base"), default="handle",
                   help="measured at the steering wheel (handle, default) or the column base")
    e.add_argument("--hours", type=float, default=8.0, metavar="H", help="daily exposure in hours (default 8)")
    _common(e)

    c = commands.add_parser(
        "compare",
        help="compare the model with measured transmissibility",
        description="Read frequency_hz and any of palm_relative, finger_relative, palm, finger, palm_ungloved, "
        "finger_ungloved; report r.m.s. log error and the largest deviation per band.",
    )
    c.add_argument("--measured", required=True, metavar="CSV", help="measured transmissibility")
    c.add_argument("--out", metavar="DIR", help="write measured_comparison.csv and the figures here")
    _common(c)

    a = commands.add_parser(
        "absorber",
        help="a vibration absorber on the steering wheel (TVA, inerter, nonlinear), or its optimization",
        description="Evaluate an absorber on the handle (linear variants by the harmonic solver, nonlinear ones "
        "by harmonic balance with continuation at several excitation levels), or with --optimize design it "
        "alone and jointly with the glove (NSGA-II) and report its benefit beyond the optimized glove.",
    )
    a.add_argument("--variant", choices=("tva", "tva-inerter", "nltva", "nltva-inerter"), default="tva")
    a.add_argument("--at", choices=("handle", "base"), default="handle", help="attach to the handle or the base")
    a.add_argument("--mass-ratio", type=float, default=0.05, help="m_a / m_H (default 0.05)")
    a.add_argument("--tuning-hz", type=float, default=10.0, help="absorber tuning frequency in Hz (default 10)")
    a.add_argument("--damping-ratio", type=float, default=0.05, help="absorber damping ratio (default 0.05)")
    a.add_argument("--inertance-ratio", type=float, default=0.05, help="b_a / m_H for inerter variants (default 0.05)")
    a.add_argument("--k-nl", type=float, default=1e8, help="cubic stiffness in N/m^3 for nonlinear variants (default 1e8)")
    a.add_argument("--levels", type=float, nargs="+", default=(0.002, 0.005, 0.01), metavar="Z0",
                   help="base displacement amplitudes in m for harmonic balance (default 0.002 0.005 0.01)")
    a.add_argument("--f-range", type=float, nargs=2, default=(4.0, 40.0), metavar=("LO", "HI"),
                   help="frequency range of harmonic balance in Hz (default 4 40)")
    a.add_argument("--optimize", action="store_true", help="optimize the absorber alone and with the glove")
    a.add_argument("--range", dest="range_name", choices=("low", "medium", "high", "all"), default="all")
    a.add_argument("--max-mass-ratio", type=float, default=0.1, help="bound on m_a / m_H (default 0.1)")
    a.add_argument("--pop", type=int, default=60)
    a.add_argument("--generations", type=int, default=100)
    a.add_argument("--seed", type=int, default=1)
    a.add_argument("--out", metavar="DIR", help="write CSV data and figures here")
    _common(a)

    rob = commands.add_parser(
        "robust",
        help="glove design across hand-arm variability (populations of subjects), optionally on Dask",
        description="Hand-arm parameters drawn lognormal (median nominal, --cv) or read from --samples; "
        "designs evaluated over the population in chunks, on a Dask LocalCluster by default.",
    )
    robust_modes = rob.add_subparsers(dest="mode", metavar="MODE", required=True)
    for mode in ("evaluate", "optimize"):
        r_ = robust_modes.add_parser(mode, help={"evaluate": "distribution of T_pw, T_fw of one glove",
                                               "optimize": "robust against nominal optimum, NSGA-II"}[mode])
        r_.add_argument("--subjects", type=int, default=200, help="population size (default 200)")
        r_.add_argument("--cv", type=float, default=0.2, help="coefficient of variation (default 0.2)")
        r_.add_argument("--correlation", type=float, default=0.0, help="correlation of the log-parameters")
        r_.add_argument("--samples", metavar="CSV", help="subjects from a CSV of hand-arm parameters")
        r_.add_argument("--seed", type=int, default=1)
        where = r_.add_mutually_exclusive_group()
        where.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler")
        where.add_argument("--in-process", action="store_true", help="no Dask: evaluate in this process")
        r_.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
        r_.add_argument("--out", metavar="DIR", required=mode == "optimize", help="output folder")
        if mode == "optimize":
            r_.add_argument("--range", dest="range_name", choices=("low", "medium", "high", "all"), default="all")
            r_.add_argument("--statistic", default="mean", help="mean or a percentile p<q>, e.g. p95 (default mean)")
            r_.add_argument("--pop", type=int, default=60)
            r_.add_argument("--generations", type=int, default=100)
            r_.add_argument("--resume", action="store_true")
            r_.add_argument("--quiet", action="store_true")
        _common(r_)

    srv = commands.add_parser(
        "serve",
        help="the interactive glove designer in the browser",
        description="Serve the glove designer page and its JSON API (loopback only unless --host says otherwise).",
    )
    srv.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1, loopback)")
    srv.add_argument("--port", type=int, default=8765, help="port (default 8765)")
    srv.add_argument("--data", default=".", metavar="DIR", help="folder of finished optimize runs (default .)")

    rep = commands.add_parser(
        "reproduce",
        help="run every study of the thesis and write the report",
        description="Write DIR/report.html, DIR/report.md, DIR/figures/*.png, DIR/data/*.csv and "
        "DIR/comparison.csv (every number the thesis states against avglove).",
    )
    rep.add_argument("--out", required=True, metavar="DIR", help="output folder")
    rep.add_argument("--quick", action="store_true", help="smaller optimization budget and coarser grids")
    rep.add_argument("--quiet", action="store_true", help="no progress and no summary")
    return parser


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    cells = [[_fmt(v) for v in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in cells)) for i, h in enumerate(header)]
    lines = ["  ".join(h.rjust(wd) for h, wd in zip(header, widths))]
    lines += ["  ".join(c.rjust(wd) for c, wd in zip(row, widths)) for row in cells]
    return "\n".join(lines)


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _run_transmissibility(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    params = parameters_from(args.assignments, args.config)
    result = transmissibility(params, args.freq)
    header = ["f (Hz)"] + [f"{s} {k}" for s in SITES for k in ("t_no_glove", "t_glove", "T")]
    rows = []
    for i, f in enumerate(result.frequency_hz):
        row: list[Any] = [float(f)]
        for site in SITES:
            r = result.site(site)
            row += [float(r.ungloved[i]), float(r.gloved[i]), float(r.relative[i])]
        rows.append(row)
    return result.to_dict(), _table(header, rows)


def _run_weighted(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    params = parameters_from(args.assignments, args.config)
    names = list(RANGES) if args.range_name == "all" else [args.range_name]
    results = {name: weighted_transmissibility(params, name) for name in names}
    data = {name: {k: v for k, v in r.to_dict().items() if k in ("bands", "T_pw", "T_fw")}
            for name, r in results.items()}
    rows = [
        [name, f"{r.bands[0]}-{r.bands[-1]}", f"{r.frequency_hz[0]:.3g}-{r.frequency_hz[-1]:.4g}",
         f"{r.T_pw:.4f}", f"{r.T_fw:.4f}"]
        for name, r in results.items()
    ]
    text = _table(["range", "bands", "f (Hz)", "T_pw", "T_fw"], rows)
    return data, text


def _run_screen(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    params = parameters_from(args.assignments, args.config)
    result = screening_estimate(params)
    lines = ["ISO 10819 screening estimate (model-based, not a certification)"]
    for criterion, (m, h) in ((result.weighted, ("T_M", "T_H")), (result.band_mean, ("TR_M", "TR_H"))):
        lines.append(f"  {criterion.label}")
        for name, value, limit in ((m, criterion.medium, criterion.medium_max),
                                   (h, criterion.high, criterion.high_max)):
            mark = "pass" if value <= limit else "fail"
            lines.append(f"    {name} = {value:.4f}  (limit <= {limit:.2f}: {mark})")
        lines.append(f"    -> {'pass' if criterion.passed else 'fail'}")
    lines.append(f"verdict (thesis's weighted form): {result.verdict}")
    return result.to_dict(), "\n".join(lines)


def _run_optimize(args: argparse.Namespace) -> tuple[dict[str, Any] | None, str]:
    from .config import read_optimize_config
    from .core.parameters import GEL_GLOVE
    from .progress import Progress
    from .studies.optimization import DesignSpace, OptimizationSettings
    from .studies.runs import check_output_dir, plan_ranges, run_range

    config = read_optimize_config(args.config) if args.config else None
    chosen = dict(config.settings) if config else {}
    for key in ("pop", "generations", "seed", "checkpoint_every"):
        if getattr(args, key) is not None:
            chosen[key] = getattr(args, key)
    defaults = OptimizationSettings()
    settings = OptimizationSettings(
        pop_size=chosen.get("pop", defaults.pop_size),
        n_generations=chosen.get("generations", defaults.n_generations),
        seed=chosen.get("seed", defaults.seed),
        checkpoint_every=chosen.get("checkpoint_every", defaults.checkpoint_every),
    )
    base = GEL_GLOVE.replace(**config.parameters) if config else GEL_GLOVE
    space = DesignSpace.from_bounds(config.variables) if config and config.variables is not None else None
    jobs = plan_ranges(
        args.range_name, settings, space=space, base=base,
        extra_ranges=config.ranges if config else None,
        reference_points=config.reference_points if config else None,
    )
    out = check_output_dir(args.out)
    rows = []
    for job in jobs:
        bar = Progress(settings.n_generations, f"{job.name:>8s}", "generations",
                       enabled=False if args.quiet else None)
        try:
            summary, skipped = run_range(job, out, resume=args.resume,
                                         on_generation=lambda g, n, bar=bar: bar.update(g))
        finally:
            bar.close()
        sets = summary["sets"]
        rows.append([job.name, "done before" if skipped else f"{summary['wall_time_s']:.1f} s",
                     summary["n_front"], f"{summary['hypervolume']:.6g}",
                     *(f"{sets[k]['T_pw']:.4f}/{sets[k]['T_fw']:.4f}" for k in ("set1", "set2", "set3"))])
    header = ["range", "time", "front", "hypervolume", "Set 1 T_pw/T_fw", "Set 2", "Set 3"]
    text = "" if args.quiet else _table(header, rows) + f"\nwritten to {out}/<range>/"
    return None, text


def _run_simulate(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import numpy as np

    from .progress import Progress
    from .results import write_csv
    from .studies.random_excitation import random_transmissibility
    from .studies.runs import check_output_dir

    params = parameters_from(args.assignments, args.config)
    out = check_output_dir(args.out) if args.out else None
    bar = Progress(4, "simulate", "stages", enabled=False if args.quiet else None)
    try:
        result = random_transmissibility(
            params, rng=np.random.default_rng(args.seed), duration_s=args.duration, fs_hz=args.fs,
            psd=args.psd, band_hz=tuple(args.band), resolution_hz=args.resolution,
            on_stage=lambda i, label: bar.update(i, label),
        )
    finally:
        bar.close()
    if out is not None:
        from .plotting import save_figure

        write_csv(result.columns(), out / "random_transmissibility.csv")
        save_figure(result.plot(), out / "random_transmissibility.png")
    from .metrics.weighting import band_centre_hz

    f = result.frequency_hz
    rows = []
    for centre in band_centre_hz(np.arange(0, 44)):
        if f[0] <= centre <= f[-1]:
            i = int(np.argmin(np.abs(f - centre)))
            rows.append([float(f[i])] + [float(getattr(result.site(site), k)[i])
                                         for site in SITES for k in ("estimated", "analytical", "coherence")])
    header = ["f (Hz)"] + [f"{site} {k}" for site in SITES for k in ("T est.", "T anal.", "coh.")]
    text = _table(header, rows) + (
        f"\nlargest |estimated/analytical - 1|, 10-500 Hz, coherence > 0.99: {result.worst_error():.3%}")
    return result.to_dict(), text


def _run_exposure(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from .errors import AvgloveError
    from .io import read_csv_columns
    from .metrics.exposure import ACTION_VALUE, LIMIT_VALUE, predict_exposure

    params = parameters_from(args.assignments, args.config)
    if args.spectrum:
        if args.fs is not None:
            raise AvgloveError("--fs applies to --signal only")
        data = read_csv_columns(args.spectrum, ("frequency_hz", "acceleration_rms_m_s2"),
                                required=("frequency_hz", "acceleration_rms_m_s2"), option="--spectrum")
        result = predict_exposure(params, spectrum=(data["frequency_hz"], data["acceleration_rms_m_s2"]),
                                  at=args.at, hours=args.hours)
    else:
        data = read_csv_columns(args.signal, ("time_s", "acceleration_m_s2"),
                                required=("acceleration_m_s2",), option="--signal")
        if "time_s" in data and args.fs is not None:
            raise AvgloveError("--signal has a time_s column: do not give --fs as well")
        if "time_s" not in data and args.fs is None:
            raise AvgloveError("--signal has no time_s column: give its sample rate with --fs")
        result = predict_exposure(params, signal=data["acceleration_m_s2"], t_s=data.get("time_s"),
                                  fs_hz=args.fs, at=args.at, hours=args.hours)
    rows = [["handle", "(measured)" if args.at == "handle" else "(predicted)", result.handle]]
    for site in SITES:
        for condition, value in getattr(result, site).items():
            rows.append([site, condition, value])
    table = _table(
        ["place", "condition", "a_hw (m/s^2)", f"A(8), {args.hours:g} h", "h to 2.5", "h to 5.0"],
        [[p, c, v.a_hw, v.A8, v.hours_to_action, v.hours_to_limit] for p, c, v in rows],
    )
    text = f"{table}\nEU 2002/44/EC: action value {ACTION_VALUE} m/s^2, limit value {LIMIT_VALUE} m/s^2"
    return result.to_dict(), text


def _run_compare(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from .studies.measured import compare_measured, read_measured
    from .studies.runs import check_output_dir

    params = parameters_from(args.assignments, args.config)
    out = check_output_dir(args.out) if args.out else None
    f, measured = read_measured(args.measured)
    result = compare_measured(params, f, measured)
    if out is not None:
        from .plotting import plot_measured_errors, plot_measured_overlay, save_figure
        from .results import write_csv

        write_csv(result.columns(), out / "measured_comparison.csv")
        save_figure(plot_measured_overlay(result), out / "measured_overlay.png")
        save_figure(plot_measured_errors(result), out / "measured_errors.png")
    rows = [[name, c.rms_log10_error, 20 * c.rms_log10_error, c.max_deviation]
            for name, c in result.comparisons.items()]
    return result.to_dict(), _table(["column", "rms log10 error", "rms error (dB)", "largest deviation"], rows)


def _run_reproduce(args: argparse.Namespace) -> tuple[None, str]:
    import os

    from .progress import Progress
    from .reproduce import reproduce
    from .studies.runs import check_output_dir

    out = check_output_dir(args.out)
    bar = Progress(10, "reproduce", "steps", enabled=False if args.quiet else None)
    try:
        result = reproduce(out, quick=args.quick, on_step=lambda i, n, label: bar.update(i, label))
    finally:
        bar.close()
    if args.quiet:
        return None, ""
    worst = max((abs(r["rel_diff"]) for r in result.comparison if "tabulated parameters" in r["quantity"]), default=0.0)
    return None, (f"wrote {len(result.figures)} figures, {len(result.comparison)} comparison rows to {out}{os.sep}\n"
                  f"  open {out / 'report.html'}\n"
                  f"  Tables 5.1-5.3 objectives at the tabulated parameters: largest |rel_diff| {worst:.3%}")


def _run_absorber(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import numpy as np

    from .core.absorber import AbsorberParameters, with_absorber
    from .core.handarm import GLOVED
    from .core.model import BASE
    from .results import write_csv
    from .studies.runs import check_output_dir

    params = parameters_from(args.assignments, args.config)
    out = check_output_dir(args.out) if args.out else None
    if args.optimize:
        from .studies.absorber import absorber_benefit
        from .studies.optimization import OptimizationSettings

        settings = OptimizationSettings(pop_size=args.pop, n_generations=args.generations, seed=args.seed)
        names = list(RANGES) if args.range_name == "all" else [args.range_name]
        data: dict[str, Any] = {}
        rows = []
        for name in names:
            benefit = absorber_benefit(name, settings, inerter="inerter" in args.variant,
                                       max_mass_ratio=args.max_mass_ratio)
            data[name] = {"routes": [dict(zip(("route", "min_T_pw", "min_T_fw", "set2_T_pw", "set2_T_fw",
                                                "hypervolume"), r)) for r in benefit.rows()],
                          "gain_beyond_optimized_glove": benefit.gain}
            rows += [[name, *r] for r in benefit.rows()]
            if out is not None:
                write_csv(benefit.joint.columns(), out / f"absorber_joint_front_{name}.csv")
        header = ["range", "design", "least T_pw", "least T_fw", "Set 2 T_pw", "Set 2 T_fw", "hypervolume"]
        gains = "\n".join(f"{n}: the absorber lowers the least T_pw by {d['gain_beyond_optimized_glove']['T_pw']:.1%} "
                          f"and the least T_fw by {d['gain_beyond_optimized_glove']['T_fw']:.1%} beyond the "
                          "optimized glove" for n, d in data.items())
        return data, _table(header, rows) + "\n" + gains
    inerter = args.inertance_ratio if "inerter" in args.variant else 0.0
    k_nl = args.k_nl if args.variant.startswith("nl") else 0.0
    absorber = AbsorberParameters.tuned(params.m_H, args.mass_ratio, args.tuning_hz, args.damping_ratio,
                                        b_a=inerter * params.m_H, k_nl=k_nl)
    values = {**params.as_dict(), **absorber.as_dict()}
    attach = "z_H" if args.at == "handle" else BASE
    model = with_absorber(GLOVED, args.variant, attach=attach)
    linear_model = with_absorber(GLOVED, args.variant.removeprefix("nl"), attach=attach)
    data = {"absorber": absorber.as_dict(), "variant": args.variant, "at": args.at, "ranges": {}}
    rows = []
    for name in RANGES:
        without = weighted_transmissibility(params, name)
        with_ = weighted_transmissibility(values, name, model=linear_model)
        data["ranges"][name] = {"without": {"T_pw": without.T_pw, "T_fw": without.T_fw},
                                "with": {"T_pw": with_.T_pw, "T_fw": with_.T_fw}}
        rows.append([name, without.T_pw, with_.T_pw, without.T_fw, with_.T_fw])
    text = _table(["range", "T_pw glove", "T_pw + absorber", "T_fw glove", "T_fw + absorber"], rows)
    if not model.is_linear:
        from .solvers.nonlinear import continue_branch

        branches = {z: continue_branch(model, values, args.f_range[0], args.f_range[1], Z_0=z) for z in args.levels}
        data["nonlinear"] = {str(z): {"frequency_hz": b.frequency_hz.tolist(),
                                      "palm_amplitude_per_Z0": (b.amplitude("palm") / z).tolist(),
                                      "absorber_amplitude_per_Z0": (b.amplitude("z_a") / z).tolist(),
                                      "folds_hz": b.frequency_hz[b.folds].tolist()} for z, b in branches.items()}
        text += "\nharmonic balance: " + ", ".join(
            f"Z0 = {z:g} m: {len(b.omega_rad_s)} points, {len(b.folds)} folds" for z, b in branches.items())
    if out is not None:
        from .plotting import plot_absorber, save_figure

        f = np.geomspace(1.0, 1250.0, 400)
        curves = {"gel glove": transmissibility(params, f), "gel glove + absorber": transmissibility(values, f, model=linear_model)}
        write_csv({"frequency_hz": f, **{f"{site}_{k.replace(' ', '_').replace('+', 'plus')}": c.site(site).relative
                                         for k, c in curves.items() for site in SITES}}, out / "absorber_transmissibility.csv")
        save_figure(plot_absorber(curves, branches if not model.is_linear else None), out / "absorber.png")
    return data, text


def _dask_client(args: argparse.Namespace) -> tuple[Any, Any]:
    """A client for --scheduler, a LocalCluster by default, or none with --in-process."""
    from .errors import AvgloveError

    if args.in_process:
        return None, None
    if args.workers < 1:
        raise AvgloveError(f"--workers {args.workers} is not allowed: need at least 1")
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - dask is a dependency
        raise AvgloveError("Dask is not installed: pip install 'dask[distributed]', or use --in-process") from None
    if args.scheduler:
        try:
            return Client(args.scheduler, timeout="10s"), None
        except (OSError, TimeoutError) as error:
            raise AvgloveError(f"--scheduler {args.scheduler!r} cannot be reached: {error}") from None
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, dashboard_address=None)
    return Client(cluster), cluster


def _run_robust(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import json as json_module

    import numpy as np

    from .results import atomic_write_text, write_csv
    from .studies.optimization import OptimizationSettings
    from .studies.robust import (
        evaluate_population,
        lognormal_subjects,
        robust_comparison,
        statistic,
        subjects_from_csv,
    )
    from .studies.runs import check_output_dir
    from .thesis import thesis_values

    params = parameters_from(args.assignments, args.config)
    if args.mode == "optimize":
        statistic(np.zeros((1, 2)), args.statistic)
        settings = OptimizationSettings(pop_size=args.pop, n_generations=args.generations, seed=args.seed)
    if args.samples:
        subjects = subjects_from_csv(args.samples, params)
    else:
        subjects = lognormal_subjects(args.subjects, rng=np.random.default_rng(args.seed), cv=args.cv,
                                      correlation=args.correlation, base=params)
    out = check_output_dir(args.out) if args.out else None
    client, cluster = _dask_client(args)
    try:
        if args.mode == "evaluate":
            names = thesis_values()["optimization"]["variables"]
            X = np.array([[params[n] for n in names]])
            result = evaluate_population(X, names, subjects, base=params, client=client)
            data = result.summary(0)
            rows = [[r, o, *data[r][o].values()] for r in RANGES for o in ("T_pw", "T_fw")]
            text = _table(["range", "objective", "mean", "P5", "P50", "P95"], rows)
            text += f"\nscreening estimate passes for {data['screening_pass_share']:.1%} of {subjects.n} subjects"
            if out is not None:
                atomic_write_text(out / "population.json", json_module.dumps(data, indent=2) + "\n")
                write_csv({"subject": np.arange(subjects.n),
                           **{f"{r}_{o}": result.F[r][0, :, j] for r in RANGES for j, o in enumerate(("T_pw", "T_fw"))}},
                          out / "population.csv")
            return data, text
        from .progress import Progress

        names = list(RANGES) if args.range_name == "all" else [args.range_name]
        data = {}
        lines = []
        for name in names:
            bar = Progress(settings.n_generations, f"{name:>8s}", "generations", enabled=False if args.quiet else None)
            folder = out / name
            try:
                comparison = robust_comparison(name, subjects, settings, statistic_name=args.statistic,
                                               client=client, checkpoint_dir=folder, resume=args.resume,
                                               on_generation=lambda g, n, bar=bar: bar.update(g))
            finally:
                bar.close()
            robust = comparison["robust"]
            write_csv(robust.columns(), folder / "robust_pareto.csv")
            write_csv(comparison["nominal"].columns(), folder / "nominal_pareto.csv")
            summary = {"range": name, "statistic": args.statistic, "subjects": subjects.n, "cv": args.cv,
                       "seed": args.seed, "settings": settings.as_dict(), "comparison": comparison["rows"],
                       "robust_hypervolume": robust.hypervolume, "reference_point": list(robust.reference_point)}
            atomic_write_text(folder / "summary.json", json_module.dumps(summary, indent=2) + "\n")
            data[name] = summary
            lines.append(_table(["range", "design", f"{args.statistic} T_pw", f"{args.statistic} T_fw",
                                 "nominal T_pw", "nominal T_fw"],
                                [[name, *r.values()] for r in comparison["rows"]]))
        return data, "" if args.quiet else "\n".join(lines)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _run_serve(args: argparse.Namespace) -> tuple[None, str]:
    from werkzeug.serving import run_simple

    from .errors import AvgloveError
    from .serve.app import create_app

    if not 0 < args.port < 65536:
        raise AvgloveError(f"--port {args.port} is not allowed: 1 to 65535")
    app = create_app(args.data)
    print(f"avglove designer on http://{args.host}:{args.port}/ (Ctrl-C to stop)", file=sys.stderr)
    try:
        run_simple(args.host, args.port, app, threaded=True)
    except OSError as error:
        raise AvgloveError(f"cannot serve on {args.host}:{args.port}: {error.strerror or error}") from None
    return None, ""


_COMMANDS = {
    "transmissibility": _run_transmissibility,
    "weighted": _run_weighted,
    "screen": _run_screen,
    "optimize": _run_optimize,
    "simulate": _run_simulate,
    "exposure": _run_exposure,
    "compare": _run_compare,
    "absorber": _run_absorber,
    "robust": _run_robust,
    "serve": _run_serve,
    "reproduce": _run_reproduce,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``avglove`` command line; return the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        data, text = _COMMANDS[args.command](args)
    except AvgloveError as error:
        print(f"avglove {args.command}: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        hint = "; the last checkpoint is kept: rerun with --resume" if args.command == "optimize" else ""
        print(f"\navglove {args.command}: interrupted{hint}", file=sys.stderr)
        return 130
    if getattr(args, "json", False):
        print(json.dumps(data, indent=2))
    elif text:
        print(text)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
