"""``avglove reproduce``: every study, figure and table of the thesis, in one report.

Writes ``DIR/report.html`` (self-contained), ``DIR/report.md``,
``DIR/figures/*.png`` with their data in ``DIR/data/*.csv``,
``DIR/claims.csv`` (``figure,claim,holds,evidence``: every statement of the
thesis's text about a figure, checked, :mod:`avglove.reproduce.claims`),
``DIR/comparison.csv`` (every number the thesis states beside avglove's,
:mod:`avglove.reproduce.comparison`) and ``DIR/tradeoffs.csv``.

The package's rooms:

- this module, its face: :func:`reproduce` and what it returns;
- :mod:`~avglove.reproduce.scheduler`: the sections named once, in the order they run, and how they run
  (several at once on the cores, each once the sections its module's ``NEEDS`` names have run);
- :mod:`~avglove.reproduce.context`: what a section is given and what it returns;
- the two ledgers, :mod:`~avglove.reproduce.claims` (the thesis's statements, each checked at the strength
  of its words) and :mod:`~avglove.reproduce.comparison` (its numbers beside avglove's);
- :mod:`avglove.reproduce.sections`: a module per section of the report, each with a function
  ``section(context) -> Section`` that computes its data, draws its figures, writes its text from that
  data and decides its own claims.

A new study is a new module in ``sections/`` and its name in
:data:`~avglove.reproduce.scheduler.SECTION_MODULES`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..report import Report
from .context import Context, Section, Settings
from .scheduler import FIGURES, ORDER, SECTIONS, STEPS, compute

__all__ = ["reproduce", "FIGURES", "ReproduceResult", "SECTIONS", "ORDER", "STEPS", "TITLE"]

TITLE = "avglove: reproducing the thesis"
"""The report's title."""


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
    processes: int | None = None,
) -> ReproduceResult:
    """Run every study of the thesis and write the report into ``out``.

    Sections that do not read each other run at once on the cores, each in a fresh worker process, the
    optimization (whose runs take the cores themselves) here meanwhile; the report is the same, byte for
    byte, as with ``processes=1`` (tested).

    Parameters
    ----------
    out : path
        The output folder (created).
    quick : bool
        :meth:`Settings.quick_run`: a smaller optimization (population 40, 60
        generations), a 10 s random record and coarser grids.
    on_step : callable, optional
        ``on_step(i, n, label)`` as the steps go: ``i`` done, label ``"computing <section>"`` or
        ``"computing <k> sections at once"`` while they run and ``"<section> done"`` after each; progress.
    processes : int, optional
        Worker processes for the sections that run at once (default: the cores); 1 runs every section
        here, one after the other in the order of :data:`SECTIONS`.

    Returns
    -------
    ReproduceResult
    """
    context = Context(out=Path(out), settings=Settings.quick_run() if quick else Settings.full())
    tick = on_step or (lambda i, n, label: None)
    compute(context, tick, processes)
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
