"""NSGA-II's convergence: the archive's hypervolume per generation and the sets over the seeds of each range."""

from __future__ import annotations

import numpy as np

from ...metrics.weighting import RANGES
from ...plotting import plot_curves
from ...report import spelled
from ..context import Context, Section
from .optimization import SEEDS, SETS

FIGURES = ("fig_5_4_convergence",)
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def _spread_rows(name: str, runs: dict[int, object]) -> list[list[str]]:
    rows = []
    for set_name in SETS:
        F = np.array([r.F[r.sets[set_name]] for r in runs.values()])
        rows.append(
            [
                name,
                set_name,
                f"{F[:, 0].min():.5f}-{F[:, 0].max():.5f}",
                f"{np.ptp(F[:, 0]) / F[:, 0].min():.3%}",
                f"{F[:, 1].min():.5f}-{F[:, 1].max():.5f}",
                f"{np.ptp(F[:, 1]) / F[:, 1].min():.3%}",
            ]
        )
    finals = np.array([r.hypervolume for r in runs.values()])
    rows.append(
        [
            name,
            "hypervolume",
            f"{finals.min():.6g}-{finals.max():.6g}",
            f"{np.ptp(finals) / finals.max():.3%}",
            "",
            "",
        ]
    )
    used = ", ".join(f"{r.generations} ({r.stop_reason})" for r in runs.values())
    rows.append([name, "generations per seed", used, "", "", ""])
    return rows


NEEDS = ("optimization",)
"""The sections whose results this one reads (:func:`avglove.reproduce.reproduce` runs them first)."""


def section(context: Context) -> Section:
    """The optimization section's runs of every seed: hypervolume histories and the spread of the sets.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section
    """
    s = context.section("convergence")
    optimization = context.results_of("optimization")
    runs, settings = optimization["runs"], optimization["settings"]
    s.heading(f"Convergence of NSGA-II: {spelled(len(SEEDS))} seeds per range")
    generations = np.arange(1, settings.n_generations + 1)
    data: dict[str, np.ndarray] = {"generation": generations}
    panels, spread_rows = [], []
    for name in RANGES:
        for seed in SEEDS:
            data[f"{name}_seed{seed}"] = runs[name][seed].hypervolume_history
        panels.append(
            {
                "x": generations,
                "lines": {f"seed {seed}": runs[name][seed].hypervolume_history for seed in SEEDS},
                "xlabel": "generation",
                "ylabel": f"hypervolume from {runs[name][settings.seed].reference_point}",
                "title": f"{name} range",
                "colormap": "viridis",
            }
        )
        spread_rows += _spread_rows(name, runs[name])
    s.record({"seeds": (SEEDS[0], SEEDS[-1])})
    budget = s.nsga2(settings, [run for name in RANGES for run in runs[name].values()])
    s.figure(
        "fig_5_4_convergence",
        plot_curves(panels, "Hypervolume of the archive against generations"),
        f"Hypervolume of avglove's archive front after each generation for seeds {SEEDS[0]}-{SEEDS[-1]} "
        f"({budget}), per range, from the reference points of the tables above (each bounds its front); "
        "a line ends where its run stopped.",
        data,
    )
    s.table(
        ["range", "set", "T_pw over seeds", "spread", "T_fw over seeds", "spread"],
        spread_rows,
        caption=f"Sets 1-3 and the final hypervolume over seeds {SEEDS[0]}-{SEEDS[-1]}: how much of a set's value "
        "is the seed.",
    )
    return s
