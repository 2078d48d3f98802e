"""Every number the thesis states, beside avglove's, with a status that says why they differ.

``comparison.csv`` has the columns ``section,quantity,source,reference,avglove,
rel_diff,tolerance,status,note``: ``source`` is ``thesis`` or the standard a
reference value comes from; ``status`` is one of :data:`STATUSES`:

- ``agrees``: ``|rel_diff| <= tolerance``;
- ``thesis rounding``: beyond the tolerance but within half a unit of the last
  digit the thesis prints;
- ``insensitive``: a set's parameter value where the objectives change by less
  than their tolerance across the parameter's whole bounds (measured, see
  :func:`insensitive_variables`), so the value is not determined by the front;
- ``documented choice``: the thesis leaves the definition open and avglove's
  choice, stated in the note, gives this value;
- ``disagrees``: none of these; the note says what is known.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..results import write_csv

__all__ = [
    "STATUSES",
    "INSENSITIVE_CHANGE",
    "Comparison",
    "printed_rounding",
    "insensitive_variables",
    "one_at_a_time_changes",
]

STATUSES = ("agrees", "thesis rounding", "insensitive", "documented choice", "disagrees")
INSENSITIVE_CHANGE = 1e-3
"""Largest relative change of the objectives across a variable's bounds for status ``insensitive``."""
COLUMNS = ("section", "quantity", "source", "reference", "avglove", "rel_diff", "tolerance", "status", "note")


def printed_rounding(value: float) -> float:
    """Half a unit of the last digit of ``value`` as printed (shortest repr), relative to it.

    Parameters
    ----------
    value : float
        A number as the thesis prints it.

    Returns
    -------
    float
        Half a unit of its last digit over its value (0 for 0 or an exponent form).

    Examples
    --------
    >>> round(printed_rounding(0.3135), 8)
    0.00015949
    """
    text = repr(float(value))
    if "e" in text or value == 0:
        return 0.0
    decimals = len(text.split(".")[1].rstrip("0")) if "." in text else 0
    return 0.5 * 10.0 ** (-decimals) / abs(value)


@dataclass
class Comparison:
    """The rows of ``comparison.csv``, added section by section.

    Attributes
    ----------
    rows : list of dict
        The rows added so far (:data:`COLUMNS`).

    Examples
    --------
    >>> c = Comparison()
    >>> row = c.add("Table 5.1", "set1 T_pw", 0.8421, 0.8422, tolerance=1e-3)
    >>> row["status"], c.counts()["agrees"]
    ('agrees', 1)
    """

    rows: list[dict[str, Any]] = field(default_factory=list)

    def add(
        self,
        section: str,
        quantity: str,
        reference: float,
        avglove: float,
        *,
        tolerance: float,
        source: str = "thesis",
        status: str | None = None,
        note: str = "",
    ) -> dict[str, Any]:
        """Add a row; ``status`` is derived (agrees / thesis rounding / disagrees) unless given."""
        reference, avglove = float(reference), float(avglove)
        rel = avglove / reference - 1 if reference != 0 else float("nan")
        if np.isfinite(rel) and abs(rel) <= tolerance:
            status = "agrees"
        elif status is None:
            within = np.isfinite(rel) and abs(rel) <= printed_rounding(reference)
            status = "thesis rounding" if within else "disagrees"
        if status not in STATUSES:
            raise ValueError(f"status = {status!r} is not allowed; allowed: {', '.join(STATUSES)}")
        row = {
            "section": section,
            "quantity": quantity,
            "source": source,
            "reference": reference,
            "avglove": avglove,
            "rel_diff": rel,
            "tolerance": float(tolerance),
            "status": status,
            "note": note,
        }
        self.rows.append(row)
        return row

    def columns(self) -> dict[str, np.ndarray]:
        return {
            k: np.array([r[k] for r in self.rows], dtype=object if k in COLUMNS[:3] + COLUMNS[7:] else float)
            for k in COLUMNS
        }

    def write(self, path: str | Path) -> Path:
        return write_csv(self.columns(), path)

    def grouped(self) -> list[tuple[str, list[dict[str, Any]]]]:
        """Rows by section in the order added; within a section, disagreements first, then by status."""
        order = {s: i for i, s in enumerate(reversed(STATUSES))}
        sections: dict[str, list[dict[str, Any]]] = {}
        for row in self.rows:
            sections.setdefault(row["section"], []).append(row)
        return [(name, sorted(rows, key=lambda r: order[r["status"]])) for name, rows in sections.items()]

    def counts(self) -> dict[str, int]:
        return {s: sum(r["status"] == s for r in self.rows) for s in STATUSES}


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
