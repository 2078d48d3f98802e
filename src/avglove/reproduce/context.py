"""What a section of ``avglove reproduce`` reads (:class:`Context`) and returns (:class:`Section`).

A section is a function ``section(context) -> Section`` in its own module of
:mod:`avglove.reproduce`. It computes its data, draws its figures (saved as it
adds them), and records its tables, its text, its rows of ``comparison.csv``,
its claims of ``claims.csv``, the named numbers its prose uses
(:attr:`Section.facts`) and the results later sections read
(:attr:`Section.results`). :func:`avglove.reproduce.reproduce` runs the
sections in the thesis's order and lays their blocks out into one report.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..metrics.balanced import RANDOM_STARTS
from ..optimize.settings import OptimizationSettings
from ..report import Report
from ..thesis import thesis_values
from .claims import Claim, ClaimBook
from .comparison import Comparison

__all__ = ["Context", "Section", "Settings"]


@dataclass(frozen=True)
class Settings:
    """The budgets and grids of a run: :meth:`full` (the default) or :meth:`quick` (``--quick``).

    Attributes
    ----------
    quick : bool
        Whether these are the ``--quick`` settings.
    n_frequencies : int
        Points of the figures' frequency grids.
    random_duration_s : float
        Length of the random-excitation record (s).
    damping_points : int
        Log-spaced damping values of the damping study.
    optimization : OptimizationSettings
        NSGA-II for the glove fronts (Sec. 5.2).
    absorber_optimization : OptimizationSettings
        NSGA-II for the absorber designs.
    sensitivity_max_samples : int or None
        Largest Sobol base sample (``None``: the study's own limit).
    fit_bootstrap : int
        Refits of the worked fit example's bootstrap.
    basin_starts : int
        Seeded random starts per band of the nonlinear absorber's basin check (besides the start from
        rest).
    absorber_levels_m : tuple of float
        Base displacement amplitudes of the nonlinear absorber (m).
    hand_fit_candidates : int
        Sobol candidates screened by each hand fitted to the ISO 10068 mean (``fit-hand --candidates``).

    Examples
    --------
    >>> quick = Settings.quick_run()
    >>> quick.quick, quick.n_frequencies, quick.optimization.pop_size
    (True, 200, 40)
    """

    quick: bool
    n_frequencies: int
    random_duration_s: float
    damping_points: int
    optimization: OptimizationSettings
    absorber_optimization: OptimizationSettings
    sensitivity_max_samples: int | None
    fit_bootstrap: int
    basin_starts: int
    absorber_levels_m: tuple[float, ...]
    hand_fit_candidates: int

    @classmethod
    def full(cls) -> Settings:
        """The settings of ``avglove reproduce``.

        Examples
        --------
        >>> Settings.full().optimization.pop_size
        200
        """
        return cls(
            quick=False,
            n_frequencies=500,
            random_duration_s=60.0,
            damping_points=400,
            optimization=OptimizationSettings(),
            absorber_optimization=OptimizationSettings(pop_size=60, n_generations=100),
            sensitivity_max_samples=None,
            fit_bootstrap=200,
            basin_starts=RANDOM_STARTS,
            absorber_levels_m=(0.002, 0.005, 0.01),
            hand_fit_candidates=4096,
        )

    @classmethod
    def quick_run(cls) -> Settings:
        """The settings of ``avglove reproduce --quick``: smaller budgets, coarser grids.

        Examples
        --------
        >>> Settings.quick_run().optimization.n_generations
        60
        """
        return cls(
            quick=True,
            n_frequencies=200,
            random_duration_s=10.0,
            damping_points=150,
            optimization=OptimizationSettings(pop_size=40, n_generations=60),
            absorber_optimization=OptimizationSettings(pop_size=30, n_generations=30),
            sensitivity_max_samples=2048,
            fit_bootstrap=20,
            basin_starts=2,
            absorber_levels_m=(0.002, 0.01),
            hand_fit_candidates=1024,
        )


@dataclass
class Section(Report):
    """One section of the report: its blocks, comparison rows, claims, facts, files and results.

    Figures are saved (``figures/<name>.png``, ``data/<name>.csv``) as they are
    added, as in :class:`~avglove.report.Report`; the blocks are laid out by
    :func:`avglove.reproduce.reproduce`.

    Attributes
    ----------
    title : str
        Unused by a section (``""``): the report's title is the report's.
    out : Path
        The report's folder, where figures and their data are saved.
    blocks : list of (str, object)
        Headings, paragraphs, tables and figures, as :class:`~avglove.report.Report` keeps them.
    name : str
        The section's module name (``"parametric"``), as the progress reports it.
    comparison : Comparison
        Its rows of ``comparison.csv``.
    claims : ClaimBook
        Its rows of ``claims.csv``.
    facts : dict
        The named numbers its prose uses (settings, constants, results), so
        that every number in its text can be traced to one.
    results : dict
        What later sections read (:meth:`Context.results_of`).
    files : dict of str to callable
        Files beside the report: name to ``writer(path)``.

    Examples
    --------
    >>> import tempfile
    >>> s = Section(name="demo", title="", out=tempfile.mkdtemp())
    >>> s.text(f"{s.fact('points', 3)} points")
    >>> s.blocks, s.facts
    ([('text', '3 points')], {'points': 3})
    """

    name: str = ""
    comparison: Comparison = field(default_factory=Comparison)
    claims: ClaimBook = field(default_factory=ClaimBook)
    facts: dict[str, Any] = field(default_factory=dict)
    results: dict[str, Any] = field(default_factory=dict)
    files: dict[str, Callable[[Path], Any]] = field(default_factory=dict)

    def fact(self, name: str, value: Any) -> Any:
        """Record ``value`` under ``name`` among the facts and return it (for use inside an f-string)."""
        self.facts[name] = value
        return value

    def record(self, facts: Mapping[str, Any]) -> None:
        """Record several facts at once (a call's settings, say)."""
        self.facts.update(facts)

    def nsga2(self, settings: OptimizationSettings, runs: Iterable[Any] = ()) -> str:
        """NSGA-II's budget and stop in words, recorded as facts; with ``runs``, the generations they took.

        Examples
        --------
        >>> import tempfile
        >>> s = Section(name="demo", title="", out=tempfile.mkdtemp())
        >>> print(s.nsga2(OptimizationSettings(pop_size=40, n_generations=60)))
        population 40, at most 60 generations, stopped once the archive's hypervolume grew by less than 2e-05 of itself over 50 generations
        """
        self.record(
            {
                "pop_size": settings.pop_size,
                "n_generations": settings.n_generations,
                "stop_tolerance": settings.stop_tolerance,
                "stop_window": settings.stop_window,
            }
        )
        if settings.stop_tolerance == 0:
            text = f"population {settings.pop_size}, {settings.n_generations} generations"
        else:
            text = (
                f"population {settings.pop_size}, at most {settings.n_generations} generations, stopped once "
                f"{settings.stop_condition}"
            )
        used = sorted(int(run.generations) for run in runs if run.generations is not None)
        if used:
            self.record({"generations_used": (used[0], used[-1])})
            text += (
                f"; the runs took {used[0]}"
                + (f"-{used[-1]}" if used[-1] != used[0] else "")
                + " generations"
            )
        return text

    def prose(self) -> Iterator[str]:
        """Every text written for a reader: headings, paragraphs, table and figure captions."""
        for kind, value in self.blocks:
            if kind == "heading":
                yield value[1]
            elif kind == "text":
                yield value
            elif kind == "table":
                if value[2]:
                    yield value[2]
            else:
                yield value[1]

    def cells(self) -> Iterator[str]:
        """Every cell of every table (data, not prose)."""
        for kind, value in self.blocks:
            if kind == "table":
                yield from value[0]
                for row in value[1]:
                    yield from row


@dataclass
class Context:
    """What every section reads: the folder, the settings, the thesis's values and the sections run so far.

    Attributes
    ----------
    out : Path
        The report's folder.
    settings : Settings
        Budgets and grids (``--quick`` or not).
    values : dict
        The thesis's tables (:func:`avglove.thesis.thesis_values`).
    sections : dict of str to Section
        The sections run so far, by name.

    Examples
    --------
    >>> import tempfile
    >>> context = Context(tempfile.mkdtemp(), Settings.quick_run())
    >>> context.quick, context.values["figure_4_1_excitation"]["omega_rad_s"], context.comparison().rows
    (True, 40.0, [])
    """

    out: Path
    settings: Settings
    values: dict[str, Any] = field(default_factory=thesis_values)
    sections: dict[str, Section] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.out = Path(self.out)

    @property
    def quick(self) -> bool:
        """Whether this is a ``--quick`` run."""
        return self.settings.quick

    def section(self, name: str) -> Section:
        """A new, empty section named ``name`` writing into :attr:`out`."""
        return Section(name=name, title="", out=self.out)

    def results_of(self, name: str) -> dict[str, Any]:
        """The results of the section ``name``; it must have run already."""
        if name not in self.sections:
            raise KeyError(
                f"section {name!r} has not run yet; run so far: {', '.join(self.sections) or 'none'}"
            )
        return self.sections[name].results

    def comparison(self) -> Comparison:
        """Every comparison row of the sections run so far, in their order."""
        rows = [row for s in self.sections.values() for row in s.comparison.rows]
        return Comparison(rows=rows)

    def claims(self) -> ClaimBook:
        """Every claim of the sections run so far, in their order."""
        claims: list[Claim] = [c for s in self.sections.values() for c in s.claims.claims]
        return ClaimBook(claims=claims)
