"""Sec. 5.2, Tables 5.1-5.3, Figs. 5.4-5.7: the NSGA-II fronts of each range beside the thesis's sets."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from ...core.parameters import GEL_GLOVE
from ...metrics.transmissibility import transmissibility
from ...metrics.weighting import RANGES, band_centre_hz
from ...optimize.problem import GloveProblem
from ...optimize.result import compare_with_thesis
from ...optimize.runs import plan_ranges, run_many
from ...report import spelled
from ...thesis import table_set
from ..claims import DRAWN_POINTS, NEAR_BOUND, ClaimBook, converged, midpoints, quote, share_words
from ..comparison import (
    CONVENTIONS,
    INSENSITIVE_CHANGE,
    insensitive_variables,
    printed_precision,
    rounding_bound,
    weighted_conventions,
)
from ..context import Context, Section

SEEDS = (1, 2, 3, 4, 5)
"""The seeds of each range's runs: the settings' seed for the tables and figures, all for the convergence study."""
FIGURE_NUMBERS = dict(zip(RANGES, ("5.5", "5.6", "5.7"), strict=True))
"""The thesis's figure of each range's optimized glove."""
TABLE_NUMBERS = dict(zip(RANGES, ("5.1", "5.2", "5.3"), strict=True))
"""The thesis's table of each range's sets."""
SETS = ("set1", "set2", "set3")
"""The sets of each table."""
F_RANGE_HZ = (1.0, 1250.0)
"""The frequency range of Figs. 5.5-5.7 (Hz)."""


FIGURES = (
    *(f"fig_5_4_front_{name}" for name in RANGES),
    *(f"fig_{FIGURE_NUMBERS[name].replace('.', '_')}_optimized_{name}" for name in RANGES),
)
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def _runs(context: Context) -> tuple[dict[str, dict[int, Any]], dict[str, Any]]:
    """The seeded runs of every range, and one VPA run per range for the power section, on every core."""
    settings = context.settings.optimization
    jobs = [
        job
        for name in RANGES
        for seed in SEEDS
        for job in plan_ranges(name, dataclasses.replace(settings, seed=seed), track_hypervolume=True)
    ]
    jobs += [job for name in RANGES for job in plan_ranges(name, settings, objectives="vpa")]
    finished = iter(run_many(jobs))
    runs = {name: {seed: next(finished) for seed in SEEDS} for name in RANGES}
    return runs, {name: next(finished) for name in RANGES}


def _figures(s: Section, name: str, result: Any, thesis_sets: dict[str, Any], n_f: int) -> None:
    s.figure(
        f"fig_5_4_front_{name}",
        result.plot(thesis_sets),
        f"Fig. 5.4 ({name} range): Pareto front of T_pw and T_fw with avglove's Sets 1-3 and the "
        f"thesis's (Table {TABLE_NUMBERS[name]}).",
        result.columns(),
    )
    f = np.geomspace(*F_RANGE_HZ, 2 * n_f)
    figure, curves = result.plot_set2(
        f,
        title=f"Optimized glove, {name} range",
        label="optimized glove (avglove Set 2)",
    )
    s.figure(
        f"fig_{FIGURE_NUMBERS[name].replace('.', '_')}_optimized_{name}",
        figure,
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
    _optimization_claims(
        s.claims,
        {name: runs[name][settings.seed] for name in RANGES},
        {name: f"Fig. {number}" for name, number in FIGURE_NUMBERS.items()},
    )
    s.results.update(runs=runs, vpa_runs=vpa_runs, settings=settings)
    return s


def _band_share(result: Any, site: str, refine: int = 0) -> tuple[float, int]:
    """Share of the range's band (log frequency) where Set 2's relative T is below the gel glove's."""

    lo, hi = (float(x) for x in band_centre_hz(result.bands[[0, -1]]))

    def share(n: int) -> float:
        f = midpoints(lo, hi, n, "log")
        ours = transmissibility(result.set_design("set2"), f).site(site).relative
        gel = transmissibility(GEL_GLOVE, f).site(site).relative
        return float(np.mean(ours < gel))

    return converged(share, refine)


def _position(result: Any, set_name: str, name: str) -> float:
    """Where a set's value of ``name`` lies in its bounds, 0 (lower) to 1 (upper), log for stiffness and damping."""
    j = result.space.names.index(name)
    lo, hi, x = (
        float(result.space.lower[j]),
        float(result.space.upper[j]),
        float(result.X[result.sets[set_name], j]),
    )
    if name[0] in "kc" and lo > 0:
        return float(np.log(x / lo) / np.log(hi / lo))
    return (x - lo) / (hi - lo)


def _optimization_claims(book: ClaimBook, results: Mapping[str, Any], figures: Mapping[str, str]) -> None:
    """Sec. 5.2 and Sec. 6.1: the fronts, the sets' values at their bounds, the optimized gloves per range.

    Parameters
    ----------
    book : ClaimBook
        Where the claims go.
    results : mapping of str to OptimizationResult
        Each range's front (seed 1).
    figures : mapping of str to str
        Each range's figure of its optimized glove (``"Fig. 5.5"``).
    """

    sec = "Sec. 5.2"
    for name, result in results.items():
        s1, s3 = result.sets["set1"], result.sets["set3"]
        F = result.F
        book.add(
            "Fig. 5.4",
            f"{name} range: the least T_pw and the least T_fw are different designs (a trade-off)",
            s1 != s3 and F[s1, 1] > F[s3, 1] and F[s3, 0] > F[s1, 0],
            f"Set 1 ({F[s1, 0]:.4g}, {F[s1, 1]:.4g}), Set 3 ({F[s3, 0]:.4g}, {F[s3, 1]:.4g})",
            section=sec,
            thesis_text=quote("fig_5_4_trade_off"),
        )
    high = results["high"]
    positions = {n: _position(high, "set1", n) for n in ("c_7", "k_7")}
    book.add(
        "Table 5.3",
        "high range: the c_7 and k_7 of the least T_pw (Set 1) sit close to their lower bounds",
        all(p <= NEAR_BOUND for p in positions.values()),
        "positions in their (log) bounds: "
        + ", ".join(f"{n} {p:.1%}" for n, p in positions.items())
        + f" (close: within {NEAR_BOUND:.0%})",
        section=sec,
        thesis_text=quote("table_5_3_c_7_k_7"),
    )
    for name, table, end in (("low", "Table 5.1", "upper"), ("high", "Table 5.3", "lower")):
        result = results[name]
        pos = {(s, n): _position(result, s, n) for s in ("set1", "set2", "set3") for n in ("k_6", "k_7")}
        ok = all((p >= 1 - NEAR_BOUND) if end == "upper" else (p <= NEAR_BOUND) for p in pos.values())
        book.add(
            table,
            f"{name} range: k_6 and k_7 of Sets 1-3 settle at their {end} bounds",
            ok,
            "positions in their log bounds: "
            + ", ".join(f"Set {s[-1]} {n} {p:.0%}" for (s, n), p in pos.items()),
            section=sec,
            thesis_text=quote("tables_5_1_5_3_k_6_k_7_at_bounds"),
        )
    low = results["low"]
    j = low.space.names.index("k_4")
    rank = np.argsort(np.argsort(low.X[:, j]))
    corr = [float(np.corrcoef(rank, np.argsort(np.argsort(low.F[:, i])))[0, 1]) for i in (0, 1)]
    book.add(
        "Table 5.1",
        "low range: along the front, a lower k_4 goes with a lower T_pw and a higher T_fw",
        corr[0] > 0 and corr[1] < 0,
        f"rank correlation of k_4 with T_pw {corr[0]:+.2f} and with T_fw {corr[1]:+.2f} over {len(low.F)} front points",
        section=sec,
        thesis_text=quote("table_5_1_k_4"),
    )
    _glove_claims(book, results, figures)


def _glove_claims(book: ClaimBook, results: Mapping[str, Any], figures: Mapping[str, str]) -> None:
    """Figs. 5.5-5.7 and Sec. 6.1: each range's optimized glove against the gel glove."""
    from ...metrics.transmissibility import weighted_transmissibility

    sec = "Sec. 5.2"
    for name, result in results.items():
        gel = weighted_transmissibility(GEL_GLOVE, name)
        set2 = weighted_transmissibility(result.set_design("set2"), name)
        shares = {site: _band_share(result, site) for site in ("palm", "finger")}
        where = ", ".join(f"T_{s[0]} lower over {share_words(v)}" for s, (v, _) in shares.items())
        grid = f"log frequency over the band, {max(n for _, n in shares.values()):,} points at most"
        weighted = f"T_pw {set2.T_pw:.4g} vs {gel.T_pw:.4g}, T_fw {set2.T_fw:.4g} vs {gel.T_fw:.4g}"
        if name == "low":
            book.add(
                figures[name],
                "low range: the optimized glove (Set 2) attenuates more at the fingers than the gel glove",
                set2.T_fw < gel.T_fw,
                f"{weighted}; {where} ({grid})",
                section=sec,
                thesis_text=quote("fig_5_5_more_effective"),
            )
            lo, hi = (float(x) for x in band_centre_hz(result.bands[[0, -1]]))
            top = float(
                np.max(
                    transmissibility(
                        result.set_design("set2"), midpoints(lo, hi, DRAWN_POINTS, "log")
                    ).finger.relative
                )
            )
            book.add(
                figures[name],
                "low range: the optimized glove isolates rather than amplifies at the fingers",
                top < 1,
                f"largest T_f over the band {top:.4g}",
                section=sec,
                thesis_text=quote("fig_5_5_fingers_isolated"),
            )
        else:
            book.add(
                figures[name],
                f"{name} range: the optimized glove (Set 2) performs better than the gel glove",
                set2.T_pw < gel.T_pw and set2.T_fw < gel.T_fw,
                f"{weighted}; {where} ({grid})",
                section=sec,
                thesis_text=quote("fig_5_6_better_than_gel"),
            )
    for name, result in results.items():
        shares = {site: _band_share(result, site) for site in ("palm", "finger")}
        book.add(
            figures[name],
            f"{name} range: the optimized glove (Set 2) transmits less than the gel glove at most frequencies of the "
            "band, at the palm and at the fingers",
            all(v > 0.5 for v, _ in shares.values()),
            ", ".join(f"T_{s[0]} lower over {share_words(v)}" for s, (v, _) in shares.items())
            + f" of the band (log frequency, {max(n for _, n in shares.values()):,} points at most)",
            section="Sec. 6.1",
            thesis_text=quote("sec_6_1_least_at_most_frequencies"),
            recheck=lambda result=result: all(_band_share(result, s, 1)[0] > 0.5 for s in ("palm", "finger")),
        )
