"""Every statement of the thesis's text about its figures, checked: the table of ``claims.csv``."""

from __future__ import annotations

from ..studies import claims as thesis_claims
from .context import Context, Section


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
    >>> from avglove.reproduce import time_domain
    >>> from avglove.reproduce.context import Context, Settings
    >>> context = Context(tempfile.mkdtemp(), Settings.quick_run())
    >>> context.sections['time_domain'] = time_domain.section(context)
    >>> s = section(context)
    >>> sorted(s.files), len(s.blocks[1][1][1])
    (['claims.csv'], 1)
    """
    s = context.section("claims")
    book = context.claims()
    s.heading("Every statement of the thesis's text about its figures, checked")
    s.files["claims.csv"] = book.write
    s.record(
        {
            "trend_share": thesis_claims.TREND_SHARE,
            "no_trend_share": thesis_claims.NO_TREND_SHARE,
            "negligible": thesis_claims.NEGLIGIBLE,
            "fair": thesis_claims.FAIR,
        }
    )
    s.table(
        ["figure", "claim", "holds", "evidence"],
        [[c.figure, c.claim, "yes" if c.holds else "no", c.evidence] for c in book.claims],
        caption=f"Also in claims.csv. Rules (avglove.studies.claims): a trend holds at "
        f"{thesis_claims.TREND_SHARE:.0%} or more of an interval's frequency points, 'no trend' below "
        f"{thesis_claims.NO_TREND_SHARE:.0%} monotone, 'no significant effect' within "
        f"{thesis_claims.NEGLIGIBLE:.0%}, 'fairly follows' within {thesis_claims.FAIR:.0%}.",
    )
    return s
