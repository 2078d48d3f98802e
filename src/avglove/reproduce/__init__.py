"""``avglove reproduce``: every study, figure and table of the thesis, in one report.

Writes ``DIR/report.html`` (self-contained), ``DIR/report.md``,
``DIR/figures/*.png`` with their data in ``DIR/data/*.csv``,
``DIR/claims.csv`` (``figure,claim,holds,evidence``: every statement of the
thesis's text about a figure, checked, :mod:`avglove.studies.claims`),
``DIR/comparison.csv`` (every number the thesis states beside avglove's,
:mod:`avglove.studies.comparison`) and ``DIR/tradeoffs.csv``.

Each section of the report is a module of this package with a function
``section(context) -> Section`` (:mod:`avglove.reproduce.context`) that
computes its data, draws its figures and writes its text from that data.
:data:`SECTIONS` runs them in the thesis's order; :data:`ORDER` lays them out,
the summary (computed last, from every other section) after the opening. A new
study is a new module and a line in each.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..report import Report
from . import (
    absorbers,
    claims,
    comparison,
    convergence,
    damping,
    fitting,
    introduction,
    modal,
    one_dof,
    optimization,
    parameters,
    parametric,
    power,
    random_excitation,
    screening,
    sensitivity,
    summary,
    time_domain,
    tools,
    tradeoffs,
    weighting,
)
from .context import Context, Section, Settings

__all__ = ["reproduce", "FIGURES", "ReproduceResult", "SECTIONS", "ORDER", "STEPS", "TITLE"]

TITLE = "avglove: reproducing the thesis"
"""The report's title."""

SECTIONS: tuple[Callable[[Context], Section], ...] = tuple(
    module.section
    for module in (
        introduction,
        parameters,
        random_excitation,
        time_domain,
        modal,
        parametric,
        damping,
        one_dof,
        weighting,
        optimization,
        convergence,
        tradeoffs,
        absorbers,
        tools,
        power,
        sensitivity,
        fitting,
        screening,
        claims,
        comparison,
        summary,
    )
)
"""The sections in the order they run: a section may read the results of those before it."""

ORDER = (
    "introduction",
    "summary",
    "parameters",
    "random_excitation",
    "time_domain",
    "modal",
    "parametric",
    "damping",
    "one_dof",
    "weighting",
    "optimization",
    "convergence",
    "tradeoffs",
    "absorbers",
    "tools",
    "power",
    "sensitivity",
    "fitting",
    "screening",
    "claims",
    "comparison",
)
"""The sections in the order the report shows them (by :attr:`Section.name`)."""

STEPS = len(SECTIONS) + 1
"""Progress steps of :func:`reproduce`: one per section, and the report's writing."""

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
    "fig_6_attractors",
    "fig_tools",
    "fig_vpa_shares",
    "fig_sobol",
    "fig_sobol_heatmap",
    "fig_fit",
    "fig_fit_prediction",
)
"""Every figure ``reproduce`` writes (``figures/<name>.png`` and ``data/<name>.csv``)."""


@dataclass(frozen=True)
class ReproduceResult:
    """What was written: the folder, the figures, the comparison rows, the claims and the sections.

    Attributes
    ----------
    out : Path
        The report's folder.
    figures : tuple of str
        The figures' names, in the report's order.
    comparison : list of dict
        The rows of ``comparison.csv``.
    claims : list of Claim
        The rows of ``claims.csv``.
    sections : tuple of Section
        Every section, in the report's order, with its facts and results.

    Examples
    --------
    >>> from pathlib import Path
    >>> ReproduceResult(Path("report"), ("fig_5_8_wh",), []).sections
    ()
    """

    out: Path
    figures: tuple[str, ...]
    comparison: list[dict[str, Any]]
    claims: list[Any] = field(default_factory=list)
    sections: tuple[Section, ...] = ()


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
        :meth:`Settings.quick_run`: a smaller optimization (population 40, 60
        generations), a 10 s random record and coarser grids.
    on_step : callable, optional
        ``on_step(i, n, label)`` before each step (``i`` done, label ``"computing <section>"``) and
        after it (``"<section> done"``): progress.

    Returns
    -------
    ReproduceResult
    """
    context = Context(out=Path(out), settings=Settings.quick_run() if quick else Settings.full())
    tick = on_step or (lambda i, n, label: None)
    for i, build in enumerate(SECTIONS, start=1):
        tick(i - 1, STEPS, f"computing {build.__module__.rsplit('.', 1)[-1].replace('_', ' ')}")
        section = build(context)
        context.sections[section.name] = section
        for name, write in section.files.items():
            write(context.out / name)
        tick(i, STEPS, f"{section.name.replace('_', ' ')} done")
    tick(STEPS - 1, STEPS, "writing the report")
    report = Report(TITLE, context.out)
    report.blocks = [block for name in ORDER for block in context.sections[name].blocks]
    report.write()
    tick(STEPS, STEPS, "report written")
    return ReproduceResult(
        out=context.out,
        figures=tuple(report.figures()),
        comparison=context.comparison().rows,
        claims=context.claims().claims,
        sections=tuple(context.sections[name] for name in ORDER),
    )
