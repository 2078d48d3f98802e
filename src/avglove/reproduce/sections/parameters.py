"""Table 4.1: the gel-filled glove, and the values the thesis ties to it."""

from __future__ import annotations

from ...core.parameters import GEL_GLOVE, TIES, parameter_unit
from ...report import spelled
from ..context import Context, Section


def section(context: Context) -> Section:
    """The parameters of the gel glove with their units and where each comes from.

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
    >>> from avglove.reproduce.context import Context, Settings
    >>> context = Context(tempfile.mkdtemp(), Settings.quick_run())
    >>> section(context).blocks[0]
    ('heading', (2, 'Parameters (Table 4.1)'))
    """
    s = context.section("parameters")
    s.heading("Parameters (Table 4.1)")
    table = context.values["table_4_1_gel_glove"]
    rows = [
        [
            name,
            GEL_GLOVE[name],
            parameter_unit(name),
            "Table 4.1"
            if name in table
            else f"= {next(s for s, t in TIES.items() if t == name)} (Sec. 4.1 tie)",
        ]
        for name in GEL_GLOVE.names()
    ]
    tied = s.fact("tied", sum(name not in table for name in GEL_GLOVE.names()))
    s.table(
        ["parameter", "value", "unit", "source"],
        rows,
        caption=f"The gel-filled glove of Table 4.1; the {spelled(tied)} untabulated values are tied "
        "as in Sec. 4.1.",
    )
    return s
