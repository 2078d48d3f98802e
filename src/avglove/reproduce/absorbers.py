"""Chapter 6 (future work): tuned absorbers on the steering wheel, linear and with a cubic spring."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.absorber import AbsorberParameters, with_absorber
from ..core.handarm import GLOVED
from ..core.parameters import GEL_GLOVE
from ..metrics.balanced import level_transmissibility
from ..metrics.transmissibility import transmissibility, weighted_transmissibility
from ..metrics.weighting import RANGES
from ..plotting import plot_absorber
from ..report import compact, spelled
from ..solvers.nonlinear import balance_response
from ..studies.absorber import EU_ACTION_VALUE_M_S2, MAX_MASS_RATIO, MIN_DAMPING_RATIO, absorber_benefit
from ..studies.optimization import REFERENCE_POINTS
from .context import Context, Section

FIGURE_ABSORBER = {"mass_ratio": 0.05, "f_a_hz": 10.0, "zeta": 0.05, "inertance_ratio": 0.05, "k_nl": 1e8}
"""The absorber-inerter of the figure: m_a / m_H, tuning (Hz), damping ratio, b_a / m_H, cubic k_nl (N/m^3)."""
LEVELS_M = (0.002, 0.005, 0.01)
"""Base displacement amplitudes of the nonlinear absorber (m)."""
BRANCH_RANGE_HZ = (4.0, 40.0)
"""Where the figure follows the nonlinear absorber's branches (Hz)."""
F_RANGE_HZ = (1.0, 1250.0)
"""The frequency range of the linear curves (Hz)."""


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
    glove_variables = len(context.results_of("optimization")["runs"]["low"][1].space.names)
    s.record(
        {
            "pop_size": settings.pop_size,
            "n_generations": settings.n_generations,
            "max_mass_ratio": MAX_MASS_RATIO,
            "min_damping_ratio": MIN_DAMPING_RATIO,
            "eu_action_value_m_s2": EU_ACTION_VALUE_M_S2,
        }
    )
    s.text(
        "A tuned absorber (mass m_a on k_a, c_a, optionally with an inerter b_a and a cubic spring k_nl) on the "
        f"handle. NSGA-II (population {settings.pop_size}, {settings.n_generations} "
        f"generations) designs the absorber alone, with the gel glove, and jointly with the "
        f"{spelled(glove_variables)} glove "
        f"variables; the absorber mass is bounded by {MAX_MASS_RATIO:.0%} of m_H. The reference stays the bare hand "
        "on the bare wheel, so T counts glove and absorber together."
    )
    rows = []
    designs = []
    for name in RANGES:
        benefit = absorber_benefit(name, settings)
        reference = REFERENCE_POINTS[name]
        for route in benefit.rows():
            hv = route[-1]
            rows.append(
                [name, *route[:-1], f"{hv:.6g}" if hv > 0 else f"0: the front lies beyond {reference}"]
            )
        for label, gain in (
            ("gain of the absorber beyond the optimized glove", benefit.gain),
            (
                "gain of the absorber beyond the glove optimized with its mass rigid",
                benefit.gain_beyond_rigid_mass,
            ),
        ):
            rows.append([name, label, gain["T_pw"], gain["T_fw"], "", "", ""])
        designs.append([name, *_design_row(benefit)])
    s.table(
        ["range", "design", "least T_pw", "least T_fw", "Set 2 T_pw", "Set 2 T_fw", "hypervolume"],
        rows,
        caption="The absorber's benefit per range: least objectives on each front; 'gain' is the relative "
        "lowering of the least T_pw and T_fw by adding the absorber to the optimized glove; the rigid-mass "
        f"route bolts the absorber's mass budget ({MAX_MASS_RATIO:.0%} of m_H) rigidly onto the handle and "
        "optimizes the glove "
        "with it, so the last gain is what the absorber's tuning adds beyond its mass. Hypervolumes "
        "are from the range's reference point; a front that the point does not bound has none. The "
        f"absorber's damping ratio is bounded below by {MIN_DAMPING_RATIO:g}, what an elastomer or a fluid "
        "damper reaches.",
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
    absorber = AbsorberParameters.tuned(
        GEL_GLOVE.m_H,
        a["mass_ratio"],
        a["f_a_hz"],
        a["zeta"],
        b_a=a["inertance_ratio"] * GEL_GLOVE.m_H,
        k_nl=a["k_nl"],
    )
    s.record(a)
    s.record({"levels_m": LEVELS_M})
    values_a = {**GEL_GLOVE.as_dict(), **absorber.as_dict()}
    f_a = np.geomspace(*F_RANGE_HZ, context.settings.n_frequencies)
    linear_model = with_absorber(GLOVED, "tva-inerter")
    nonlinear_model = with_absorber(GLOVED, "nltva-inerter")
    curves_a = {
        "gel glove": transmissibility(GEL_GLOVE, f_a),
        f"gel glove + absorber ({a['f_a_hz']:g} Hz, mu = {a['mass_ratio']:g}, inerter {a['inertance_ratio']:g} "
        "m_H)": transmissibility(values_a, f_a, model=linear_model),
    }
    responses = {z: balance_response(nonlinear_model, values_a, *BRANCH_RANGE_HZ, z) for z in LEVELS_M}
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
        f"{spelled(len(LEVELS_M))} base amplitudes, Floquet "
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
        for z in LEVELS_M:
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
    s.table(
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
