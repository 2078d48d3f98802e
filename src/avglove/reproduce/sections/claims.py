"""Every statement of the thesis's text about its figures, checked: the table of ``claims.csv``."""

from __future__ import annotations

from .. import claims as ledger
from ..context import Context, Section

NEEDS = "all"
"""It reads every section that runs before it (their claims)."""


def section(context: Context) -> Section:
    """The claims of every section so far, with the rules that decide them; writes ``claims.csv``.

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
    >>> from avglove.reproduce.sections import time_domain
    >>> from avglove.reproduce.context import Context, Settings
    >>> context = Context(tempfile.mkdtemp(), Settings.quick_run())
    >>> context.sections['time_domain'] = time_domain.section(context)
    >>> s = section(context)
    >>> sorted(s.files), len(s.blocks[2][1][1])
    (['claims.csv'], 1)
    """
    s = context.section("claims")
    book = context.claims()
    c = ledger
    s.heading("Every statement of the thesis's text about its figures, checked")
    s.files["claims.csv"] = book.to_csv
    s.record(
        {
            "trend_share": c.TREND_SHARE,
            "no_trend_share": c.NO_TREND_SHARE,
            "negligible": c.NEGLIGIBLE,
            "fair": c.FAIR,
            "as_drawn": c.AS_DRAWN,
            "near_bound": c.NEAR_BOUND,
            "grid_tol": c.GRID_TOL,
            "readings": [r.name for r in c.READINGS],
        }
    )
    reports = [r.name for r in c.READINGS if r is next(q for q in c.READINGS if q.kind == r.kind)]
    s.text(
        f"Each row quotes the thesis and tests what its words say ({ledger.__name__}): a trend holds over "
        f"{c.TREND_SHARE:.0%} or more of its interval, 'no specific trend' below {c.NO_TREND_SHARE:.0%} monotone, "
        "'performs better' on the band's weighted value, 'at most frequencies' over more than half the band, a "
        f"description of a drawn curve on the curve as drawn (a difference or a peak shows from {c.AS_DRAWN:.0%} of "
        f"the axis), 'no significant effect' within {c.NEGLIGIBLE:.0%}, 'fairly' within {c.FAIR:.0%}, 'close to a "
        f"bound' within {c.NEAR_BOUND:.0%} of the variable's span. Shares of an interval are integrals on the "
        "frequency axis of the thesis's figure (linear for Figs. 4.2, 4.4 and 4.5, log otherwise), on grids refined "
        f"until the share changes by less than {c.GRID_TOL:.0%}; the evidence names the grid. The verdict is that of "
        f"the report's reading ({'; '.join(reports)}); 'holds under' lists every reading under which it holds, of "
        f"{'; '.join(r.name for r in c.READINGS)}."
    )
    s.table(
        ["figure", "section", "claim", "holds", "holds under", "evidence"],
        [
            [
                x.figure,
                x.section,
                x.claim,
                "yes" if x.holds else "no",
                "; ".join(x.holds_under) or "none",
                x.evidence,
            ]
            for x in book.claims
        ],
        caption="Also in claims.csv, with the thesis's words (thesis_text).",
    )
    return s
