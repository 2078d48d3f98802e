"""Beyond the thesis: which glove parameters matter across the design space (Sobol indices)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...core.parameters import GEL_GLOVE, parameter_unit
from ...metrics.designs import evaluate_designs
from ...metrics.weighting import RANGES
from ...optimize.space import DesignSpace
from ...plotting import plot_sobol, plot_sobol_heatmap
from ...studies.sensitivity import CONFIDENCE, DEFAULT_TOLERANCE, MAX_SAMPLES, glove_sensitivity
from ..comparison import one_at_a_time_changes
from ..context import Context, Section

SEED = 1
"""Seed of the Sobol samples."""
IMPORTANT_ST = 0.05
"""A total Sobol index from which the report calls a parameter important."""
IMPORTANT_OAT = 0.01
"""A one-at-a-time change (relative, across the bounds, around the gel glove) from which it does."""


FIGURES = ("fig_sobol", "fig_sobol_heatmap")
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def _names(names: set[str], order: list[str]) -> str:
    return ", ".join(n for n in order if n in names) or "-"


def _important(s: Section, results: dict[str, Any]) -> None:
    """Which parameters the Sobol indices and the one-at-a-time study call important, side by side."""
    space = DesignSpace.thesis()
    X = np.clip([GEL_GLOVE[n] for n in space.names], space.lower, space.upper)
    clipped = [
        (n, float(GEL_GLOVE[n]), float(x)) for n, x in zip(space.names, X) if float(x) != float(GEL_GLOVE[n])
    ]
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
    s.record({"important_st": IMPORTANT_ST, "important_oat": IMPORTANT_OAT})
    s.record({f"{n}_{kind}": v for n, gel, x in clipped for kind, v in (("gel", gel), ("clipped", x))})
    note = ", ".join(f"{n} = {gel:g} to {x:g} {parameter_unit(n)}" for n, gel, x in clipped)
    s.table(
        ["range", "objective", "both call important", "only Sobol (ST)", "only one-at-a-time", "neither"],
        rows,
        caption=f"Important: ST >= {IMPORTANT_ST:g}, or a one-at-a-time change of the objective of at least "
        f"{IMPORTANT_OAT:.0%} as the parameter spans its bounds (log-uniformly for stiffness and damping) "
        f"around the gel glove (its values clipped into the bounds, {note}). A parameter only "
        "Sobol calls important matters elsewhere in the design space; one only one-at-a-time calls "
        "important matters at the gel glove but little across the space.",
    )


RUN_S = 8.5
"""Its time in a full run (s, one core, measured 2026-12-18): the sections that can start together start
longest first (:func:`avglove.reproduce.reproduce`)."""


def section(context: Context) -> Section:
    """Sobol indices of T_pw and T_fw per range, doubled until converged, beside the one-at-a-time study.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section
    """
    s = context.section("sensitivity")
    most = context.settings.sensitivity_max_samples or MAX_SAMPLES
    rng = np.random.default_rng(SEED)
    results = {name: glove_sensitivity(name, rng=rng, max_samples=most) for name in RANGES}
    s.heading("Beyond the thesis: which glove parameters matter across the design space")
    s.record({"seed": SEED, "confidence": CONFIDENCE, "tolerance": DEFAULT_TOLERANCE, "max_samples": most})
    s.record({f"{name}_samples": r.samples for name, r in results.items()})
    s.record({f"{name}_largest_st_conf": r.history[-1][1] for name, r in results.items()})
    s.text(
        f"Sobol indices (SALib: Saltelli's Sobol sequence, seed {SEED}, {CONFIDENCE:.0%} bootstrap intervals) of "
        "T_pw and T_fw over "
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
    s.figure(
        "fig_sobol",
        plot_sobol(results, f"Sobol indices of T_pw and T_fw ({CONFIDENCE:.0%} intervals)"),
        "First-order and total Sobol indices of T_pw and T_fw per range over the design space of Sec. 5.2.",
        data,
    )
    s.figure(
        "fig_sobol_heatmap",
        plot_sobol_heatmap(results),
        "The total indices ST across ranges and objectives.",
        {key: value for key, value in data.items() if key == "variable" or key.endswith("_ST")},
    )
    _important(s, results)
    return s
