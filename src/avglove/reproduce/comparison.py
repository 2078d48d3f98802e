"""Every number the thesis states, beside avglove's, with a status that says why they differ.

``comparison.csv`` has the columns :data:`COLUMNS`: ``source`` is ``thesis`` or
the standard a reference value comes from (``ISO 5349-1``); ``tolerance`` is
the thesis's printed precision, half a unit of the last digit it prints,
relative to the value; ``model_tolerance`` is how precisely avglove's own
number is known (the solver's accuracy, the spread over seeds of an
optimization, the rounding of the printed inputs it was computed from), also
relative. ``status`` is one of :data:`STATUSES`:

- ``agrees``: ``|avglove - reference|`` is within the printed precision plus
  the model tolerance;
- ``insensitive``: a set's parameter value where the objectives change by less
  than :data:`INSENSITIVE_CHANGE` across the parameter's whole bounds
  (measured, see :func:`insensitive_variables`), so the front does not
  determine it;
- ``documented choice``: the thesis leaves a convention open and another
  documented one reproduces its number within that precision; the note says
  which, and the number it gives (``reproduced by NAME: VALUE``);
- ``disagrees``: none of these; the note says what is known.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..results import TabularResult

__all__ = [
    "STATUSES",
    "COLUMNS",
    "SOURCES",
    "INSENSITIVE_CHANGE",
    "Comparison",
    "printed_precision",
    "insensitive_variables",
    "one_at_a_time_changes",
]

STATUSES = ("agrees", "insensitive", "documented choice", "disagrees")
"""The statuses of a row, in the order the report counts them."""
SOURCES = ("thesis", "ISO 5349-1")
"""Where a reference value comes from."""
INSENSITIVE_CHANGE = 1e-3
"""Largest relative change of the objectives across a variable's bounds for status ``insensitive``."""
COLUMNS = (
    "section",
    "quantity",
    "source",
    "reference",
    "avglove",
    "rel_diff",
    "tolerance",
    "model_tolerance",
    "status",
    "note",
)
"""The columns of ``comparison.csv``."""


def printed_precision(value: float, decimals: int | None = None) -> float:
    """Half a unit of the last digit of ``value`` as the thesis prints it, as an absolute value.

    Below 1e5 the shortest repr's decimals count (``0.3135``: 0.00005; ``70``: 0.5);
    from 1e5 the thesis prints ``m(10^e)``, so the mantissa's do, a bare ``10^e``
    read as ``1.0(10^e)``. ``decimals`` overrides (the objectives print four).

    Parameters
    ----------
    value : float
        The number.
    decimals : int, optional
        Its printed decimals, where the stored value lost trailing zeros.

    Returns
    -------
    float
        Half a unit of its last printed digit.

    Examples
    --------
    >>> printed_precision(0.3135), printed_precision(70.0), printed_precision(0.963, decimals=4)
    (5e-05, 0.5, 5e-05)
    >>> printed_precision(975000.0), printed_precision(100000.0)
    (500.0, 5000.0)
    """
    if decimals is not None:
        return 0.5 * 10.0 ** (-decimals)
    v = abs(float(value))
    if v >= 1e5:
        exponent = int(np.floor(np.log10(v)))
        mantissa = repr(round(v / 10**exponent, 12))
        places = max(len(mantissa.split(".")[1].rstrip("0")) if "." in mantissa else 0, 1)
        return 0.5 * 10.0 ** (exponent - places)
    text = repr(v)
    places = len(text.split(".")[1].rstrip("0")) if "." in text and "e" not in text else 0
    return 0.5 * 10.0 ** (-places)


@dataclass
class Comparison(TabularResult):
    """The rows of ``comparison.csv``, added section by section.

    Attributes
    ----------
    rows : list of dict
        The rows added so far (:data:`COLUMNS`).

    Examples
    --------
    >>> c = Comparison()
    >>> row = c.add("Table 5.1", "set1 T_pw", 0.8421, 0.84212, model_tolerance=1e-9)
    >>> row["status"], c.counts()["agrees"]
    ('agrees', 1)
    >>> c.add("Sec. 4.3", "boundary (Hz)", 43.0, 43.88, alternatives={"the relative peak": 43.2})["status"]
    'documented choice'
    """

    rows: list[dict[str, Any]] = field(default_factory=list)

    def add(
        self,
        section: str,
        quantity: str,
        reference: float,
        avglove: float,
        *,
        model_tolerance: float = 0.0,
        decimals: int | None = None,
        exact: bool = False,
        alternatives: Mapping[str, float] | None = None,
        insensitive: bool = False,
        source: str = "thesis",
        note: str = "",
    ) -> dict[str, Any]:
        """Add a row; its status follows from the printed precision, the model tolerance and the alternatives.

        Parameters
        ----------
        section, quantity : str
            Where the number is, and what it is.
        reference, avglove : float
            The thesis's (or the standard's) number and avglove's.
        model_tolerance : float
            How precisely avglove's number is known, relative.
        decimals : int, optional
            The reference's printed decimals, where the stored value lost trailing zeros.
        exact : bool
            The printed value is exact (a value printed as one of its bounds is that bound).
        alternatives : mapping of str to float, optional
            Other documented conventions and the number each gives: the first within the precision makes
            the row a ``documented choice``.
        insensitive : bool
            The objectives do not determine this value (a set's parameter): ``insensitive`` unless it agrees.
        source : str
            One of :data:`SOURCES`.
        note : str
            What else is known.

        Returns
        -------
        dict
            The row.
        """
        if source not in SOURCES:
            raise ValueError(f"source = {source!r} is not allowed; allowed: {', '.join(SOURCES)}")
        reference, avglove = float(reference), float(avglove)
        precision = 0.0 if exact else printed_precision(reference, decimals)

        def within(value: float) -> bool:
            return bool(
                np.isfinite(value) and abs(value - reference) <= precision + model_tolerance * abs(value)
            )

        rel = avglove / reference - 1 if reference != 0 else float("nan")
        reproducing = next(((k, v) for k, v in (alternatives or {}).items() if within(v)), None)
        if within(avglove):
            status = "agrees"
        elif insensitive:
            status = "insensitive"
        elif reproducing is not None:
            status = "documented choice"
            note = "; ".join(x for x in (note, f"reproduced by {reproducing[0]}: {reproducing[1]:.6g}") if x)
        else:
            status = "disagrees"
        row = {
            "section": section,
            "quantity": quantity,
            "source": source,
            "reference": reference,
            "avglove": avglove,
            "rel_diff": rel,
            "tolerance": precision / abs(reference) if reference != 0 else float("nan"),
            "model_tolerance": float(model_tolerance),
            "status": status,
            "note": note,
            "precision": precision,
        }
        self.rows.append(row)
        return row

    def columns(self) -> dict[str, np.ndarray]:
        """The columns of ``comparison.csv`` (:data:`COLUMNS`)."""
        text = COLUMNS[:3] + COLUMNS[8:]
        return {k: np.array([r[k] for r in self.rows], dtype=object if k in text else float) for k in COLUMNS}

    def grouped(self) -> list[tuple[str, list[dict[str, Any]]]]:
        """Rows by section in the order added; within a section, disagreements first, then by status."""
        order = {s: i for i, s in enumerate(reversed(STATUSES))}
        sections: dict[str, list[dict[str, Any]]] = {}
        for row in self.rows:
            sections.setdefault(row["section"], []).append(row)
        return [(name, sorted(rows, key=lambda r: order[r["status"]])) for name, rows in sections.items()]

    def counts(self, source: str | None = None) -> dict[str, int]:
        """Rows per status, of one ``source`` or of all."""
        rows = [r for r in self.rows if source is None or r["source"] == source]
        return {s: sum(r["status"] == s for r in rows) for s in STATUSES}


def one_at_a_time_changes(
    X: np.ndarray, names: Sequence[str], lower: np.ndarray, upper: np.ndarray, evaluate: Any, n: int = 25
) -> dict[str, np.ndarray]:
    """For one design ``X``, each objective's largest relative change as each variable spans its bounds.

    ``evaluate(Y)`` returns objectives (rows, k); the result holds, per
    variable, an array of k changes. Stiffness and damping are spanned
    log-uniformly (from 1e-6 of the upper bound where the lower is 0), masses
    linearly, ``n`` points each.

    Parameters
    ----------
    X : ndarray, shape (k,)
        The design.
    names : sequence of str
        Its variables.
    lower, upper : ndarray, shape (k,)
        Their bounds.
    evaluate : callable
        ``evaluate(Y)`` of designs (rows, k) returning objectives (rows, m).
    n : int, default 25
        Points across each variable's bounds.

    Returns
    -------
    dict of str to ndarray
        Per variable, the largest relative change of each objective (m,).

    Examples
    --------
    >>> import numpy as np
    >>> changes = one_at_a_time_changes(np.array([1.0, 1.0]), ["m_a", "m_b"], np.array([1.0, 1.0]),
    ...                                 np.array([2.0, 2.0]), lambda Y: Y[:, :1] * 1.0)
    >>> {k: v.tolist() for k, v in changes.items()}
    {'m_a': [1.0], 'm_b': [0.0]}
    """
    X = np.asarray(X, dtype=float)
    base = evaluate(X[None, :])[0]
    out = {}
    for j, name in enumerate(names):
        lo, hi = float(lower[j]), float(upper[j])
        grid = np.linspace(lo, hi, n) if name.startswith("m_") else np.geomspace(max(lo, hi * 1e-6), hi, n)
        Y = np.repeat(X[None, :], n, axis=0)
        Y[:, j] = grid
        out[name] = np.max(np.abs(evaluate(Y) / base - 1), axis=0)
    return out


def insensitive_variables(
    X: np.ndarray, names: Sequence[str], lower: np.ndarray, upper: np.ndarray, evaluate: Any, n: int = 25
) -> dict[str, float]:
    """For one design ``X``, the largest relative change of the objectives as each variable spans its bounds.

    The largest over the objectives of :func:`one_at_a_time_changes`. A
    variable whose change is below a tolerance does not shape the front
    there: its value is free.

    Parameters
    ----------
    X : ndarray, shape (k,)
        The design.
    names : sequence of str
        Its variables.
    lower, upper : ndarray, shape (k,)
        Their bounds.
    evaluate : callable
        ``evaluate(Y)`` of designs (rows, k) returning objectives (rows, m).
    n : int, default 25
        Points across each variable's bounds.

    Returns
    -------
    dict of str to float
        Per variable, the largest relative change over the objectives.

    Examples
    --------
    >>> import numpy as np
    >>> insensitive_variables(np.array([1.0, 1.0]), ["m_a", "m_b"], np.array([1.0, 1.0]), np.array([2.0, 2.0]),
    ...                       lambda Y: Y[:, :1] * 1.0)
    {'m_a': 1.0, 'm_b': 0.0}
    """
    return {
        name: float(np.max(change))
        for name, change in one_at_a_time_changes(X, names, lower, upper, evaluate, n).items()
    }


CONVENTIONS = {
    "exact centres, W_h formula": ("exact", "formula"),
    "exact centres, Table A.2": ("exact", "table"),
    "nominal centres, W_h formula": ("nominal", "formula"),
    "nominal centres, Table A.2": ("nominal", "table"),
}
"""Ways to evaluate Eqs. 5.1-5.4: band centres ``10^(n/10)`` Hz or the nominal ones, and ``W_h`` from the ISO 8041
filter or ISO 5349-1 Table A.2 (the formula where the table has no band). avglove's is the first."""


def weighted_conventions(params: Any, bands: Any) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """``(T_pw, T_fw)`` of ``params`` over ``bands`` under each of :data:`CONVENTIONS`.

    Parameters
    ----------
    params : Parameters or mapping
        The designs (arrays give leading batch axes).
    bands : str or (int, int)
        The range.

    Returns
    -------
    dict of str to (ndarray, ndarray)
        ``T_pw`` and ``T_fw`` per convention.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, weighted_transmissibility
    >>> T = weighted_conventions(GEL_GLOVE, "high")
    >>> bool(abs(T["exact centres, W_h formula"][0] - weighted_transmissibility(GEL_GLOVE, "high").T_pw) < 1e-12)
    True
    """
    from ..metrics.transmissibility import transmissibility
    from ..metrics.weighting import band_centre_hz, band_numbers, nominal_band_centre_hz, wh_weighting
    from ..thesis import thesis_values

    table = {int(k): float(v) for k, v in thesis_values()["iso_5349_1_table_A2_Wh"].items()}
    numbers = band_numbers(bands)
    out = {}
    for name, (centres, weights) in CONVENTIONS.items():
        f = (
            band_centre_hz(numbers)
            if centres == "exact"
            else np.asarray(nominal_band_centre_hz(numbers), float)
        )
        W = wh_weighting(f)
        if weights == "table":
            W = np.array([table.get(int(n), w) for n, w in zip(numbers, W)])
        gain = ((2 * np.pi * f) ** 2 * W) ** 2
        t = transmissibility(params, f)
        ratio = [
            np.sqrt(
                np.sum(t.site(s).gloved ** 2 * gain, axis=-1)
                / np.sum(t.site(s).ungloved ** 2 * gain, axis=-1)
            )
            for s in ("palm", "finger")
        ]
        out[name] = (ratio[0], ratio[1])
    return out


def rounding_bound(
    params: Mapping[str, float],
    printed: Mapping[str, float],
    bands: Any,
    bounds: Mapping[str, tuple[float, float]],
) -> tuple[float, float]:
    """How far the printed rounding of a set's parameters can move its ``T_pw`` and ``T_fw``, to first order.

    Each parameter moves by half a unit of its printed last digit (:func:`printed_precision`) either way,
    within its optimization bounds; a value printed as one of its bounds (``10^5``, ``1000``) is that bound.
    The result is the sum over the parameters of the objectives' changes.

    Parameters
    ----------
    params : mapping
        The full parameter set at the printed values.
    printed : mapping of str to float
        The printed variables.
    bands : str or (int, int)
        The range.
    bounds : mapping of str to (float, float)
        The variables' bounds.

    Returns
    -------
    T_pw, T_fw : float
        The largest change of each, absolute.

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> dT = rounding_bound(GEL_GLOVE.replace(k_6=3e5), {"k_6": 3e5}, "high", {"k_6": (1e5, 1e6)})
    >>> bool(0 < dT[0] < 1e-2)
    True
    """
    from ..core.parameters import as_values
    from ..metrics.transmissibility import weighted_transmissibility

    names = list(printed)

    def span(n: str) -> tuple[float, float]:
        v, (low, high) = float(printed[n]), bounds[n]
        if v in (low, high):
            return v, v
        return max(v - printed_precision(v), low), min(v + printed_precision(v), high)

    lo, hi = (np.array(x) for x in zip(*(span(n) for n in names)))
    base = as_values(params)
    values = {k: np.full(2 * len(names), float(v)) for k, v in base.items()}
    for j, n in enumerate(names):
        values[n][2 * j], values[n][2 * j + 1] = lo[j], hi[j]
    w = weighted_transmissibility(values, bands)
    return (
        float(np.sum(np.abs(w.T_pw[1::2] - w.T_pw[::2]))),
        float(np.sum(np.abs(w.T_fw[1::2] - w.T_fw[::2]))),
    )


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
        A row of :class:`~avglove.reproduce.comparison.Comparison` (the columns of ``comparison.csv``).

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
