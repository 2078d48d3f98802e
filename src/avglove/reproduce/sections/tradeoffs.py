"""What the thesis's optimized gloves cost outside the band each was optimized for."""

from __future__ import annotations

import numpy as np

from ...metrics.weighting import RANGES
from ...studies.tradeoffs import F_MAX_HZ, F_MIN_HZ, N_FREQUENCIES, trade_offs
from ..context import Context, Section

NEEDS = ("optimization",)
"""The sections whose results this one reads (:func:`avglove.reproduce.reproduce` runs them first)."""


def section(context: Context) -> Section:
    """The nine sets and the gel glove over the whole range: their largest T and T_pw, T_fw in every range.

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
    >>> s = section(context)
    >>> len(s.results['trade_offs'].rows), sorted(s.files)
    (10, ['tradeoffs.csv'])
    """
    s = context.section("tradeoffs")
    s.heading("What the optimized gloves cost outside their band")
    extra = {}
    if "optimization" in context.sections:  # avglove's own Set 2 of each range beside the thesis's sets
        optimization = context.results_of("optimization")
        seed = optimization["settings"].seed
        extra = {f"avglove {n} Set 2": (n, optimization["runs"][n][seed].set_design("set2")) for n in RANGES}
    costs = trade_offs(N_FREQUENCIES, extra)
    s.files["tradeoffs.csv"] = costs.to_csv
    s.results["trade_offs"] = costs
    s.record({"f_range_hz": (F_MIN_HZ, F_MAX_HZ), "n_frequencies": N_FREQUENCIES})

    def at(r: dict, key: str) -> str:
        return "-" if not np.isfinite(r[key]) else f"{r[key]:.3f} ({r[f'{key}_at_hz']:.4g})"

    s.table(
        [
            "glove",
            "largest T_p (Hz)",
            "largest T_f (Hz)",
            "largest T_p outside its band (Hz)",
            "largest T_f outside its band (Hz)",
            "low T_pw / T_fw",
            "medium T_pw / T_fw",
            "high T_pw / T_fw",
        ],
        [
            [
                r["glove"],
                at(r, "max_T_p"),
                at(r, "max_T_f"),
                at(r, "max_T_p_outside"),
                at(r, "max_T_f_outside"),
                *(f"{r[f'{n}_T_pw']:.4f} / {r[f'{n}_T_fw']:.4f}" for n in RANGES),
            ]
            for r in costs.rows
        ],
        caption="The nine sets of Tables 5.1-5.3 (tabulated parameters), avglove's Set 2 of each range and the gel "
        f"glove: the largest relative palm and finger transmissibility over {F_MIN_HZ:g}-{F_MAX_HZ:g} Hz "
        f"({N_FREQUENCIES:,} log-spaced frequencies) and where, the same outside the bands the glove was optimized "
        "for, and T_pw / T_fw in every range. Also in tradeoffs.csv.",
    )
    return s
