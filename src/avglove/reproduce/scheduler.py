"""How ``reproduce`` runs its sections: in the thesis's order, or several at once on the cores.

The sections are the modules of :mod:`avglove.reproduce.sections`, named once, in the order they run, in
:data:`SECTION_MODULES`; each module's ``section(context) -> Section`` computes, draws and decides its
claims. What the scheduling reads from a section's module:

- ``NEEDS``: the sections it reads (``"all"``: every section before it);
- ``RUN_S``: its measured run time (the longest start first);
- ``OWN_PROCESSES``: its runs take every core themselves (it runs alone, in this process);
- ``SHOWN_AFTER``: the section the report shows it after, where that is not its place in the run;
- ``FIGURES``: the figures it writes.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from .claims import ClaimBook
from .context import Context, Section, Settings

__all__ = ["SECTION_MODULES", "SECTIONS", "ORDER", "STEPS", "FIGURES", "compute"]

SECTION_MODULES = (
    "introduction",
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
    "hands",
    "screening",
    "claims",
    "comparison",
    "summary",
)
"""The section modules of :mod:`avglove.reproduce.sections`, in the order they run (the thesis's): a
section may read the results of those before it."""

_MODULES = {name: importlib.import_module(f"{__package__}.sections.{name}") for name in SECTION_MODULES}

SECTIONS: tuple[Callable[[Context], Section], ...] = tuple(_MODULES[name].section for name in SECTION_MODULES)
"""Each section's function, in the order they run."""


def _shown_order(names: Sequence[str]) -> tuple[str, ...]:
    """The report's order: the run's, each section with a ``SHOWN_AFTER`` moved after that section."""
    order = [n for n in names if not hasattr(_MODULES[n], "SHOWN_AFTER")]
    for name in names:
        after = getattr(_MODULES[name], "SHOWN_AFTER", None)
        if after is not None:
            order.insert(order.index(after) + 1, name)
    return tuple(order)


ORDER = _shown_order(SECTION_MODULES)
"""The sections in the order the report shows them (by :attr:`Section.name`): the summary, computed last
from every other section, right after the opening."""

STEPS = len(SECTIONS) + 1
"""Progress steps of :func:`~avglove.reproduce.reproduce`: one per section, and the report's writing."""

FIGURES = tuple(figure for name in ORDER for figure in getattr(_MODULES[name], "FIGURES", ()))
"""Every figure ``reproduce`` writes (``figures/<name>.png`` and ``data/<name>.csv``), each declared by the
section that draws it."""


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
    their :attr:`~avglove.reproduce.claims.Claim.recheck` (a closure over the section's data, which stays
    there)."""
    context = Context(out=out, settings=settings)
    context.sections.update(read)
    worker = isinstance(build, str)
    if worker:
        build = _MODULES[build].section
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


def compute(context: Context, tick: Callable[[int, int, str], None], processes: int | None) -> None:
    """Every section into ``context.sections``, in the order of :data:`SECTIONS`.

    With more than one process: every section whose reads (its module's ``NEEDS``) are done starts at
    once, the longest first (its module's ``RUN_S``), in a worker process; one that takes every core
    itself (``OWN_PROCESSES``: the optimization) or reads every section before it (``NEEDS = "all"``)
    runs here meanwhile. With one, they run here one after the other.

    Parameters
    ----------
    context : Context
        The run's folder and settings; its ``sections`` are filled.
    tick : callable
        ``tick(i, n, label)`` as the sections start and end (progress).
    processes : int or None
        Worker processes (None: the cores); 1 runs every section here.

    Returns
    -------
    None
    """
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
    """:func:`compute` on several processes: the pool's sections and this process's, overlapped.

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
