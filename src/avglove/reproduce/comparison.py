"""Every number the thesis states, against avglove: the tables of ``comparison.csv``."""

from __future__ import annotations

import numpy as np

from ..studies.comparison import INSENSITIVE_CHANGE
from .context import Context, Section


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
    >>> s.facts['agrees'], s.facts['documented choice']
    (1, 1)
    """
    s = context.section("comparison")
    comparison = context.comparison()
    s.heading("Every number the thesis states, against avglove")
    s.files["comparison.csv"] = comparison.write
    counts = comparison.counts()
    s.record(counts)
    s.record({"insensitive_change": INSENSITIVE_CHANGE})
    s.text(
        "Status counts: " + ", ".join(f"{k} {v}" for k, v in counts.items()) + ". Within each section the "
        "rows that disagree come first. Statuses (avglove.studies.comparison): agrees within the tolerance; "
        f"thesis rounding; insensitive (the objectives change by less than {INSENSITIVE_CHANGE:.1%} across the "
        "parameter's bounds, measured); documented choice; disagrees."
    )
    for section, rows in comparison.grouped():
        s.table(
            ["quantity", "source", "reference", "avglove", "rel. diff", "tolerance", "status", "note"],
            [
                [
                    r["quantity"],
                    r["source"],
                    r["reference"],
                    r["avglove"],
                    f"{r['rel_diff']:+.3%}" if np.isfinite(r["rel_diff"]) else "- (reference 0)",
                    f"{r['tolerance']:.1%}",
                    r["status"],
                    r["note"],
                ]
                for r in rows
            ],
            caption=section,
        )
    return s
