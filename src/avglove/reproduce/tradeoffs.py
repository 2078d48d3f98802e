"""What the thesis's optimized gloves cost outside the band each was optimized for."""

from __future__ import annotations

from ..metrics.weighting import RANGES
from ..studies.tradeoffs import F_MAX_HZ, F_MIN_HZ, N_FREQUENCIES, trade_offs
from .context import Context, Section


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
    costs = trade_offs(N_FREQUENCIES)
    s.files["tradeoffs.csv"] = costs.to_csv
    s.results["trade_offs"] = costs
    s.record({"f_range_hz": (F_MIN_HZ, F_MAX_HZ), "n_frequencies": N_FREQUENCIES})
    s.table(
        [
            "glove",
            "largest T_p (Hz)",
            "largest T_f (Hz)",
            "low T_pw / T_fw",
            "medium T_pw / T_fw",
            "high T_pw / T_fw",
        ],
        [
            [
                r["glove"],
                f"{r['max_T_p']:.3f} ({r['max_T_p_at_hz']:.4g})",
                f"{r['max_T_f']:.3f} ({r['max_T_f_at_hz']:.4g})",
                *(f"{r[f'{n}_T_pw']:.4f} / {r[f'{n}_T_fw']:.4f}" for n in RANGES),
            ]
            for r in costs.rows
        ],
        caption="The nine sets of Tables 5.1-5.3 (tabulated parameters) and the gel glove: the largest "
        f"relative palm and finger transmissibility over {F_MIN_HZ:g}-{F_MAX_HZ:g} Hz ({N_FREQUENCIES:,} "
        "log-spaced frequencies) and where, "
        "and T_pw / T_fw in every range. Also in tradeoffs.csv.",
    )
    return s
