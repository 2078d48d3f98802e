"""Sec. 5.2, Tables 5.1-5.3, Figs. 5.4-5.7: the NSGA-II fronts of each range beside the thesis's sets."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from ..core.parameters import GEL_GLOVE
from ..metrics.transmissibility import transmissibility
from ..metrics.weighting import RANGES, band_centre_hz
from ..optimize.problem import GloveProblem
from ..optimize.result import compare_with_thesis
from ..optimize.runs import run_many
from ..plotting import plot_pareto_front, plot_relative_comparison
from ..report import spelled
from ..studies import claims as thesis_claims
from ..studies.comparison import (
    CONVENTIONS,
    INSENSITIVE_CHANGE,
    insensitive_variables,
    printed_precision,
    rounding_bound,
    weighted_conventions,
)
from ..thesis import table_set
from .context import Context, Section

SEEDS = (1, 2, 3, 4, 5)
"""The seeds of each range's runs: the settings' seed for the tables and figures, all for the convergence study."""
FIGURE_NUMBERS = {"low": "5.5", "medium": "5.6", "high": "5.7"}
"""The thesis's figure of each range's optimized glove."""
TABLE_NUMBERS = {"low": "5.1", "medium": "5.2", "high": "5.3"}
"""The thesis's table of each range's sets."""
SETS = ("set1", "set2", "set3")
"""The sets of each table."""
F_RANGE_HZ = (1.0, 1250.0)
"""The frequency range of Figs. 5.5-5.7 (Hz)."""
SHADE_DECADES = 0.05
"""The shaded band of Figs. 5.5-5.7 reaches this far (in decades) beyond the band centres: the band edges."""


def _runs(context: Context) -> tuple[dict[str, dict[int, Any]], dict[str, Any]]:
    """The seeded runs of every range, and one VPA run per range for the power section, on every core."""
    settings = context.settings.optimization
    jobs = [
        ("weighted", name, dataclasses.replace(settings, seed=seed), True)
        for name in RANGES
        for seed in SEEDS
    ]
    jobs += [("vpa", name, settings, False) for name in RANGES]
    finished = iter(run_many(jobs))
    runs = {name: {seed: next(finished) for seed in SEEDS} for name in RANGES}
    return runs, {name: next(finished) for name in RANGES}


def _figures(s: Section, name: str, result: Any, thesis_sets: dict[str, Any], n_f: int) -> None:
    s.figure(
        f"fig_5_4_front_{name}",
        plot_pareto_front(result, thesis_sets),
        f"Fig. 5.4 ({name} range): Pareto front of T_pw and T_fw with avglove's Sets 1-3 and the "
        f"thesis's (Table {TABLE_NUMBERS[name]}).",
        result.columns(),
    )
    lo, hi = band_centre_hz(result.bands[[0, -1]]) * 10 ** np.array([-SHADE_DECADES, SHADE_DECADES])
    f = np.geomspace(*F_RANGE_HZ, 2 * n_f)
    curves = {
        "gel-filled glove (Table 4.1)": transmissibility(GEL_GLOVE, f),
        "optimized glove (avglove Set 2)": transmissibility(result.set_design("set2"), f),
    }
    s.figure(
        f"fig_{FIGURE_NUMBERS[name].replace('.', '_')}_optimized_{name}",
        plot_relative_comparison(curves, band_hz=(lo, hi), title=f"Optimized glove, {name} range"),
        f"Fig. {FIGURE_NUMBERS[name]}: relative (a) finger and (b) palm transmissibility of the "
        f"optimized glove (Set 2) and the gel glove over {F_RANGE_HZ[0]:g}-{F_RANGE_HZ[1]:g} Hz, the {name} "
        "range (its band edges) shaded: what the glove does outside the band it was optimized for is in view.",
        {
            "frequency_hz": f,
            **{
                f"{site}_{label.split(' (')[0].replace(' ', '_')}": r.site(site).relative
                for label, r in curves.items()
                for site in ("palm", "finger")
            },
        },
    )


OBJECTIVE_DECIMALS = 4
"""The decimals Tables 5.1-5.3 print their objectives to."""


def _seed_spread(runs: dict[int, Any], set_name: str, column: Any) -> float:
    """How much a set's value moves over the seeds: ``(max - min) / |median|`` (the model tolerance of a front row)."""
    values = np.array([float(column(r, r.sets[set_name])) for r in runs.values()])
    return float(np.ptp(values) / abs(np.median(values))) if np.median(values) else float(np.ptp(values))


def _compare_set(s: Section, name: str, set_name: str, runs: dict[int, Any], seed: int) -> None:
    """The comparison rows of one set: its objectives at the tabulated parameters and on the front, its values."""
    result = runs[seed]
    params, tabulated = table_set(name, set_name)
    ours = result.set_parameters(set_name)
    i = result.sets[set_name]
    section = f"Table {TABLE_NUMBERS[name]} ({name} range)"
    bounds = {
        n: (float(lo), float(hi))
        for n, lo, hi in zip(result.space.names, result.space.lower, result.space.upper)
    }
    design = GEL_GLOVE.replace(**params)
    conventions = weighted_conventions(design, name)
    rounding = rounding_bound(design, params, name, bounds)
    ours_T = dict(zip(("T_pw", "T_fw"), conventions[next(iter(CONVENTIONS))]))
    reproduced = s.results.setdefault("conventions", dict.fromkeys(CONVENTIONS, 0))
    for convention, values in conventions.items():
        reproduced[convention] += sum(
            abs(float(v) - tabulated[k]) <= printed_precision(tabulated[k], OBJECTIVE_DECIMALS)
            for k, v in zip(("T_pw", "T_fw"), values)
        )
    for j, objective in enumerate(("T_pw", "T_fw")):
        value = float(ours_T[objective])
        s.comparison.add(
            section,
            f"Table {TABLE_NUMBERS[name]} {set_name} {objective} (avglove at tabulated parameters)",
            tabulated[objective],
            value,
            model_tolerance=rounding[j] / value,
            decimals=OBJECTIVE_DECIMALS,
            alternatives={k: float(v[j]) for k, v in list(conventions.items())[1:]},
            note=f"{next(iter(CONVENTIONS))} (avglove's); the printed parameters' rounding moves it by at most "
            f"{rounding[j]:.2g} (the model tolerance)",
        )
        ours_F = float(result.F[i, j])
        s.comparison.add(
            section,
            f"Table {TABLE_NUMBERS[name]} {set_name} {objective} (avglove front, its {set_name})",
            tabulated[objective],
            ours_F,
            model_tolerance=_seed_spread(runs, set_name, lambda r, k, j=j: r.F[k, j]),
            decimals=OBJECTIVE_DECIMALS,
            note="avglove's own set on its front; the model tolerance is its spread over the seeds"
            + (
                f": lower (better) than the thesis's by {1 - ours_F / tabulated[objective]:.2%}, "
                "its front reaches further"
                if ours_F < tabulated[objective]
                else ""
            ),
        )
    X = np.array([[ours[v] for v in result.space.names]])
    change = insensitive_variables(
        X[0], result.space.names, result.space.lower, result.space.upper, GloveProblem(name).evaluate_designs
    )
    for variable, value in params.items():
        j = result.space.names.index(variable)
        s.comparison.add(
            section,
            f"Table {TABLE_NUMBERS[name]} {set_name} {variable} (avglove front, its {set_name})",
            value,
            ours[variable],
            model_tolerance=_seed_spread(runs, set_name, lambda r, k, j=j: r.X[k, j]),
            exact=value in bounds[variable],
            insensitive=change[variable] < INSENSITIVE_CHANGE,
            note=f"objectives change by {change[variable]:.2%} across {variable}'s bounds; "
            + ("printed as its bound, read as exact; " if value in bounds[variable] else "")
            + "the model tolerance is its spread over the seeds",
        )


def _table(s: Section, name: str, runs: dict[int, Any], seed: int, thesis_sets: dict[str, Any]) -> None:
    result = runs[seed]
    rows = []
    for set_name in SETS:
        params, tabulated = table_set(name, set_name)
        entry = thesis_sets[set_name]
        ours = result.set_parameters(set_name)
        i = result.sets[set_name]
        rows.append([f"thesis {set_name}", *params.values(), tabulated["T_pw"], tabulated["T_fw"], "", ""])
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
        _compare_set(s, name, set_name, runs, seed)
    s.record(
        {
            f"{name}_bands": (int(result.bands[0]), int(result.bands[-1])),
            f"{name}_points": len(result.F),
            f"{name}_hypervolume": result.hypervolume,
            f"{name}_reference_point": result.reference_point,
        }
    )
    s.table(
        ["row", *result.space.names, "T_pw", "T_fw", "excess", "within 0.1%"],
        rows,
        caption=f"Table {TABLE_NUMBERS[name]} ({name} range, bands {result.bands[0]}-{result.bands[-1]}): "
        f"front of {len(result.F)} points, hypervolume {result.hypervolume:.6g} from "
        f"{result.reference_point}.",
    )


OWN_PROCESSES = True
"""Its runs take every core themselves (:func:`~avglove.optimize.runs.run_many`): it runs alone."""


def section(context: Context) -> Section:
    """Every range's front, its sets beside the thesis's, the optimized gloves over the whole range, the claims.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section
    """
    s = context.section("optimization")
    settings = context.settings.optimization
    n_f = context.settings.n_frequencies
    s.heading("Multi-objective optimization (Sec. 5.2, Tables 5.1-5.3, Figs. 5.4-5.7)")
    runs, vpa_runs = _runs(context)
    space = runs[next(iter(RANGES))][settings.seed].space
    s.record({"seed": settings.seed, "f_range_hz": F_RANGE_HZ})
    budget = s.nsga2(settings, [run for name in RANGES for run in runs[name].values()])
    s.text(
        f"pymoo NSGA-II, seed {settings.seed}, {budget}; the {spelled(len(space.names))} variables and bounds of Sec. 5.2, every other parameter "
        "at Table 4.1. "
        "Set 1 is the least T_pw, Set 3 the least T_fw, Set 2 the point nearest the ideal point after "
        "normalising both objectives over the front. `excess` is how much worse than the thesis's set "
        "(as avglove evaluates it) the best front point is, in its worse objective."
    )
    for name in RANGES:
        result = runs[name][settings.seed]
        thesis_sets = compare_with_thesis(result)
        _figures(s, name, result, thesis_sets, n_f)
        _table(s, name, runs[name], settings.seed, thesis_sets)
    thesis_claims.optimization_claims(
        s.claims,
        {name: runs[name][settings.seed] for name in RANGES},
        {name: f"Fig. {number}" for name, number in FIGURE_NUMBERS.items()},
    )
    s.results.update(runs=runs, vpa_runs=vpa_runs, settings=settings)
    return s
