"""Chapter 6 (future work): tuned absorbers on the steering wheel, linear and with a cubic spring."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...core.absorber import with_absorber
from ...core.handarm import GLOVED
from ...core.parameters import GEL_GLOVE
from ...metrics.balanced import BRANCH_MARGIN
from ...metrics.transmissibility import transmissibility, weighted_transmissibility
from ...metrics.weighting import RANGES
from ...optimize.problem import REFERENCE_POINTS
from ...plotting import plot_absorber, plot_attractors
from ...report import compact, spelled
from ...solvers.balance.response import balance_response
from ...studies.absorber import EU_ACTION_VALUE_M_S2, MAX_MASS_RATIO, MIN_DAMPING_RATIO, absorber_benefit
from ...studies.absorber.evaluation import absorber_design, level_by_level
from ..context import Context, Section

FIGURE_ABSORBER = {"mass_ratio": 0.05, "f_a_hz": 10.0, "zeta": 0.05, "inertance_ratio": 0.05, "k_nl": 1e8}
"""The absorber-inerter of the figure: m_a / m_H, tuning (Hz), damping ratio, b_a / m_H, cubic k_nl (N/m^3)."""
BRANCH_RANGE_HZ = (4.0, 40.0)
"""Where the figure follows the nonlinear absorber's branches (Hz)."""
BASIN_SEED = 1
"""The seed of the basin check's random starts."""
F_RANGE_HZ = (1.0, 1250.0)
"""The frequency range of the linear curves (Hz)."""


FIGURES = ("fig_6_absorber", "fig_6_attractors")
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def _design_row(benefit: Any) -> list[Any]:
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
    on = [row[0] for row in designs if row[3] <= MIN_DAMPING_RATIO * 1.01]
    if not on:
        return "No absorber sits on the damping bound."
    return (
        f"In the {', '.join(on)} range{'s' if len(on) > 1 else ''} the damping ratio sits on its lower bound "
        f"{MIN_DAMPING_RATIO:g}: the optimizer would take less damping than a damper can give."
    )


def _benefits(s: Section, context: Context) -> None:
    """The absorber optimized alone, with the gel glove, jointly and against its mass rigid, per range."""
    settings = context.settings.absorber_optimization
    s.record(
        {
            "max_mass_ratio": MAX_MASS_RATIO,
            "min_damping_ratio": MIN_DAMPING_RATIO,
            "eu_action_value_m_s2": EU_ACTION_VALUE_M_S2,
        }
    )
    benefits = {name: absorber_benefit(name, settings) for name in RANGES}
    runs = [getattr(b, route) for b in benefits.values() for route in ("glove", "absorber", "joint", "rigid")]
    glove_variables = len(runs[0].space.names)  # the glove's variables, as its own runs took them
    s.text(
        "A tuned absorber (mass m_a on k_a, c_a, optionally with an inerter b_a and a cubic spring k_nl) on the "
        f"handle. NSGA-II ({s.nsga2(settings, runs)}) designs the absorber alone, with the gel glove, and "
        f"jointly with the {spelled(glove_variables)} glove "
        f"variables; the absorber mass is bounded by {MAX_MASS_RATIO:.0%} of m_H. The reference stays the bare hand "
        "on the bare wheel, so T counts glove and absorber together."
    )
    rows, gains, designs = [], [], []
    for name, benefit in benefits.items():
        reference = REFERENCE_POINTS[name]
        for route in benefit.rows():
            hv = route[-1]
            rows.append(
                [name, *route[:-1], f"{hv:.4g}" if hv > 0 else f"0: the front lies beyond {reference}"]
            )
        gains.append(
            [
                name,
                *(
                    f"{gain[o]:.2%}"
                    for gain in (benefit.gain, benefit.gain_beyond_rigid_mass)
                    for o in ("T_pw", "T_fw")
                ),
            ]
        )
        designs.append([name, *_design_row(benefit)])
    s.table(
        ["range", "design", "least T_pw", "least T_fw", "Set 2 T_pw", "Set 2 T_fw", "hypervolume"],
        rows,
        caption="The absorber's benefit per range: least objectives on each front. The rigid-mass route bolts "
        f"the absorber's mass budget ({MAX_MASS_RATIO:.0%} of m_H) rigidly onto the handle and optimizes the "
        "glove with it. Hypervolumes are from the range's reference point; a front that the point does not "
        f"bound has none. The absorber's damping ratio is bounded below by {MIN_DAMPING_RATIO:g}, what an "
        "elastomer or a fluid damper reaches.",
    )
    s.table(
        [
            "range",
            "T_pw: beyond the optimized glove",
            "T_fw: beyond the optimized glove",
            "T_pw: beyond its mass rigid",
            "T_fw: beyond its mass rigid",
        ],
        gains,
        caption="What the absorber gains: the relative lowering of the least T_pw and T_fw by adding it to the "
        "optimized glove, and beyond the glove optimized with the absorber's mass bolted rigidly on (what the "
        "absorber's tuning adds beyond its mass); negative where the absorber's front is worse.",
    )
    s.table(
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


def _nonlinear(s: Section, context: Context) -> None:
    """The figure's absorber-inerter, linear and with a cubic spring, and its level-dependent T per range."""
    a = FIGURE_ABSORBER
    design = absorber_design(
        GEL_GLOVE,
        "nltva-inerter",
        mass_ratio=a["mass_ratio"],
        tuning_hz=a["f_a_hz"],
        damping_ratio=a["zeta"],
        inertance_ratio=a["inertance_ratio"],
        k_nl=a["k_nl"],
    )
    s.record(a)
    levels = context.settings.absorber_levels_m
    s.record({"levels_m": levels})
    values_a, linear_model, nonlinear_model = design.values, design.linear_model, design.model
    f_a = np.geomspace(*F_RANGE_HZ, context.settings.n_frequencies)
    linear_model = with_absorber(GLOVED, "tva-inerter")
    nonlinear_model = with_absorber(GLOVED, "nltva-inerter")
    curves_a = {
        "gel glove": transmissibility(GEL_GLOVE, f_a),
        f"gel glove + absorber ({a['f_a_hz']:g} Hz, mu = {a['mass_ratio']:g}, inerter {a['inertance_ratio']:g} "
        "m_H)": transmissibility(values_a, f_a, model=linear_model),
    }
    responses = {z: balance_response(nonlinear_model, values_a, *BRANCH_RANGE_HZ, z) for z in levels}
    s.record({"branch_range_hz": BRANCH_RANGE_HZ})
    s.record(
        {
            f"Z0 = {z:g} m": {"H": r.harmonics, "folds_hz": r.folds_hz, "end_state": r.end_state}
            for z, r in responses.items()
        }
    )
    data_a = {
        "frequency_hz": f_a,
        **{
            f"{site}_relative_{i}": c.site(site).relative
            for i, c in enumerate(curves_a.values())
            for site in ("palm", "finger")
        },
    }
    s.figure(
        "fig_6_absorber",
        plot_absorber(curves_a, responses),
        "Chapter 6 (future work): relative (a) palm and (b) finger transmissibility with and without a "
        f"tuned absorber-inerter on the handle; (c) the same absorber with a cubic spring (k_nl = {compact(a['k_nl'])} "
        "N/m^3): multi-harmonic balance with arclength continuation at "
        f"{spelled(len(levels))} base amplitudes, Floquet "
        "stability (dashed: unstable), folds marked. "
        + " ".join(
            f"Z0 = {z:g} m: H = {r.harmonics}, folds at {', '.join(f'{f:.4g}' for f in r.folds_hz) or 'none'}"
            f" Hz; {r.end_state}."
            for z, r in responses.items()
        ),
        data_a,
    )
    _levels(s, values_a, linear_model, nonlinear_model, context.settings.basin_starts, levels)


def _levels(
    s: Section,
    values: dict[str, Any],
    linear_model: Any,
    nonlinear_model: Any,
    starts: int,
    levels_m: tuple[float, ...],
) -> None:
    """The nonlinear absorber-inerter level by level: every band's attractors, best and worst per range."""
    s.record({"basin": {"random_starts": starts, "seed": BASIN_SEED, "branch_margin": BRANCH_MARGIN}})
    levels = level_by_level(nonlinear_model, values, levels_m, starts=starts, seed=BASIN_SEED)
    rows = []
    for name in RANGES:
        linear = weighted_transmissibility(values, name, model=linear_model)
        for z, level in levels[name].items():
            stroke = max(a.spring_stroke_m for band in level.attractors for a in band)
            rows.append(
                {
                    "range": name,
                    "Z0 (m)": z,
                    "T_pw linear": linear.T_pw,
                    "T_fw linear": linear.T_fw,
                    **level.summary(),
                    "largest stroke (mm)": stroke * 1e3,
                }
            )
    s.table(
        list(rows[0]),
        [list(row.values()) for row in rows],
        caption="The nonlinear absorber-inerter of the figure, level by level: each band centre excited at "
        f"base amplitude Z0; the branches followed from a factor {BRANCH_MARGIN:g} below the range's first "
        f"band to {BRANCH_MARGIN:g} above its last through every fold, and a basin check at every band "
        f"(a time integration from rest and from {spelled(starts)} seeded random starts). Best and "
        "worst put every band on its stable response of smallest and largest value (a balanced solution's "
        "fundamental; every frequency of a subharmonic at its own W_h weight), beside the linearised "
        "absorber (k_nl = 0); which one a hand meets depends on the history. The stroke is the cubic "
        "spring's largest relative displacement over any stable response of any band of the range.",
    )
    worst = max(levels_m)
    shown = {f"{name} range, Z0 = {worst:g} m": levels[name][worst] for name in RANGES}
    s.figure(
        "fig_6_attractors",
        plot_attractors(shown),
        f"Every stable response of each band of the nonlinear absorber-inerter at Z0 = {worst:g} m: per band "
        "centre, each attractor's palm and finger value relative to the bare hand (circles: balanced "
        "solutions, open where no start of the basin check reached them; triangles: subharmonics); the bar "
        "spans what history decides.",
        {
            "range": [name for name, level in shown.items() for band in level.attractors for _ in band],
            "frequency_hz": [
                float(f)
                for level in shown.values()
                for f, band in zip(level.frequency_hz, level.attractors)
                for _ in band
            ],
            "kind": [a.kind for level in shown.values() for band in level.attractors for a in band],
            "period": [a.period for level in shown.values() for band in level.attractors for a in band],
            "starts": [a.starts for level in shown.values() for band in level.attractors for a in band],
            **{
                f"T_{site[0]}": [
                    a.value[site] / float(level.bare[site][i])
                    for level in shown.values()
                    for i, band in enumerate(level.attractors)
                    for a in band
                ]
                for site in ("palm", "finger")
            },
        },
    )


RUN_S = 42.0
"""Its time in a full run (s, one core, measured 2026-12-18): the sections that can start together start
longest first (:func:`avglove.reproduce.reproduce`)."""


def section(context: Context) -> Section:
    """Absorbers designed per range (alone, with the glove, jointly, against their mass rigid) and a nonlinear one.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section
    """
    s = context.section("absorbers")
    s.heading("Beyond the thesis: vibration absorbers on the steering wheel (Chapter 6)")
    _benefits(s, context)
    _nonlinear(s, context)
    return s
