"""The thesis's tabulated values, as shipped with the package.

The file ``data/thesis_values.json`` is a verbatim copy of the project's
``shared/thesis-values.json``: Table 4.1 (gel-filled glove), the ties used in
Sec. 4.1, the optimization bounds of Sec. 5.2, Tables 5.1-5.3, ISO 5349-1
Table A.2 and the ISO 8041 W_h filter constants. Values are read from there,
never retyped. ``data/thesis_quotes.json`` holds the thesis's own words that
``avglove reproduce``'s claims quote (:func:`thesis_quotes`).
"""

from __future__ import annotations

import copy
import json
from functools import lru_cache
from importlib import resources
from typing import Any

__all__ = ["thesis_values", "thesis_quotes", "table_set"]


@lru_cache(maxsize=2)
def _shipped(name: str) -> dict[str, Any]:
    """A JSON file of the package's ``data/``, parsed once."""
    return json.loads(resources.files("avglove").joinpath(f"data/{name}").read_text("utf-8"))


def _load() -> dict[str, Any]:
    return _shipped("thesis_values.json")


def thesis_values() -> dict[str, Any]:
    """Return a deep copy of the thesis's tabulated values.

    Returns
    -------
    dict
        The parsed ``thesis_values.json``; SI units (kg, N/m, N s/m, Hz).

    Examples
    --------
    >>> from avglove.thesis import thesis_values
    >>> thesis_values()["table_4_1_gel_glove"]["k_6"]
    454779
    """
    return copy.deepcopy(_load())


def thesis_quotes() -> dict[str, Any]:
    """Return a deep copy of the thesis's words its checked statements quote (``data/thesis_quotes.json``).

    Returns
    -------
    dict
        ``quotes`` (``{key: the words as printed}``) and ``trends`` (Sec. 4.2's trends on Figs. 4.4-4.5,
        each interval naming the key of its words).

    Examples
    --------
    >>> thesis_quotes()["quotes"]["fig_4_1_agreement"][:14]
    'From Fig. 4.1,'
    """
    return copy.deepcopy(_shipped("thesis_quotes.json"))


def table_set(range_name: str, set_name: str) -> tuple[dict[str, float], dict[str, float]]:
    """Return one Pareto set of Tables 5.1-5.3 as (parameters, objectives).

    Parameters
    ----------
    range_name : {"low", "medium", "high"}
        The frequency range (Table 5.1, 5.2 or 5.3).
    set_name : {"set1", "set2", "set3"}
        The row of the table.

    Returns
    -------
    parameters : dict
        The nine optimization variables as printed in the thesis.
    objectives : dict
        ``{"T_pw": ..., "T_fw": ...}`` as printed in the thesis.

    Examples
    --------
    >>> params, objectives = table_set("high", "set2")
    >>> objectives["T_fw"]
    0.2145
    """
    from .errors import AvgloveError

    tables = _load()["tables_5_1_to_5_3"]
    ranges = _load()["optimization"]["ranges_band_numbers"]
    if range_name not in ranges:
        raise AvgloveError(
            f"range_name = {range_name!r} is not a thesis range; allowed: {', '.join(map(repr, ranges))}"
        )
    if set_name not in tables[range_name]:
        raise AvgloveError(f"set_name = {set_name!r} is not in Table 5.x; allowed: 'set1', 'set2', 'set3'")
    columns = tables["columns"]
    row = tables[range_name][set_name]
    values = dict(zip(columns, (float(v) for v in row)))
    objectives = {name: values.pop(name) for name in ("T_pw", "T_fw")}
    return values, objectives
