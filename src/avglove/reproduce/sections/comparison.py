"""Every number the thesis states, against avglove: the tables of ``comparison.csv``."""

from __future__ import annotations

from ..comparison import INSENSITIVE_CHANGE, SHOWN_COLUMNS, SOURCES, Comparison, shown_cells
from ..context import Context, Section

_VERBS = {
    "agrees": ("agrees", "agree"),
    "insensitive": ("is insensitive", "are insensitive"),
    "documented choice": ("follows a documented choice", "follow a documented choice"),
    "disagrees": ("disagrees", "disagree"),
}
"""Each status as a verb, singular and plural, for the counts in words."""


def _counted(counts: dict[str, int]) -> str:
    """``{"agrees": 89, "disagrees": 0, ...}`` in words: "89 agree and ..." (statuses with none left out).

    Examples
    --------
    >>> _counted({"agrees": 89, "insensitive": 7, "documented choice": 1, "disagrees": 20})
    '89 agree, 7 are insensitive, 1 follows a documented choice and 20 disagree'
    >>> _counted({"agrees": 24, "insensitive": 0, "documented choice": 0, "disagrees": 0})
    'all 24 agree'
    """
    parts = [f"{n} {_VERBS[k][n != 1]}" for k, n in counts.items() if n]
    if len(parts) == 1:
        return f"all {parts[0]}" if sum(counts.values()) > 1 else parts[0]
    return ", ".join(parts[:-1]) + " and " + parts[-1]


NEEDS = "all"
"""It reads every section that runs before it (their comparison rows)."""


def section(context: Context) -> Section:
    """The comparison rows of every section, grouped, with the status counts; writes ``comparison.csv``.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section

    Examples
    --------
    >>> import tempfile
    >>> from avglove.reproduce.sections import modal
    >>> from avglove.reproduce.context import Context, Settings
    >>> context = Context(tempfile.mkdtemp(), Settings.quick_run())
    >>> context.sections['modal'] = modal.section(context)
    >>> s = section(context)
    >>> s.facts['thesis: agrees'], s.facts['thesis: documented choice'], s.facts['thesis rows']
    (1, 1, 2)
    """
    s = context.section("comparison")
    comparison = context.comparison()
    s.heading("Every number the thesis states, against avglove")
    s.files["comparison.csv"] = comparison.to_csv
    counts = {source: comparison.counts(source) for source in SOURCES}
    s.record({f"{source}: {k}": v for source, c in counts.items() for k, v in c.items()})
    s.record({"insensitive_change": INSENSITIVE_CHANGE})
    s.record({f"{source} rows": sum(c.values()) for source, c in counts.items()})
    s.text(
        "; ".join(
            f"Of the {sum(c.values())} {source} numbers, {_counted(c)}"
            for source, c in counts.items()
            if sum(c.values())
        )
        + f". Within each section the rows that disagree come first. Statuses ({Comparison.__module__}): agrees "
        "within the thesis's printed precision (half a unit of its last printed digit, the tolerance column) plus "
        "how precisely avglove knows its own number (the model tolerance: the solver's accuracy, the spread over the "
        "seeds, the rounding of the printed inputs); insensitive (the objectives change by less than "
        f"{INSENSITIVE_CHANGE:.1%} across the parameter's bounds, measured); documented choice (another documented "
        "convention reproduces the number; the note gives what it gives); disagrees."
    )
    for section, rows in comparison.grouped():
        s.table(
            list(SHOWN_COLUMNS[1:]),
            [shown_cells(r)[1:] for r in rows],
            caption=section,
        )
    return s
