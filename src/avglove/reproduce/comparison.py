"""Every number the thesis states, against avglove: the tables of ``comparison.csv``."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..studies.comparison import INSENSITIVE_CHANGE, SOURCES
from .context import Context, Section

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
    >>> from avglove.reproduce import modal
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
        + ". Within each section the rows that disagree come first. Statuses (avglove.studies.comparison): agrees "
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


SHOWN_COLUMNS = (
    "section",
    "quantity",
    "source",
    "reference",
    "avglove",
    "rel. diff",
    "tolerance",
    "model tolerance",
    "status",
    "note",
)
"""The columns of a comparison row as a reader sees it (:func:`shown_cells`)."""


def shown_cells(row: Mapping[str, Any]) -> list[Any]:
    """One row of ``comparison.csv`` as a reader sees it: differences and tolerances as percentages.

    The reference and avglove's value stay numbers (a report table rounds them to
    :data:`~avglove.report.CELL_DIGITS`; ``comparison.csv`` keeps every digit).

    Parameters
    ----------
    row : mapping
        A row of :class:`~avglove.studies.comparison.Comparison` (the columns of ``comparison.csv``).

    Returns
    -------
    list
        Its cells in the order of :data:`SHOWN_COLUMNS`.

    Examples
    --------
    >>> shown_cells({"section": "s", "quantity": "q", "source": "thesis", "reference": 2.0, "avglove": 2.002,
    ...              "rel_diff": 0.001, "tolerance": 0.0025, "model_tolerance": 1e-12, "status": "agrees",
    ...              "note": ""})[4:8]
    [2.002, '+0.100%', '0.25%', '1e-10%']
    """
    return [
        row["section"],
        row["quantity"],
        row["source"],
        row["reference"],
        row["avglove"],
        f"{row['rel_diff']:+.3%}" if np.isfinite(row["rel_diff"]) else "- (reference 0)",
        _percent(row["tolerance"]),
        _percent(row["model_tolerance"]),
        row["status"],
        row["note"],
    ]


def write_shown_csv(comparison_csv: str | Path, path: str | Path) -> Path:
    r"""Write the rows of a ``comparison.csv`` as a reader sees them, for a page that embeds the table.

    Each row goes through :func:`shown_cells`; numbers keep :data:`~avglove.report.CELL_DIGITS`
    significant digits.

    Parameters
    ----------
    comparison_csv : path
        A ``comparison.csv`` written by ``avglove reproduce``.
    path : path
        The file written (atomically), with the columns :data:`SHOWN_COLUMNS`.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "c.csv").write_text(
    ...     "section,quantity,source,reference,avglove,rel_diff,tolerance,model_tolerance,status,note\n"
    ...     "s,q,thesis,2.0,2.0021234,0.0010617,0.0025,1e-12,agrees,\n")
    >>> write_shown_csv(folder / "c.csv", folder / "shown.csv").read_text().splitlines()[1]
    's,q,thesis,2,2.002,+0.106%,0.25%,1e-10%,agrees,'
    """
    import csv

    from ..report import CELL_DIGITS
    from ..results import write_csv

    numbers = ("reference", "avglove", "rel_diff", "tolerance", "model_tolerance")
    with open(comparison_csv, newline="", encoding="utf-8") as handle:
        rows = [
            {k: float(v) if k in numbers else v for k, v in row.items()} for row in csv.DictReader(handle)
        ]
    cells = [
        [f"{v:.{CELL_DIGITS}g}" if isinstance(v, float) else v for v in shown_cells(row)] for row in rows
    ]
    return write_csv(
        {name: np.array([row[i] for row in cells], dtype=object) for i, name in enumerate(SHOWN_COLUMNS)},
        path,
    )


def _percent(x: float) -> str:
    """A relative tolerance for a reader: two significant digits, as a percentage."""
    return "-" if not np.isfinite(x) else f"{100 * x:.2g}%"
