"""Helpers shared by the result objects: flat tables, CSV and pandas export (written by :mod:`avglove.files`)."""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .files import atomic_write_text

__all__ = [
    "TabularResult",
    "flat_table",
    "write_csv",
    "first_non_finite",
    "to_pandas",
    "jsonable",
    "scalar_or_array",
]


def flat_table(
    frequency_hz: np.ndarray, batch_shape: tuple[int, ...], fields: Mapping[str, np.ndarray]
) -> dict[str, np.ndarray]:
    """Flatten ``batch + (F,)`` arrays into equal-length columns.

    A batched result gets one ``design`` column (the flat index over the batch
    axes) before ``frequency_hz``; an unbatched one has ``frequency_hz`` first.

    Parameters
    ----------
    frequency_hz : ndarray, shape (F,)
        The frequencies (Hz).
    batch_shape : tuple of int
        The leading batch axes of ``fields``.
    fields : mapping of str to ndarray
        Arrays of shape ``batch_shape + (F,)``.

    Returns
    -------
    dict of str to ndarray
        Columns of length ``prod(batch_shape) * F``.

    Examples
    --------
    >>> import numpy as np
    >>> table = flat_table(np.array([10.0, 20.0]), (2,), {"T": np.arange(4.0).reshape(2, 2)})
    >>> {k: v.tolist() for k, v in table.items()}
    {'design': [0, 0, 1, 1], 'frequency_hz': [10.0, 20.0, 10.0, 20.0], 'T': [0.0, 1.0, 2.0, 3.0]}
    """
    n_f = frequency_hz.size
    n_designs = int(np.prod(batch_shape, dtype=int))
    columns: dict[str, np.ndarray] = {}
    if batch_shape:
        columns["design"] = np.repeat(np.arange(n_designs), n_f)
    columns["frequency_hz"] = np.tile(frequency_hz, n_designs)
    for name, values in fields.items():
        columns[name] = np.broadcast_to(values, batch_shape + (n_f,)).reshape(-1)
    return columns


def write_csv(
    columns: Mapping[str, np.ndarray], path: str | os.PathLike[str], *, missing: str | None = None
) -> Path:
    """Write equal-length columns to a CSV file atomically, numbers at full precision.

    Parameters
    ----------
    columns : mapping of str to ndarray
        Equal-length columns, in order.
    path : path
        The file written.
    missing : str, optional
        What a NaN is written as where it means "not applicable" (an empty cell, which spreadsheets and pandas
        read as missing); by default ``nan``.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> import numpy as np
    >>> write_csv({"f": np.array([1.0, 2.5])}, folder / "a.csv").read_text()
    'f\\n1.0\\n2.5\\n'
    """
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    names = list(columns)
    writer.writerow(names)
    arrays = [np.asarray(columns[n]) for n in names]
    for row in zip(*arrays):
        writer.writerow([missing if missing is not None and _nan(v) else _cell(v) for v in row])
    return atomic_write_text(path, buffer.getvalue())


def _nan(value: object) -> bool:
    return isinstance(value, (float, np.floating)) and bool(np.isnan(value))


def _cell(value: object) -> str:
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    return str(value)


def to_pandas(columns: Mapping[str, np.ndarray]):  # noqa: ANN201 - pandas is optional
    """Return a :class:`pandas.DataFrame` of the columns (needs pandas installed).

    Parameters
    ----------
    columns : mapping of str to ndarray
        Equal-length columns.

    Returns
    -------
    pandas.DataFrame
        One column per entry.

    Examples
    --------
    >>> import numpy as np
    >>> to_pandas({"f": np.array([1.0])}).shape
    (1, 1)
    """
    try:
        import pandas as pd
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("to_pandas() needs pandas: pip install pandas") from None
    return pd.DataFrame(dict(columns))


def first_non_finite(data: object, path: str = "") -> str | None:
    """Where JSON-like ``data`` (dicts, lists, floats) first holds NaN or an infinity, as ``a.b[3]``; else None.

    Parameters
    ----------
    data : object
        Nested dicts, lists and numbers.
    path : str
        The prefix of the location (used in the recursion).

    Returns
    -------
    str or None
        The first location of a non-finite number.

    Examples
    --------
    >>> first_non_finite({"low": {"T_pw": 0.9, "T_fw": [0.8, float("nan")]}})
    'low.T_fw[1]'
    >>> first_non_finite({"ok": [1.0, 2]}) is None
    True
    """
    if isinstance(data, float):
        return None if math.isfinite(data) else (path or "the result")
    if isinstance(data, dict):
        items = ((f"{path}.{key}" if path else str(key), value) for key, value in data.items())
    elif isinstance(data, (list, tuple)):
        try:
            if all(map(math.isfinite, data)):  # numbers only, all finite: checked at C speed
                return None
        except (TypeError, OverflowError):  # it holds dicts, lists, strings or huge ints: each is looked at
            pass
        items = ((f"{path}[{i}]", value) for i, value in enumerate(data))
    else:
        return None
    for where, value in items:
        found = first_non_finite(value, where)
        if found:
            return found
    return None


def jsonable(value: object) -> object:
    """Return a 0-d value as a Python scalar and an array as nested lists (for JSON).

    Parameters
    ----------
    value : object
        A number or an array.

    Returns
    -------
    object
        A float, an int, a bool or nested lists.

    Examples
    --------
    >>> import numpy as np
    >>> jsonable(np.float64(0.5)), jsonable(np.array([[1, 2]]))
    (0.5, [[1, 2]])
    """
    array = np.asarray(value)
    return array.item() if array.ndim == 0 else array.tolist()


def scalar_or_array(value: object) -> object:
    """Return a 0-d numeric value as a Python float; leave arrays as they are.

    Parameters
    ----------
    value : object
        A number or an array.

    Returns
    -------
    float or ndarray
        The value.

    Examples
    --------
    >>> import numpy as np
    >>> scalar_or_array(np.array(0.25)), scalar_or_array(np.array([0.25])).shape
    (0.25, (1,))
    """
    return float(value) if np.ndim(value) == 0 else value


class TabularResult:
    """Mixin for result objects that flatten to named columns.

    Subclasses define :meth:`columns`; CSV and pandas export come from here.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> columns = transmissibility(GEL_GLOVE, [10.0, 100.0]).columns()
    >>> list(columns)[:3]
    ['frequency_hz', 'palm_ungloved', 'palm_gloved']
    """

    def columns(self) -> dict[str, np.ndarray]:  # pragma: no cover - abstract
        raise NotImplementedError

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`columns` to a CSV file atomically, numbers at full precision; return its path."""
        return write_csv(self.columns(), path)

    def to_pandas(self):  # noqa: ANN201 - pandas is optional
        """Return :meth:`columns` as a :class:`pandas.DataFrame` (needs pandas)."""
        return to_pandas(self.columns())
