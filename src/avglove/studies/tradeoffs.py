"""What an optimized glove costs outside its band: the trade-offs of the thesis's nine sets.

Each set of Tables 5.1-5.3 is optimized for one range. For each, this gives
the largest relative palm and finger transmissibility over 4-1250 Hz and the
frequency where it occurs (a resonance the optimization band may hide), and
``T_pw``, ``T_fw`` of that glove in every range, beside the gel glove's.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.parameters import GEL_GLOVE
from ..metrics.transmissibility import transmissibility, weighted_transmissibility
from ..metrics.weighting import RANGES, band_centre_hz
from ..results import TabularResult, write_csv
from ..thesis import table_set

__all__ = ["TradeOffs", "trade_offs", "F_MIN_HZ", "F_MAX_HZ", "N_FREQUENCIES"]

F_MIN_HZ = 4.0
"""The lowest frequency searched for a resonance (Hz)."""
F_MAX_HZ = 1250.0
"""The highest frequency searched (Hz)."""
N_FREQUENCIES = 4000
"""Log-spaced frequencies over F_MIN_HZ-F_MAX_HZ (resolution 0.14%: fine enough for every resonance peak)."""


@dataclass(frozen=True, eq=False)
class TradeOffs(TabularResult):
    """One row per glove: the gel glove, then Sets 1-3 of each range.

    Attributes
    ----------
    rows : list of dict
        Per glove: its largest T_p and T_f over the frequencies and where, and T_pw, T_fw in every range.

    Examples
    --------
    >>> t = trade_offs(400)
    >>> sorted(t.rows[0])[:3]
    ['glove', 'high_T_fw', 'high_T_pw']
    """

    rows: list[dict[str, Any]]

    def columns(self) -> dict[str, np.ndarray]:
        return {key: np.array([r[key] for r in self.rows]) for key in self.rows[0]}

    def to_csv(self, path: Any) -> Any:
        """Write :meth:`columns` to a CSV file, a value that does not apply (the gel glove, optimized for no
        band, has nothing outside one) as an empty cell where the report prints ``-``; return its path."""
        return write_csv(self.columns(), path, missing="")


def trade_offs(
    n_frequencies: int = N_FREQUENCIES, extra: Mapping[str, tuple[str, Mapping[str, Any]]] | None = None
) -> TradeOffs:
    """The nine sets of Tables 5.1-5.3 (tabulated parameters) and the gel glove, over 4-1250 Hz and every range.

    For a glove optimized for a range, also its largest relative T outside that range's bands
    (``max_T_p_outside``, ``max_T_p_outside_at_hz``, likewise for T_f): what the band it was optimized for
    hides. NaN for the gel glove, which is optimized for none.

    Parameters
    ----------
    n_frequencies : int, default 4000
        Log-spaced frequencies over 4-1250 Hz (resolution 0.14%: fine enough for every resonance peak).
    extra : mapping of str to (str, mapping), optional
        More gloves: label to (the range it was optimized for, its parameters), after the thesis's.

    Returns
    -------
    TradeOffs
        One row per glove.

    Examples
    --------
    >>> t = trade_offs(400)
    >>> t.rows[0]["glove"], len(t.rows)
    ('gel glove (Table 4.1)', 10)
    >>> high = t.rows[-2]
    >>> high["glove"], high["max_T_f_outside_at_hz"] < 200
    ('high set2 (Tables 5.1-5.3)', True)
    """
    f = np.geomspace(F_MIN_HZ, F_MAX_HZ, int(n_frequencies))
    gloves = [("gel glove (Table 4.1)", "", GEL_GLOVE)]
    for range_name in RANGES:
        for set_name in ("set1", "set2", "set3"):
            params, _ = table_set(range_name, set_name)
            gloves.append(
                (f"{range_name} {set_name} (Tables 5.1-5.3)", range_name, GEL_GLOVE.replace(**params))
            )
    gloves += [(label, range_name, design) for label, (range_name, design) in (extra or {}).items()]
    rows = []
    for label, optimized_for, design in gloves:
        t = transmissibility(design, f)
        row: dict[str, Any] = {"glove": label, "optimized_for": optimized_for}
        if optimized_for:
            lo, hi = band_centre_hz(np.array(RANGES[optimized_for]))
            outside = (f < lo) | (f > hi)
        for site in ("palm", "finger"):
            T = t.site(site).relative
            i = int(np.argmax(T))
            row[f"max_T_{site[0]}"] = float(T[i])
            row[f"max_T_{site[0]}_at_hz"] = float(f[i])
            j = int(np.flatnonzero(outside)[np.argmax(T[outside])]) if optimized_for else None
            row[f"max_T_{site[0]}_outside"] = float(T[j]) if j is not None else float("nan")
            row[f"max_T_{site[0]}_outside_at_hz"] = float(f[j]) if j is not None else float("nan")
        for range_name in RANGES:
            w = weighted_transmissibility(design, range_name)
            row[f"{range_name}_T_pw"] = w.T_pw
            row[f"{range_name}_T_fw"] = w.T_fw
        rows.append(row)
    return TradeOffs(rows)
