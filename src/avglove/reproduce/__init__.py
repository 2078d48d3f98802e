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
:data:`SECTIONS` lists them in the thesis's order (each runs once the sections its module's ``NEEDS``
names have run, several at once on the cores); :data:`ORDER` lays them out,
the summary (computed last, from every other section) after the opening. A new
study is a new module and a line in each.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..report import Report
from ..studies.claims import ClaimBook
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


def _module(build: Callable[[Context], Section]) -> Any:
    import sys

    return sys.modules[build.__module__]


def _needs(build: Callable[[Context], Section], before: Sequence[str]) -> set[str]:
    """The sections a section reads (its module's ``NEEDS``; ``"all"``: every section before it)."""
    declared = getattr(_module(build), "NEEDS", ())
    return set(before) if declared == "all" else set(declared)


def _name(build: Callable[[Context], Section]) -> str:
    return build.__module__.rsplit(".", 1)[-1]


def _run_section(
    build: Callable[[Context], Section] | str, out: Path, settings: Settings, read: dict[str, Section]
) -> Section:
    """One section, computed, its figures and files written: here (``build``, its function) or in a
    worker (``build``, its module's name: the worker runs that module's ``section``).

    ``read`` holds the sections it reads. Its files are written here (a writer does not travel between
    processes), so the section returned has none left to write; from a worker, its claims come without
    their :attr:`~avglove.studies.claims.Claim.recheck` (a closure over the section's data, which stays
    there)."""
    import importlib

    context = Context(out=out, settings=settings)
    context.sections.update(read)
    worker = isinstance(build, str)
    if worker:
        build = importlib.import_module(f"{__name__}.{build}").section
    section = build(context)
    for name, write in section.files.items():
        write(out / name)
    section.files = {}
    return _portable(section) if worker else section


def _portable(section: Section) -> Section:
    """The section as it travels between processes: its claims without their rechecks (closures)."""
    import dataclasses

    claims = ClaimBook([dataclasses.replace(c, recheck=None) for c in section.claims.claims])
    return dataclasses.replace(section, claims=claims)


def _compute(context: Context, tick: Callable[[int, int, str], None], processes: int | None) -> None:
    """Every section into ``context.sections``, in the order of :data:`SECTIONS`.

    With more than one process: every section whose reads (its module's ``NEEDS``) are done starts at
    once, the longest first (its module's ``RUN_S``), in a worker process; one that takes every core
    itself (``OWN_PROCESSES``: the optimization) or reads every section before it (``NEEDS = "all"``)
    runs here meanwhile. With one, they run here one after the other."""
    import os

    order = [_name(build) for build in SECTIONS]
    needs = {name: _needs(build, order[:i]) for i, (name, build) in enumerate(zip(order, SECTIONS))}
    count = (os.cpu_count() or 1) if processes is None else processes
    done: dict[str, Section] = {}

    def read(name: str, portable: bool) -> dict[str, Section]:
        return {n: _portable(done[n]) if portable else done[n] for n in order if n in needs[name]}

    def finished(section: Section) -> None:
        done[section.name] = section
        tick(len(done), STEPS, f"{section.name.replace('_', ' ')} done")

    if count <= 1:
        for name, build in zip(order, SECTIONS):
            tick(len(done), STEPS, f"computing {name.replace('_', ' ')}")
            finished(_run_section(build, context.out, context.settings, read(name, False)))
    else:
        _overlapped(context, count, needs, done, read, finished, tick)
    context.sections = {n: done[n] for n in order}


def _overlapped(
    context: Context,
    processes: int,
    needs: dict[str, set[str]],
    done: dict[str, Section],
    read: Callable[[str, bool], dict[str, Section]],
    finished: Callable[[Section], None],
    tick: Callable[[int, int, str], None],
) -> None:
    """:func:`_compute` on several processes: the pool's sections and this process's, overlapped.

    ``done`` fills through ``finished`` as the sections end."""
    from concurrent.futures import FIRST_COMPLETED, wait

    from ..parallel.processes import process_pool

    pending = list(SECTIONS)
    running: dict[Any, str] = {}
    with process_pool(processes) as pool:
        while pending or running:
            ready = [b for b in pending if needs[_name(b)] <= done.keys()]
            here = [b for b in ready if _runs_here(b)]
            for build in sorted((b for b in ready if b not in here), key=_longest_first):
                name = _name(build)
                future = pool.submit(_run_section, name, context.out, context.settings, read(name, True))
                running[future] = name
                pending.remove(build)
            if here:
                build = here[0]
                pending.remove(build)
                tick(len(done), STEPS, f"computing {_name(build).replace('_', ' ')}")
                finished(_run_section(build, context.out, context.settings, read(_name(build), False)))
                continue
            if not running:  # pragma: no cover - a NEEDS that names no section before it
                raise RuntimeError(f"no section can start: {[_name(b) for b in pending]} wait on each other")
            tick(len(done), STEPS, f"computing {len(running)} sections at once")
            ends, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in ends:
                running.pop(future)
                finished(future.result())


def _runs_here(build: Callable[[Context], Section]) -> bool:
    """Whether a section runs in this process: its runs take every core, or it reads every section."""
    module = _module(build)
    return bool(getattr(module, "OWN_PROCESSES", False)) or getattr(module, "NEEDS", ()) == "all"


def _longest_first(build: Callable[[Context], Section]) -> float:
    return -float(getattr(_module(build), "RUN_S", 0.0))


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
    _compute(context, tick, processes)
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
