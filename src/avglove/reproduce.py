"""``avglove reproduce``: every study, figure and table of the thesis, in one report.

Writes ``DIR/report.html`` (self-contained), ``DIR/report.md``,
``DIR/figures/*.png`` with their data in ``DIR/data/*.csv``, and
``DIR/claims.csv`` (``figure,claim,holds,evidence``: every statement of the
thesis's text about a figure, checked, :mod:`avglove.studies.claims`) and
``DIR/comparison.csv`` (``quantity,thesis,avglove,rel_diff``) for every number
the thesis states: the objectives of Tables 5.1-5.3 at the tabulated
parameters and on avglove's own fronts, the set parameter values, the zone
boundaries and ISO 5349-1 Table A.2 (Fig. 5.8). ``quick`` trades accuracy of
the optimization and the random estimate for time (about 12 s instead of 20 s).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__
from .core.handarm import GLOVED, UNGLOVED
from .core.parameters import GEL_GLOVE, TIES, parameter_unit
from .metrics.screening import screening_estimate
from .metrics.transmissibility import transmissibility, weighted_transmissibility
from .metrics.weighting import RANGES, band_centre_hz, wh_weighting
from .report import Report
from .solvers.time import time_domain_check
from .studies import claims as thesis_claims
from .studies.comparison import Comparison, insensitive_variables
from .studies.modal import modal_analysis, zone_boundaries
from .studies.optimization import (
    REFERENCE_POINTS,
    DesignSpace,
    GloveProblem,
    OptimizationSettings,
    compare_with_thesis,
    run_many,
)
from .studies.parametric import ONE_DOF_MASSES, SPREAD, damping_study, one_dof, sweep
from .studies.random_excitation import random_transmissibility
from .thesis import table_set, thesis_values

__all__ = ["reproduce", "FIGURES", "ReproduceResult", "STEPS"]

STEPS = 11
"""Progress steps of :func:`reproduce` (the absorber section reports with the optimization)."""

FIGURES = (
    "fig_3_2_random_excitation",
    "fig_4_1_time_histories",
    "fig_4_2_palm_linear",
    "fig_4_3_log_axes",
    "fig_4_4_palm_relative",
    "fig_4_5_finger_relative",
    "fig_4_6_damping_finger",
    "fig_4_7_damping_palm",
    "fig_5_2_one_dof",
    "fig_5_3_one_dof_sweep",
    "fig_5_4_front_low",
    "fig_5_4_front_medium",
    "fig_5_4_front_high",
    "fig_5_4_convergence",
    "fig_5_5_optimized_low",
    "fig_5_6_optimized_medium",
    "fig_5_7_optimized_high",
    "fig_5_8_wh",
    "fig_6_absorber",
    "fig_vpa_shares",
    "fig_sobol",
    "fig_sobol_heatmap",
    "fig_fit",
    "fig_fit_prediction",
)
"""Every figure ``reproduce`` writes (``figures/<name>.png`` and ``data/<name>.csv``)."""

PALM_SIDE = ("m_g6", "m_g4", "m_g2", "c_7", "k_7")
FINGER_SIDE = ("m_g5", "m_g3", "m_g1", "c_6", "k_6")


@dataclass(frozen=True)
class ReproduceResult:
    """What was written: the folder, the figures and the comparison rows."""

    out: Path
    figures: tuple[str, ...]
    comparison: list[dict[str, Any]]
    claims: list[Any] = field(default_factory=list)


def _spread(name: str) -> np.ndarray:
    return np.array(SPREAD) * GEL_GLOVE[name]


def _sweep_data(results: list[Any], site: str, kinds: tuple[str, ...]) -> dict[str, np.ndarray]:
    data: dict[str, np.ndarray] = {"frequency_hz": results[0].frequency_hz}
    for r in results:
        for kind in kinds:
            for value, row in zip(r.values, getattr(r.site(site), kind)):
                data[f"{site}_{kind}_{r.label}={value:.6g}"] = row
    return data


def _trend_boundary(name: str, site: str, near_hz: float) -> float:
    """Where raising ``name`` at the preset turns from lowering to raising the relative ``site`` T, near ``near_hz``.

    The zero of the sensitivity ``T(1.01 p) - T(p / 1.01)`` (the preset's trend boundary), bracketed on a grid
    over 0.7-1.3 ``near_hz`` and refined to 1e-6 Hz by Brent's method; NaN where there is none.
    """
    from scipy.optimize import brentq

    pair = GEL_GLOVE[name] * np.array([1 / 1.01, 1.01])

    def sensitivity(f_hz: Any) -> np.ndarray:
        T = sweep(name, pair, np.atleast_1d(f_hz)).site(site).relative
        return T[1] - T[0]

    grid = np.linspace(0.7 * near_hz, 1.3 * near_hz, 241)
    g = sensitivity(grid)
    idx = np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0)
    if idx.size == 0:
        return float("nan")
    i = int(idx[np.argmin(np.abs(grid[idx] - near_hz))])
    return float(brentq(lambda f: float(sensitivity(f)[0]), grid[i], grid[i + 1], xtol=1e-6))


def reproduce(
    out: str | Path,
    *,
    quick: bool = False,
    on_step: Callable[[int, int, str], None] | None = None,
) -> ReproduceResult:
    """Run every study of the thesis and write the report into ``out``.

    Parameters
    ----------
    out : path
        The output folder (created).
    quick : bool
        Smaller optimization (population 40, 60 generations), a 10 s random
        record and coarser grids.
    on_step : callable, optional
        ``on_step(i, n, label)`` after each of the steps (progress).

    Returns
    -------
    ReproduceResult
    """
    out = Path(out)
    steps = STEPS
    tick = on_step or (lambda i, n, label: None)
    n_f = 200 if quick else 500
    report = Report("avglove: reproducing the thesis", out)
    comparison = Comparison()
    book = thesis_claims.ClaimBook()
    values = thesis_values()
    report.text(
        f"Generated by avglove {__version__}{' with --quick' if quick else ''}. Thesis: *Analysis of an "
        "Anti-vibration Glove for Vibration Suppression of a Steering Wheel*. Every figure below is in "
        "`figures/` with its data in `data/`; every number the thesis states is compared in `comparison.csv` "
        "and in the last section; every statement its text makes about a figure is checked in `claims.csv`."
    )
    summary_at = len(report.blocks)

    # -- parameters --------------------------------------------------------------
    report.heading("Parameters (Table 4.1)")
    table = values["table_4_1_gel_glove"]
    rows = [
        [
            name,
            GEL_GLOVE[name],
            parameter_unit(name),
            "Table 4.1"
            if name in table
            else f"= {next(s for s, t in TIES.items() if t == name)} (Sec. 4.1 tie)",
        ]
        for name in GEL_GLOVE.names()
    ]
    report.table(
        ["parameter", "value", "unit", "source"],
        rows,
        caption="The gel-filled glove of Table 4.1; the five untabulated values are tied as in Sec. 4.1.",
    )
    tick(1, steps, "parameters")

    # -- Fig. 3.2 ---------------------------------------------------------------
    report.heading("Model validation with random excitation (Fig. 3.2, model side)")
    rng = np.random.default_rng(1)
    random = random_transmissibility(GEL_GLOVE, rng=rng, duration_s=10.0 if quick else 60.0)
    s = random.settings
    report.text(
        f"Band-limited Gaussian base acceleration, flat PSD {s['psd']} (m/s^2)^2/Hz over {s['band_hz'][0]:g}-"
        f"{s['band_hz'][1]:g} Hz, {s['duration_s']:g} s at {s['fs_hz']:g} Hz (seed 1), both models simulated by "
        f"exact discretization; H1 with {s['n_averages']} Welch averages. Largest deviation from the analytical "
        f"relative transmissibility, 10-500 Hz where coherence > 0.99: **{random.worst_error():.2%}**. The measured "
        "curves of Fig. 3.2 are not in the thesis: `avglove compare --measured FILE` overlays your own data."
    )
    report.figure(
        "fig_3_2_random_excitation",
        random.plot(),
        "Fig. 3.2 (model side): relative transmissibility of the gel glove at (a) the palm and (b) the "
        "fingers, estimated from random excitation and analytical.",
        random.columns(),
    )
    tick(2, steps, "random excitation")

    # -- Fig. 4.1 ---------------------------------------------------------------
    report.heading("Verification of the analytical solution (Fig. 4.1)")
    from .plotting import plot_time_histories

    checks = {
        m.name: time_domain_check(
            m.assemble(GEL_GLOVE),
            omega_rad_s=values["figure_4_1_excitation"]["omega_rad_s"],
            Z_0=values["figure_4_1_excitation"]["Z_0"],
            n_periods=10,
        )
        for m in (UNGLOVED, GLOVED)
    }
    panels = {
        "(a) fingers without glove": (checks["ungloved"], "z_f"),
        "(b) palm without glove": (checks["ungloved"], "z_p"),
        "(c) fingers with glove": (checks["gloved"], "z_f"),
        "(d) palm with glove": (checks["gloved"], "z_p"),
    }
    data = {"t_s": checks["ungloved"].t_s}
    for label, (check, dof) in panels.items():
        numerical, analytical = check.dof(dof)
        key = label.split(" ", 1)[1].replace(" ", "_")
        data[f"{key}_numerical"], data[f"{key}_analytical"] = numerical, analytical
    report.figure(
        "fig_4_1_time_histories",
        plot_time_histories(panels, "Analytical and numerical responses, Z_0 = 1, omega = 40 rad/s"),
        "Fig. 4.1: responses of (a) fingers and (b) palm without gloves, (c) fingers and (d) palm with "
        "gloves; solve_ivp RK45 (ode45's pair), rtol = atol = 1e-10, from the steady state, 10 periods.",
        data,
    )
    report.table(
        ["model", "DOF", "max |numerical - analytical| / amplitude"],
        [[label.split(" ", 1)[1], dof, check.relative_error(dof)] for label, (check, dof) in panels.items()],
    )
    thesis_claims.time_domain_claims(
        book, {label: check.relative_error(dof) for label, (check, dof) in panels.items()}
    )
    tick(3, steps, "time-domain check")

    # -- modal analysis ---------------------------------------------------------
    report.heading("Natural frequencies and the amplification/isolation zones")
    for model in (UNGLOVED, GLOVED):
        modes = modal_analysis(model.assemble(GEL_GLOVE))
        report.table(
            [
                "mode",
                "undamped f_n (Hz)",
                "damped |lambda|/2pi (Hz)",
                "damped f_d (Hz)",
                "damping ratio",
                "largest at",
            ],
            [
                [
                    i + 1,
                    modes.undamped_hz[i],
                    modes.damped_natural_hz[i],
                    modes.damped_hz[i],
                    modes.damping_ratio[i],
                    modes.dofs[int(np.argmax(np.abs(modes.shapes[:, i])))],
                ]
                for i in range(len(modes.dofs))
            ],
            caption=f"Modes of the {model.name} model ({model.n_dof} DOF), base held fixed.",
        )
    boundaries = zone_boundaries(GEL_GLOVE)
    report.table(
        [
            "site",
            "f_n = bone mass on its tissue spring (Hz)",
            "boundary sqrt(2) f_n (Hz)",
            "thesis (Hz)",
            "rel. diff",
        ],
        [
            [b.site, b.natural_hz, b.boundary_hz, b.thesis_boundary_hz, f"{b.rel_diff:+.2%}"]
            for b in boundaries.values()
        ],
        caption="Isolation where f / f_n > sqrt(2). The thesis does not define f_n; one definition holds for "
        "both sites: the bone mass on its tissue spring, sqrt(k_2 / m_f) for the fingers and sqrt(k_3 / "
        "m_p) for the palm. It gives the thesis's 322 Hz for the fingers. Alternatives, not used: "
        + "; ".join(
            f"{b.site}: sqrt(2) x the ungloved model's dominant mode {np.sqrt(2) * b.dominant_mode_hz:.4g} "
            f"Hz, sqrt(2) x the relative-T peak {np.sqrt(2) * b.relative_peak_hz:.4g} Hz"
            for b in boundaries.values()
        )
        + ".",
    )
    for b in boundaries.values():
        comparison.add(
            "Sec. 4.3 zone boundaries",
            f"zone boundary {b.site} (Hz)",
            b.thesis_boundary_hz,
            b.boundary_hz,
            tolerance=5e-3,
            status="documented choice",
            note=f"f_n = {b.definition}; sqrt(2) x the relative-T peak would give "
            f"{np.sqrt(2) * b.relative_peak_hz:.4g} Hz",
        )
        study = values["damping_study_hz"][b.site]
        book.add(
            "Figs. 4.6-4.7",
            f"{b.site}: f_A = {study['f_A']:g} Hz lies in the amplification zone and "
            f"f_I = {study['f_I']:g} Hz in the isolation zone",
            study["f_A"] < b.boundary_hz < study["f_I"],
            f"zone boundary sqrt(2) f_n = {b.boundary_hz:.4g} Hz",
        )
    tick(4, steps, "modal analysis")

    # -- Figs. 4.2-4.5 ----------------------------------------------------------
    from .plotting import plot_sweeps

    report.heading("Parametric study (Figs. 4.2-4.5)")
    report.text(
        f"Each glove parameter at {', '.join(f'{x:g}' for x in SPREAD)} times its Table 4.1 value, one at a "
        "time, every other parameter at the preset; 0-500 Hz."
    )
    # linear axes, but log-spaced points too, so that the 4 Hz resonance is drawn from enough of them
    f_lin = np.union1d(np.linspace(1.0, 500.0, n_f), np.geomspace(1.0, 500.0, n_f))
    f_log = np.geomspace(1.0, 500.0, n_f)
    palm = [sweep(name, _spread(name), f_lin) for name in PALM_SIDE]
    finger = [sweep(name, _spread(name), f_lin) for name in FINGER_SIDE]
    report.figure(
        "fig_4_2_palm_linear",
        plot_sweeps(
            palm, "palm", "gloved", reference=True, title="Palm transmissibility with and without glove"
        ),
        "Fig. 4.2: palm transmissibility t_p with and without the glove for each palm-side glove "
        "parameter, linear axes.",
        _sweep_data(palm, "palm", ("ungloved", "gloved")),
    )
    logs = [sweep("m_g4", _spread("m_g4"), f_log), sweep("m_g3", _spread("m_g3"), f_log)]
    fig43 = plot_sweeps(
        logs,
        ("palm", "finger"),
        "gloved",
        logx=True,
        logy=True,
        reference=True,
        title="Transmissibility with different glove masses, logarithmic axes",
    )
    data43 = {
        **_sweep_data(logs[:1], "palm", ("ungloved", "gloved")),
        **{
            k: v
            for k, v in _sweep_data(logs[1:], "finger", ("ungloved", "gloved")).items()
            if k != "frequency_hz"
        },
    }
    report.figure(
        "fig_4_3_log_axes",
        fig43,
        "Fig. 4.3: (a) palm and (b) finger transmissibility with and without the glove for different "
        "glove masses (m_g4 at the palm, m_g3 at the fingers), logarithmic axes.",
        data43,
    )
    report.figure(
        "fig_4_4_palm_relative",
        plot_sweeps(palm, "palm", "relative", title="Relative palm transmissibility"),
        "Fig. 4.4: relative palm transmissibility T_p for (a) m_g6, (b) m_g4, (c) m_g2, (d) c_7, (e) k_7.",
        _sweep_data(palm, "palm", ("relative",)),
    )
    report.figure(
        "fig_4_5_finger_relative",
        plot_sweeps(finger, "finger", "relative", title="Relative finger transmissibility"),
        "Fig. 4.5: relative finger transmissibility T_f for (a) m_g5, (b) m_g3, (c) m_g1, (d) c_6, (e) k_6.",
        _sweep_data(finger, "finger", ("relative",)),
    )
    thesis_claims.parametric_claims(
        book, {r.label: r for r in palm}, {r.label: r for r in finger}, {r.label: r for r in logs}
    )
    for name, stated in thesis_claims.STATED_CROSSOVERS_HZ.items():
        site = "palm" if name in PALM_SIDE else "finger"
        comparison.add(
            "Sec. 4.2 trend boundaries",
            f"trend boundary of {name} (T_{site[0]} turns from falling to "
            f"rising with {name} at the preset) (Hz)",
            stated,
            _trend_boundary(name, site, stated),
            tolerance=0.02,
            note="the zero of dT/dp at the preset (Table 4.1)",
        )
    tick(5, steps, "parametric study")

    # -- Figs. 4.6-4.7 ----------------------------------------------------------
    from .plotting import plot_damping

    report.heading("Damping study (Figs. 4.6-4.7)")
    grid = np.geomspace(1e-2, 1e5, 150 if quick else 400)
    named = []
    all_studies = {}
    for site, number in (("finger", "4.6"), ("palm", "4.7")):
        studies = [damping_study(p, site, grid) for p in ("c_4", "c_6", "c_7")]
        all_studies.update({(site, d.parameter): d for d in studies})
        data = {"damping_N_s_m": grid}
        for d in studies:
            data[f"{d.parameter}_T_{site}_at_f_A"], data[f"{d.parameter}_T_{site}_at_f_I"] = d.T_A, d.T_I
            named.append(
                [
                    site,
                    d.parameter,
                    d.minima["f_A"],
                    d.minima["f_I"],
                    ", ".join(f"{c:.4g}" for c in d.crossings) or "none",
                ]
            )
        f_A, f_I = studies[0].f_A_hz, studies[0].f_I_hz
        report.figure(
            f"fig_{number.replace('.', '_')}_damping_{site}",
            plot_damping(studies, f"Relative {site} transmissibility at f_A and f_I"),
            f"Fig. {number}: relative {site} transmissibility at f_A = {f_A:g} Hz (amplification) and "
            f"f_I = {f_I:g} Hz (isolation) against (a) c_4, (b) c_6, (c) c_7; triangles mark minima, "
            "dotted lines the crossings.",
            data,
        )
    report.table(
        ["site", "damping", "minimum at f_A (N s/m)", "minimum at f_I (N s/m)", "crossings T(f_A) = T(f_I)"],
        named,
        caption="The numbers the text names: c_6* (finger minimum), c_7* (palm minimum), c_4* "
        "(where the finger's f_A curve crosses below the f_I curve, and back). '-' is no interior minimum.",
    )
    thesis_claims.damping_claims(book, all_studies)
    tick(6, steps, "damping study")

    # -- Figs. 5.2-5.3 ----------------------------------------------------------
    from .plotting import plot_curves

    report.heading("1-DOF approximations (Sec. 5.1, Figs. 5.2-5.3)")
    report.text(
        "Main masses (not stated in the thesis): finger "
        + " + ".join(ONE_DOF_MASSES["finger"][0])
        + " on (k_6, c_6); palm "
        + " + ".join(ONE_DOF_MASSES["palm"][0])
        + " on (k_7, c_7): the tissue "
        "and glove masses the suspension touches, base-excited by the handle. Whether each follows the "
        "6-DOF model over 400-1250 Hz, as Sec. 5.1 says of the palm, is checked in claims.csv (Fig. 5.2)."
    )
    f_one = np.geomspace(1.0, 1250.0, n_f)
    mdof = transmissibility(GEL_GLOVE, f_one)
    one = {site: one_dof(site, f_one) for site in ("finger", "palm")}
    report.figure(
        "fig_5_2_one_dof",
        plot_curves(
            [
                {
                    "x": f_one,
                    "lines": {"MDOF relative T_f": mdof.finger.relative, "1-DOF": one["finger"]},
                    "logx": True,
                    "logy": True,
                    "xlabel": "frequency f (Hz)",
                    "ylabel": "relative finger transmissibility T_f (-)",
                    "title": "(a) finger",
                },
                {
                    "x": f_one,
                    "lines": {"MDOF relative T_p": mdof.palm.relative, "1-DOF": one["palm"]},
                    "logx": True,
                    "logy": True,
                    "xlabel": "frequency f (Hz)",
                    "ylabel": "relative palm transmissibility T_p (-)",
                    "title": "(b) palm",
                },
            ],
            "1-DOF approximation against the 6-DOF model",
        ),
        "Fig. 5.2: relative (a) finger and (b) palm transmissibility of the gloved hand-arm model and of its "
        "1-DOF approximations.",
        {
            "frequency_hz": f_one,
            "finger_mdof": mdof.finger.relative,
            "finger_one_dof": one["finger"],
            "palm_mdof": mdof.palm.relative,
            "palm_one_dof": one["palm"],
        },
    )
    f_high = np.geomspace(200.0, 1250.0, n_f)
    k7 = np.geomspace(1e5, 1e6, 5)
    c7 = np.linspace(10.0, 200.0, 5)
    tk = one_dof("palm", f_high, GEL_GLOVE.replace(k_7=k7))
    tc = one_dof("palm", f_high, GEL_GLOVE.replace(c_7=c7))
    report.figure(
        "fig_5_3_one_dof_sweep",
        plot_curves(
            [
                {
                    "x": f_high,
                    "lines": {f"k_7 = {k:.3g} N/m": row for k, row in zip(k7, tk)},
                    "logx": True,
                    "logy": True,
                    "colormap": "viridis",
                    "xlabel": "frequency f (Hz)",
                    "ylabel": "1-DOF palm transmissibility (-)",
                    "title": "(a) varying k_7",
                },
                {
                    "x": f_high,
                    "lines": {f"c_7 = {c:.3g} N s/m": row for c, row in zip(c7, tc)},
                    "logx": True,
                    "logy": True,
                    "colormap": "viridis",
                    "xlabel": "frequency f (Hz)",
                    "ylabel": "1-DOF palm transmissibility (-)",
                    "title": "(b) varying c_7",
                },
            ],
            "1-DOF palm model over the high range",
        ),
        "Fig. 5.3: transmissibility of the palm's 1-DOF model over 200-1250 Hz for (a) k_7 and (b) c_7 across "
        "their optimization bounds. Sec. 5.1 says the smallest values transmit least; claims.csv (Fig. 5.3) "
        "says where that holds.",
        {
            "frequency_hz": f_high,
            **{f"k_7={k:.6g}": row for k, row in zip(k7, tk)},
            **{f"c_7={c:.6g}": row for c, row in zip(c7, tc)},
        },
    )
    thesis_claims.one_dof_claims(book, f_one, mdof, one, f_high, k7, tk, c7, tc)
    tick(7, steps, "1-DOF approximations")

    # -- Fig. 5.8 ---------------------------------------------------------------
    report.heading("Frequency weighting W_h (Fig. 5.8)")
    table_a2 = {int(k): v for k, v in values["iso_5349_1_table_A2_Wh"].items()}
    f_w = np.geomspace(1.0, 5000.0, n_f)
    bands = np.array(sorted(table_a2))
    report.figure(
        "fig_5_8_wh",
        plot_curves(
            [
                {
                    "x": f_w,
                    "lines": {"ISO 8041 filter formula": wh_weighting(f_w)},
                    "points": {"ISO 5349-1 Table A.2": (band_centre_hz(bands), [table_a2[b] for b in bands])},
                    "logx": True,
                    "logy": True,
                    "xlabel": "frequency f (Hz)",
                    "ylabel": "weighting factor W_h (-)",
                    "title": "hand-arm frequency weighting",
                }
            ]
        ),
        "Fig. 5.8: hand-arm frequency weighting W_h as defined in ISO 5349-1:2001, formula and Table A.2.",
        {"frequency_hz": f_w, "W_h": wh_weighting(f_w)},
    )
    for b in bands:
        comparison.add(
            "Fig. 5.8 frequency weighting",
            f"W_h band {b} ({band_centre_hz(b):.4g} Hz)",
            table_a2[b],
            float(wh_weighting(band_centre_hz(b))),
            tolerance=5e-3,
            source="ISO 5349-1 Table A.2",
            note="ISO 8041 filter at the exact centre 10^(n/10) Hz; the table prints three digits",
        )
    thesis_claims.wh_claim(
        book,
        {int(b): table_a2[b] for b in bands},
        {int(b): float(wh_weighting(band_centre_hz(b))) for b in bands},
    )
    tick(8, steps, "W_h")

    # -- optimization -----------------------------------------------------------
    from .plotting import plot_pareto_front, plot_relative_comparison

    report.heading("Multi-objective optimization (Sec. 5.2, Tables 5.1-5.3, Figs. 5.4-5.7)")
    settings = OptimizationSettings(pop_size=40, n_generations=60) if quick else OptimizationSettings()
    report.text(
        f"pymoo NSGA-II, population {settings.pop_size}, {settings.n_generations} generations, seed "
        f"{settings.seed}; the nine variables and bounds of Sec. 5.2, every other parameter at Table 4.1. "
        "Set 1 is the least T_pw, Set 3 the least T_fw, Set 2 the point nearest the ideal point after "
        "normalising both objectives over the front. `excess` is how much worse than the thesis's set "
        "(as avglove evaluates it) the best front point is, in its worse objective."
    )
    figure_numbers = {"low": "5.5", "medium": "5.6", "high": "5.7"}
    table_numbers = {"low": "5.1", "medium": "5.2", "high": "5.3"}
    seeds = (1, 2, 3, 4, 5)  # seed 1 for the tables and figures, all five for the convergence study
    jobs = [
        ("weighted", name, dataclasses.replace(settings, seed=seed), True)
        for name in RANGES
        for seed in seeds
    ]
    jobs += [("vpa", name, settings, False) for name in RANGES]
    finished = iter(run_many(jobs))  # independent seeded runs, on every core
    runs: dict[str, dict[int, Any]] = {name: {seed: next(finished) for seed in seeds} for name in RANGES}
    vpa_runs = {name: next(finished) for name in RANGES}
    for name in RANGES:
        result = runs[name][settings.seed]
        thesis_sets = compare_with_thesis(result)
        report.figure(
            f"fig_5_4_front_{name}",
            plot_pareto_front(result, thesis_sets),
            f"Fig. 5.4 ({name} range): Pareto front of T_pw and T_fw with avglove's Sets 1-3 and the "
            f"thesis's (Table {table_numbers[name]}).",
            result.columns(),
        )
        lo, hi = band_centre_hz(result.bands[[0, -1]]) * 10 ** np.array([-0.05, 0.05])
        f = np.geomspace(1.0, 1250.0, 2 * n_f)
        curves = {
            "gel-filled glove (Table 4.1)": transmissibility(GEL_GLOVE, f),
            "optimized glove (avglove Set 2)": transmissibility(result.set_design("set2"), f),
        }
        report.figure(
            f"fig_{figure_numbers[name].replace('.', '_')}_optimized_{name}",
            plot_relative_comparison(curves, band_hz=(lo, hi), title=f"Optimized glove, {name} range"),
            f"Fig. {figure_numbers[name]}: relative (a) finger and (b) palm transmissibility of the "
            f"optimized glove (Set 2) and the gel glove over 1-1250 Hz, the {name} range (its band edges) "
            "shaded: what the glove does outside the band it was optimized for is in view.",
            {
                "frequency_hz": f,
                **{
                    f"{site}_{label.split(' (')[0].replace(' ', '_')}": r.site(site).relative
                    for label, r in curves.items()
                    for site in ("palm", "finger")
                },
            },
        )
        in_band = np.geomspace(*band_centre_hz(result.bands[[0, -1]]), n_f)
        thesis_claims.optimization_claims(
            book,
            name,
            f"Fig. {figure_numbers[name]}",
            result,
            weighted_transmissibility(GEL_GLOVE, name),
            weighted_transmissibility(result.set_design("set2"), name),
            {
                "frequency_hz": in_band,
                "gel": transmissibility(GEL_GLOVE, in_band),
                "set2": transmissibility(result.set_design("set2"), in_band),
            },
        )
        rows = []
        for set_name in ("set1", "set2", "set3"):
            params, tabulated = table_set(name, set_name)
            entry = thesis_sets[set_name]
            ours = result.set_parameters(set_name)
            i = result.sets[set_name]
            rows.append(
                [f"thesis {set_name}", *params.values(), tabulated["T_pw"], tabulated["T_fw"], "", ""]
            )
            rows.append(
                [
                    "  avglove at thesis parameters",
                    *["" for _ in params],
                    entry["avglove"]["T_pw"],
                    entry["avglove"]["T_fw"],
                    entry["excess"],
                    "yes" if entry["within_0.1%"] else "no",
                ]
            )
            rows.append([f"avglove {set_name}", *ours.values(), result.F[i, 0], result.F[i, 1], "", ""])
            section = f"Table {table_numbers[name]} ({name} range)"
            for j, objective in enumerate(("T_pw", "T_fw")):
                comparison.add(
                    section,
                    f"Table {table_numbers[name]} {set_name} {objective} (avglove at tabulated parameters)",
                    tabulated[objective],
                    entry["avglove"][objective],
                    tolerance=5e-3,
                    note="the same design: what remains is the rounding of the printed parameters",
                )
                ours_F = float(result.F[i, j])
                comparison.add(
                    section,
                    f"Table {table_numbers[name]} {set_name} {objective} (avglove front, its {set_name})",
                    tabulated[objective],
                    ours_F,
                    tolerance=1e-3,
                    note="avglove's own set on its front"
                    + (
                        f": lower (better) than the thesis's by {1 - ours_F / tabulated[objective]:.2%}, "
                        "its front reaches further"
                        if ours_F < tabulated[objective]
                        else ""
                    ),
                )
            X = np.array([[ours[v] for v in result.space.names]])
            change = insensitive_variables(
                X[0],
                result.space.names,
                result.space.lower,
                result.space.upper,
                GloveProblem(name).evaluate_designs,
            )
            for variable, value in params.items():
                free = change[variable] < 1e-3
                comparison.add(
                    section,
                    f"Table {table_numbers[name]} {set_name} {variable} (avglove front, its {set_name})",
                    value,
                    ours[variable],
                    tolerance=0.01,
                    status="insensitive" if free else None,
                    note=f"objectives change by {change[variable]:.2%} across {variable}'s bounds",
                )
        report.table(
            ["row", *result.space.names, "T_pw", "T_fw", "excess", "within 0.1%"],
            rows,
            caption=f"Table {table_numbers[name]} ({name} range, bands {result.bands[0]}-{result.bands[-1]}): "
            f"front of {len(result.F)} points, hypervolume {result.hypervolume:.6g} from "
            f"{result.reference_point}.",
        )
    report.heading("Convergence of NSGA-II: five seeds per range")
    generations = np.arange(1, settings.n_generations + 1)
    data_c: dict[str, np.ndarray] = {"generation": generations}
    panels, spread_rows = [], []
    for name in RANGES:
        for seed in seeds:
            data_c[f"{name}_seed{seed}"] = runs[name][seed].hypervolume_history
        panels.append(
            {
                "x": generations,
                "lines": {f"seed {s_}": runs[name][s_].hypervolume_history for s_ in seeds},
                "xlabel": "generation",
                "ylabel": f"hypervolume from {runs[name][1].reference_point}",
                "title": f"{name} range",
                "colormap": "viridis",
            }
        )
        for set_name in ("set1", "set2", "set3"):
            F = np.array([r.F[r.sets[set_name]] for r in runs[name].values()])
            spread_rows.append(
                [
                    name,
                    set_name,
                    f"{F[:, 0].min():.5f}-{F[:, 0].max():.5f}",
                    f"{np.ptp(F[:, 0]) / F[:, 0].min():.3%}",
                    f"{F[:, 1].min():.5f}-{F[:, 1].max():.5f}",
                    f"{np.ptp(F[:, 1]) / F[:, 1].min():.3%}",
                ]
            )
        finals = np.array([r.hypervolume for r in runs[name].values()])
        spread_rows.append(
            [
                name,
                "hypervolume",
                f"{finals.min():.6g}-{finals.max():.6g}",
                f"{np.ptp(finals) / finals.max():.3%}",
                "",
                "",
            ]
        )
    report.figure(
        "fig_5_4_convergence",
        plot_curves(panels, "Hypervolume of the archive against generations"),
        f"Hypervolume of avglove's archive front after each generation for seeds {seeds[0]}-{seeds[-1]} "
        f"(population {settings.pop_size}, {settings.n_generations} generations), per range, from the "
        "reference points of the tables above (each bounds its front).",
        data_c,
    )
    report.table(
        ["range", "set", "T_pw over seeds", "spread", "T_fw over seeds", "spread"],
        spread_rows,
        caption="Sets 1-3 and the final hypervolume over seeds 1-5: how much of a set's value is the seed.",
    )
    from .studies.tradeoffs import trade_offs

    report.heading("What the optimized gloves cost outside their band")
    costs = trade_offs()
    costs.to_csv(out / "tradeoffs.csv")
    report.table(
        [
            "glove",
            "largest T_p (Hz)",
            "largest T_f (Hz)",
            "low T_pw / T_fw",
            "medium T_pw / T_fw",
            "high T_pw / T_fw",
        ],
        [
            [
                r["glove"],
                f"{r['max_T_p']:.3f} ({r['max_T_p_at_hz']:.4g})",
                f"{r['max_T_f']:.3f} ({r['max_T_f_at_hz']:.4g})",
                *(f"{r[f'{n}_T_pw']:.4f} / {r[f'{n}_T_fw']:.4f}" for n in RANGES),
            ]
            for r in costs.rows
        ],
        caption="The nine sets of Tables 5.1-5.3 (tabulated parameters) and the gel glove: the largest "
        "relative palm and finger transmissibility over 4-1250 Hz (4,000 log-spaced frequencies) and where, "
        "and T_pw / T_fw in every range. Steering-wheel vibration lies mostly below 100 Hz. Also in "
        "tradeoffs.csv.",
    )
    tick(9, steps, "optimization")

    # -- Chapter 6: absorbers ---------------------------------------------------
    from .core.absorber import AbsorberParameters, with_absorber
    from .metrics.balanced import level_transmissibility
    from .plotting import plot_absorber
    from .solvers.nonlinear import balance_response
    from .studies.absorber import EU_ACTION_VALUE_M_S2, MIN_DAMPING_RATIO, absorber_benefit

    report.heading("Beyond the thesis: vibration absorbers on the steering wheel (Chapter 6)")
    absorber_settings = (
        OptimizationSettings(pop_size=30, n_generations=30)
        if quick
        else OptimizationSettings(pop_size=60, n_generations=100)
    )
    report.text(
        "A tuned absorber (mass m_a on k_a, c_a, optionally with an inerter b_a and a cubic spring k_nl) on the "
        f"handle. NSGA-II (population {absorber_settings.pop_size}, {absorber_settings.n_generations} "
        "generations) designs the absorber alone, with the gel glove, and jointly with the nine glove "
        "variables; the absorber mass is bounded by 10% of m_H. The reference stays the bare hand on the bare "
        "wheel, so T counts glove and absorber together."
    )
    rows = []
    designs = []
    for name in RANGES:
        benefit = absorber_benefit(name, absorber_settings)
        reference = REFERENCE_POINTS[name]
        for route in benefit.rows():
            hv = route[-1]
            rows.append(
                [name, *route[:-1], f"{hv:.6g}" if hv > 0 else f"0: the front lies beyond {reference}"]
            )
        rows.append(
            [
                name,
                "gain of the absorber beyond the optimized glove",
                benefit.gain["T_pw"],
                benefit.gain["T_fw"],
                "",
                "",
                "",
            ]
        )
        rows.append(
            [
                name,
                "gain of the absorber beyond the glove optimized with its mass rigid",
                benefit.gain_beyond_rigid_mass["T_pw"],
                benefit.gain_beyond_rigid_mass["T_fw"],
                "",
                "",
                "",
            ]
        )
        designs.append([name, *_absorber_design_row(benefit)])
    report.table(
        ["range", "design", "least T_pw", "least T_fw", "Set 2 T_pw", "Set 2 T_fw", "hypervolume"],
        rows,
        caption="The absorber's benefit per range: least objectives on each front; 'gain' is the relative "
        "lowering of the least T_pw and T_fw by adding the absorber to the optimized glove; the rigid-mass "
        "route bolts the absorber's mass budget (10% of m_H) rigidly onto the handle and optimizes the glove "
        "with it, so the last gain is what the absorber's tuning adds beyond its mass. Hypervolumes "
        "are from the range's reference point; a front that the point does not bound has none. The "
        f"absorber's damping ratio is bounded below by {MIN_DAMPING_RATIO:g}, what an elastomer or a fluid "
        "damper reaches.",
    )
    report.table(
        [
            "range",
            "f_a (Hz)",
            "m_a / m_H",
            "zeta_a",
            "largest stroke (mm)",
            "at (Hz)",
            "static deflection (mm)",
        ],
        designs,
        caption="What it takes to build the joint front's Set 2 absorber: its stroke (relative displacement "
        "amplitude to the handle) with each band of the range alone at the EU exposure action value, "
        f"{EU_ACTION_VALUE_M_S2:g} m/s^2 W_h-weighted at the handle, and its spring's sag under its weight. "
        + _bound_note(designs),
    )
    absorber = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.05, b_a=0.05 * GEL_GLOVE.m_H, k_nl=1e8)
    values_a = {**GEL_GLOVE.as_dict(), **absorber.as_dict()}
    f_a = np.geomspace(1.0, 1250.0, n_f)
    linear_model = with_absorber(GLOVED, "tva-inerter")
    nonlinear_model = with_absorber(GLOVED, "nltva-inerter")
    curves_a = {
        "gel glove": transmissibility(GEL_GLOVE, f_a),
        "gel glove + absorber (10 Hz, mu = 0.05, inerter 0.05 m_H)": transmissibility(
            values_a, f_a, model=linear_model
        ),
    }
    levels = (0.002, 0.005, 0.01)
    responses = {z: balance_response(nonlinear_model, values_a, 4.0, 40.0, z) for z in levels}
    data_a = {
        "frequency_hz": f_a,
        **{
            f"{site}_relative_{i}": c.site(site).relative
            for i, c in enumerate(curves_a.values())
            for site in ("palm", "finger")
        },
    }
    report.figure(
        "fig_6_absorber",
        plot_absorber(curves_a, responses),
        "Chapter 6 (future work): relative (a) palm and (b) finger transmissibility with and without a "
        "tuned absorber-inerter on the handle; (c) the same absorber with a cubic spring (k_nl = 1e8 "
        "N/m^3): multi-harmonic balance with arclength continuation at three base amplitudes, Floquet "
        "stability (dashed: unstable), folds marked. "
        + " ".join(
            f"Z0 = {z:g} m: H = {r.harmonics}, folds at {', '.join(f'{f:.4g}' for f in r.folds_hz) or 'none'}"
            f" Hz; {r.end_state}."
            for z, r in responses.items()
        ),
        data_a,
    )
    level_rows = []
    for name in RANGES:
        linear = weighted_transmissibility(values_a, name, model=linear_model)
        for z in levels:
            level = level_transmissibility(values_a, name, z, nonlinear_model)
            v = {k: "-" if x is None else x for k, x in level.values.items()}
            level_rows.append(
                [
                    name,
                    z,
                    linear.T_pw,
                    v["T_pw"],
                    v["T_pw_upper"],
                    v["T_pw_with_harmonics"],
                    linear.T_fw,
                    v["T_fw"],
                    v["T_fw_upper"],
                    ", ".join(map(str, level.multi_valued_bands)) or "-",
                    float(np.max(level.spring_stroke_m["upper"])) * 1e3,
                ]
            )
    report.table(
        [
            "range",
            "Z0 (m)",
            "T_pw linear",
            "T_pw",
            "T_pw upper",
            "T_pw + harmonics",
            "T_fw linear",
            "T_fw",
            "T_fw upper",
            "bands with two",
            "largest stroke (mm)",
        ],
        level_rows,
        caption="The nonlinear absorber-inerter of the figure, level by level: each band centre excited at "
        "base amplitude Z0, the balanced response's fundamental of the stable solution of least response "
        "(T) and of largest (upper) where a band has two, every harmonic added at its own W_h weight "
        "(+ harmonics), beside the linearised absorber (k_nl = 0). The stroke is the cubic spring's largest "
        "relative displacement over the period, of the upper solution, at any band of the range.",
    )

    # -- beyond the thesis: vibration power absorption ----------------------------
    _power_section(report, runs, vpa_runs, settings)
    _sensitivity_section(report, quick)
    _fit_section(report, quick)
    tick(10, steps, "vibration power and sensitivity")

    # -- screening and comparison -------------------------------------------------
    report.heading("ISO 10819 screening estimate")
    screen = screening_estimate(GEL_GLOVE)
    report.table(
        ["form", "medium (25-200 Hz)", "high (200-1250 Hz)", "verdict"],
        [
            [c.label, c.medium, c.high, "pass" if c.passed else "fail"]
            for c in (screen.weighted, screen.band_mean)
        ],
        caption="The gel glove of Table 4.1, a model-based estimate, not a certification. Both forms use the "
        "limits the thesis quotes (Sec. 2.3), 0.90 over the medium and 0.60 over the high range, over "
        "bands 14-23 (25-200 Hz) and 23-31 (200-1250 Hz), the ranges and limits of ISO 10819:2013. The "
        "weighted form is the thesis's (W_h-weighted ratios, Eqs. 5.1-5.3, in the style of the 1996 "
        "edition's spectra M and H); the band-mean form is the 2013 edition's unweighted band mean.",
    )
    report.heading("Every statement of the thesis's text about its figures, checked")
    book.write(out / "claims.csv")
    report.table(
        ["figure", "claim", "holds", "evidence"],
        [[c.figure, c.claim, "yes" if c.holds else "no", c.evidence] for c in book.claims],
        caption=f"Also in claims.csv. Rules (avglove.studies.claims): a trend holds at "
        f"{thesis_claims.TREND_SHARE:.0%} or more of an interval's frequency points, 'no trend' below "
        f"{thesis_claims.NO_TREND_SHARE:.0%} monotone, 'no significant effect' within "
        f"{thesis_claims.NEGLIGIBLE:.0%}, 'fairly follows' within {thesis_claims.FAIR:.0%}.",
    )
    summary = Report(report.title, out)
    disagree = book.disagreements
    summary.heading("Summary")
    tabulated = [r for r in comparison.rows if "tabulated parameters" in r["quantity"]]
    worst_table = max(abs(r["rel_diff"]) for r in tabulated)
    counts = comparison.counts()
    summary.text(
        f"**What reproduces.** The {len(tabulated)} objectives of Tables 5.1-5.3, evaluated at the "
        f"tabulated parameters, agree within {worst_table:.3%} (largest |rel_diff|). Of the "
        f"{len(comparison.rows)} numbers the thesis states that avglove computes (comparison.csv): "
        + ", ".join(f"{v} {k}" for k, v in counts.items() if v)
        + "."
    )
    summary.text(
        f"**What disagrees.** Of the thesis's {len(book.claims)} statements about its figures that avglove "
        f"checks, **{len(book.claims) - len(disagree)} hold** and **{len(disagree)} do not** for the model "
        "(claims.csv, and the next section)."
    )
    summary.text(
        "**Beyond the thesis.** The checks of its text (claims.csv); NSGA-II's convergence over five seeds; "
        "what each optimized glove does outside its band (tradeoffs.csv); vibration absorbers on the "
        "steering wheel (its Chapter 6), with their stability, stroke and what they add beyond their mass; "
        "where the vibration power goes, and gloves optimized for it; which glove parameters matter "
        "across the whole design space (Sobol indices); a glove model identified from a measured "
        "transmissibility and predicted on the wheel."
    )
    summary.heading("Where the model and the thesis's text disagree")
    summary.table(
        ["figure", "the thesis's text (in short)", "the model gives"],
        [[c.figure, c.claim, c.evidence] for c in disagree],
        caption="Generated from claims.csv: every statement that does not hold for the model, with the "
        "number that decides it. The figures below show the same data.",
    )
    report.blocks[summary_at:summary_at] = summary.blocks
    report.heading("Every number the thesis states, against avglove")
    comparison.write(out / "comparison.csv")
    counts = comparison.counts()
    report.text(
        "Status counts: " + ", ".join(f"{k} {v}" for k, v in counts.items()) + ". Within each section the "
        "rows that disagree come first. Statuses (avglove.studies.comparison): agrees within the tolerance; "
        "thesis rounding; insensitive (the objectives change by less than 0.1% across the parameter's "
        "bounds, measured); documented choice; disagrees."
    )
    for section, rows in comparison.grouped():
        report.table(
            ["quantity", "source", "reference", "avglove", "rel. diff", "tolerance", "status", "note"],
            [
                [
                    r["quantity"],
                    r["source"],
                    r["reference"],
                    r["avglove"],
                    f"{r['rel_diff']:+.3%}" if np.isfinite(r["rel_diff"]) else "- (reference 0)",
                    f"{r['tolerance']:.1%}",
                    r["status"],
                    r["note"],
                ]
                for r in rows
            ],
            caption=section,
        )
    report.write()
    tick(11, steps, "report")
    return ReproduceResult(
        out=out, figures=tuple(report.figures()), comparison=comparison.rows, claims=book.claims
    )


def _power_section(
    report: Report, runs: dict[str, dict[int, Any]], vpa_runs: dict[str, Any], settings: Any
) -> None:
    """Where the vibration power goes (bare hand, gel glove, Set 2 of each range) and the VPA-optimized gloves."""
    from .cli.power import settings_of
    from .metrics.power import DEFAULT_GROUPS, damper_power, vibration_power, vpa_transmissibility
    from .plotting import plot_power_shares

    conventions = settings_of("flat")
    report.heading("Beyond the thesis: where the vibration power goes")
    report.text(
        "Each damper dissipates the mean power 0.5 c omega^2 |X_a - X_b|^2; the dampers are grouped into "
        + "; ".join(
            f"{name} ({', '.join(symbols)})" for name, symbols in DEFAULT_GROUPS.items() if name != "absorber"
        )
        + f". Unit: {conventions['unit']}. Spectrum: 1 m/s^2 rms in every one-third-octave band ('flat'); a band "
        f"then carries {conventions['band_power'].split(' in W')[0]}. The VPA-based transmissibility of a "
        "substructure is its gloved over its ungloved power over a range's bands (after Dong et al., Vibration "
        "4(1), 2021). The input power of the base equals the dampers' sum (tested to 1e-10)."
    )
    bands = (6, 31)
    f = band_centre_hz(np.arange(bands[0], bands[1] + 1))
    gloves = {
        "bare hand": None,
        "gel glove": GEL_GLOVE,
        **{f"Set 2, {name} range": runs[name][1].set_design("set2") for name in RANGES},
    }
    panels, rows = [], []
    data: dict[str, np.ndarray] = {"band_hz": f}
    hand = ("fingers", "palm", "arm", "glove")
    for label, params in gloves.items():
        values = (GEL_GLOVE if params is None else params).as_dict()
        power = damper_power(values, f, UNGLOVED if params is None else GLOVED)
        groups = {
            name: 2 * power.of(symbols)[0]
            for name, symbols in DEFAULT_GROUPS.items()
            if power.of(symbols) is not None
        }
        total = 2 * power.input[0]
        for name, p in groups.items():
            data[f"{label}: {name} (W)"] = p
        absorbed = {g: groups[g] for g in hand if g in groups}
        panels.append(
            {
                "band_hz": f,
                "power": absorbed,
                "title": f"{label}: {np.sum(list(absorbed.values())):.3g} W in the hand-arm"
                + (" and glove" if "glove" in absorbed else ""),
            }
        )
        rows.append(
            [
                label,
                f"{np.sum(total):.4g}",
                f"{100 * np.sum(groups['pad']) / np.sum(total):.1f}%",
                *(f"{np.sum(groups[g]):.3g}" if g in groups else "-" for g in hand),
            ]
        )
    report.figure(
        "fig_vpa_shares",
        plot_power_shares(
            panels, "Where the vibration power absorbed by the hand-arm system and the glove goes, per band"
        ),
        "Share of each band's power absorbed by the fingers, the palm, the arm and the glove (the steering "
        "column pad's, most of the input, is in the table), 4-1250 Hz at 1 m/s^2 rms per band, for the "
        "bare hand, the gel glove and the weighted-transmissibility Set 2 of each range. Data (every group, "
        "the pad's included) in W.",
        data,
    )
    report.table(
        ["hand", "input (W)", "pad's share", "fingers (W)", "palm (W)", "arm (W)", "glove (W)"],
        rows,
        caption="Power over bands 6-31 (4-1250 Hz, flat spectrum): the input, the share the steering column "
        "pad absorbs, and the power each part of the hand-arm system and the glove absorbs.",
    )
    compare_rows = []
    for name in RANGES:
        vpa_run = vpa_runs[name]
        for label, result in (("T_pw, T_fw front", runs[name][1]), ("VPA front", vpa_run)):
            design = result.set_design("set2")
            w = weighted_transmissibility(design, name)
            t = vpa_transmissibility(vibration_power(design, bands=name), "flat", name)["groups"]
            compare_rows.append(
                [
                    name,
                    f"Set 2 of the {label} ({len(result.F)} points)",
                    w.T_pw,
                    w.T_fw,
                    t["palm"]["transmissibility"],
                    t["fingers"]["transmissibility"],
                ]
            )
        gel = vpa_transmissibility(vibration_power(GEL_GLOVE, bands=name), "flat", name)["groups"]
        w = weighted_transmissibility(GEL_GLOVE, name)
        compare_rows.append(
            [
                name,
                "gel glove",
                w.T_pw,
                w.T_fw,
                gel["palm"]["transmissibility"],
                gel["fingers"]["transmissibility"],
            ]
        )
    report.table(
        ["range", "glove", "T_pw", "T_fw", "VPA palm", "VPA fingers"],
        compare_rows,
        caption=f"optimize --objectives vpa (population {settings.pop_size}, {settings.n_generations} "
        "generations, seed 1) against the default objectives: each front's Set 2 evaluated in both pairs of "
        "objectives. VPA columns: gloved over ungloved power of the substructure over the range's bands, "
        "flat spectrum; below 1 the glove lowers the power the substructure absorbs.",
    )


IMPORTANT_ST = 0.05
"""A total Sobol index from which the report calls a parameter important."""
IMPORTANT_OAT = 0.01
"""A one-at-a-time change (relative, across the bounds, around the gel glove) from which it does."""


def _sensitivity_section(report: Report, quick: bool) -> None:
    """Sobol indices over the design space of Sec. 5.2 beside the one-at-a-time study, compared in words."""
    from .metrics.designs import evaluate_designs
    from .plotting import plot_sobol, plot_sobol_heatmap
    from .studies.comparison import one_at_a_time_changes
    from .studies.sensitivity import DEFAULT_TOLERANCE, MAX_SAMPLES, glove_sensitivity

    most = 2048 if quick else MAX_SAMPLES
    rng = np.random.default_rng(1)
    results = {name: glove_sensitivity(name, rng=rng, max_samples=most) for name in RANGES}
    report.heading("Beyond the thesis: which glove parameters matter across the design space")
    report.text(
        "Sobol indices (SALib: Saltelli's Sobol sequence, seed 1, 95% bootstrap intervals) of T_pw and T_fw over "
        "the design space of Sec. 5.2, m_g3 uniform and stiffness and damping log-uniform within their bounds. "
        "The first-order index S1 is the share of an objective's variance a parameter explains alone, the total "
        "index ST with all its interactions. The base sample N was doubled until every ST_conf was below "
        f"{DEFAULT_TOLERANCE:g} or N reached {most}: "
        + "; ".join(
            f"{name} N = {r.samples} ({'converged' if r.converged else 'largest ST_conf '}"
            f"{'' if r.converged else f'{r.history[-1][1]:.3f}'})"
            for name, r in results.items()
        )
        + "."
    )
    data: dict[str, Any] = {"variable": np.array(next(iter(results.values())).names)}
    for name, r in results.items():
        for output, values in r.indices.items():
            for key in ("S1", "S1_conf", "ST", "ST_conf"):
                data[f"{name}_{output}_{key}"] = values[key]
    report.figure(
        "fig_sobol",
        plot_sobol(results, "Sobol indices of T_pw and T_fw (95% intervals)"),
        "First-order and total Sobol indices of T_pw and T_fw per range over the design space of Sec. 5.2.",
        data,
    )
    report.figure(
        "fig_sobol_heatmap",
        plot_sobol_heatmap(results),
        "The total indices ST across ranges and objectives.",
        {key: value for key, value in data.items() if key == "variable" or key.endswith("_ST")},
    )
    space = DesignSpace.thesis()
    X = np.clip([GEL_GLOVE[n] for n in space.names], space.lower, space.upper)
    rows = []
    for name, r in results.items():
        changes = one_at_a_time_changes(
            X,
            space.names,
            space.lower,
            space.upper,
            lambda Y, name=name: evaluate_designs(Y, space.names, name).F,
        )
        for j, output in enumerate(("T_pw", "T_fw")):
            ST = r.indices[output]["ST"]
            oat = {n: float(change[j]) for n, change in changes.items()}
            sobol_set = {n for n, v in zip(r.names, ST) if v >= IMPORTANT_ST}
            oat_set = {n for n, v in oat.items() if v >= IMPORTANT_OAT}
            order = list(space.names)
            rows.append(
                [
                    name,
                    output,
                    _names(sobol_set & oat_set, order),
                    _names(sobol_set - oat_set, order),
                    _names(oat_set - sobol_set, order),
                    _names(set(order) - sobol_set - oat_set, order),
                ]
            )
    report.table(
        ["range", "objective", "both call important", "only Sobol (ST)", "only one-at-a-time", "neither"],
        rows,
        caption=f"Important: ST >= {IMPORTANT_ST:g}, or a one-at-a-time change of the objective of at least "
        f"{IMPORTANT_OAT:.0%} as the parameter spans its bounds (log-uniformly for stiffness and damping) "
        "around the gel glove (its values clipped into the bounds, k_5 = 0 to 1000 N/m). A parameter only "
        "Sobol calls important matters elsewhere in the design space; one only one-at-a-time calls "
        "important matters at the gel glove but little across the space.",
    )


FIT_EXAMPLE = {
    "m_g3": 0.05,
    "k_4": 1500.0,
    "k_5": 1500.0,
    "k_6": 3e5,
    "k_7": 5e5,
    "c_4": 0.01,
    "c_5": 0.01,
    "c_6": 60.0,
    "c_7": 40.0,
}
"""The worked example's "measured" glove: the nine glove variables of Sec. 5.2, inside its bounds."""


def _fit_section(report: Report, quick: bool) -> None:
    """A worked example of ``avglove fit``: a synthetic measured glove, its recovered parameters beside the true."""
    from .metrics.weighting import nominal_band_centre_hz
    from .plotting import plot_fit, plot_prediction
    from .studies.fitting import fit_glove, synthetic_measurement

    true = GEL_GLOVE.replace(**FIT_EXAMPLE)
    bands = np.arange(14, 32)
    data = synthetic_measurement(true, band_centre_hz(bands), noise=0.03, rng=1, std=True)
    bootstrap = 20 if quick else 200
    fit = fit_glove(data, bootstrap=bootstrap, rng=np.random.default_rng(1))
    report.heading("Beyond the thesis: a glove model from a measured transmissibility (avglove fit)")
    report.text(
        "A worked example on a synthetic 'measured' glove: the model's relative T_p and T_f of the gel glove with "
        + ", ".join(f"{k} = {v:g}" for k, v in FIT_EXAMPLE.items())
        + f", in the {bands.size} one-third-octave bands {nominal_band_centre_hz(bands[0]):g}-"
        f"{nominal_band_centre_hz(bands[-1]):g} Hz, times 3% multiplicative noise (seed 1), with std columns. The nine "
        f"glove variables of Sec. 5.2 are fitted (weighted least squares on log10 T, {fit.settings['candidates']} "
        f"Sobol candidates screened, the best {fit.n_starts} refined) with a {bootstrap}-refit residual bootstrap. "
        f"Residual RMS {fit.residual_rms_percent:.2g}%; "
        f"{int(fit.identifiable.sum())} of {len(fit.names)} parameters identified."
    )
    rows = []
    for j, name in enumerate(fit.names):
        value = float(true[name])
        lo, hi = fit.ci95[j]
        rows.append(
            [
                name,
                value,
                float(fit.values[j]),
                f"{lo:.4g}-{hi:.4g}",
                "yes" if lo <= value <= hi else "no",
                "yes" if fit.identifiable[j] else "no",
                fit.reasons[j],
            ]
        )
    report.table(
        ["parameter", "true", "fitted", "95% interval (bootstrap)", "holds the true", "identifiable", "why"],
        rows,
        caption="The recovered parameters beside the true ones. A parameter the data cannot identify "
        "has a wide interval or none worth the name; its fitted value is not a measurement of it.",
    )
    truth = {name: weighted_transmissibility(true, name) for name in RANGES}
    report.table(
        ["range", "T_pw true", "T_pw fitted", "95%", "T_fw true", "T_fw fitted", "95%"],
        [
            [
                name,
                truth[name].T_pw,
                v["T_pw"],
                f"{v['T_pw_ci95'][0]:.4g}-{v['T_pw_ci95'][1]:.4g}",
                truth[name].T_fw,
                v["T_fw"],
                f"{v['T_fw_ci95'][0]:.4g}-{v['T_fw_ci95'][1]:.4g}",
            ]
            for name, v in fit.performance.items()
        ],
        caption="The prediction on the steering wheel: T_pw and T_fw per range of the fitted glove, with 95% "
        "intervals from the bootstrap's parameter sets, beside those of the true glove.",
    )
    columns = fit.columns()
    report.figure(
        "fig_fit",
        plot_fit(fit),
        "The synthetic measurement (95%: 1.96 std) and the fitted curves, and the residuals.",
        columns,
    )
    curves = {"frequency_hz": fit.curves["frequency_hz"]}
    for site in ("palm", "finger"):
        curves[site] = fit.curves[site]
        curves[f"{site}_low"], curves[f"{site}_high"] = fit.curves[f"{site}_ci95"]
    report.figure(
        "fig_fit_prediction",
        plot_prediction(fit),
        "The fitted glove over 1-1250 Hz with its 95% band, "
        "and its T_pw, T_fw per range with their 95% intervals.",
        curves,
    )


def _names(names: set[str], order: list[str]) -> str:
    return ", ".join(n for n in order if n in names) or "-"


def _absorber_design_row(benefit: Any) -> list[Any]:
    """The joint front's Set 2 absorber: tuning, mass ratio, damping ratio, stroke at the action value, sag."""
    design = benefit.joint_set2_design()
    stroke = design["stroke"].to_dict()
    return [
        design["absorber"].f_a_hz,
        design["mass_ratio"],
        design["absorber"].zeta,
        stroke["max_stroke_amplitude_m"] * 1e3,
        stroke["max_at_hz"],
        design["static_deflection_m"] * 1e3,
    ]


def _bound_note(designs: list[list[Any]]) -> str:
    """Which ranges' absorbers sit on the damping ratio's lower bound, in words (from the table's numbers)."""
    from .studies.absorber import MIN_DAMPING_RATIO

    on = [row[0] for row in designs if row[3] <= MIN_DAMPING_RATIO * 1.01]
    if not on:
        return "No absorber sits on the damping bound."
    return (
        f"In the {', '.join(on)} range{'s' if len(on) > 1 else ''} the damping ratio sits on its lower bound "
        f"{MIN_DAMPING_RATIO:g}: the optimizer would take less damping than a damper can give."
    )
