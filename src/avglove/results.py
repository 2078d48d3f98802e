"""Helpers shared by the result objects: flat tables, CSV and pandas export."""

from __future__ import annotations

import csv
import io
import math
import os
import tempfile
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = [
    "TabularResult",
    "flat_table",
    "write_csv",
    "atomic_write_bytes",
    "atomic_write_text",
    "remove_partial_writes",
    "first_non_finite",
    "to_pandas",
    "jsonable",
    "scalar_or_array",
    "WrittenPaths",
    "recording_writes",
    "make_folder",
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


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically: a temporary file beside it, flushed, then renamed.

    A reader (or a run killed mid-write) sees the old file or the new one, never a part.

    Parameters
    ----------
    path : path
        The file written.
    data : bytes
        Its content.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> atomic_write_bytes(folder / "a.bin", b"\\x00\\x01").read_bytes()
    b'\\x00\\x01'
    """
    target = Path(path)
    make_folder(target.parent)
    existed = os.path.lexists(target)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    if not existed:
        for record in _RECORDS:
            record.files.append(target)
    return target


@dataclass
class WrittenPaths:
    """The files and folders this process created while a :func:`recording_writes` block ran.

    Attributes
    ----------
    files : list of Path
        Files written by :func:`atomic_write_bytes` that did not exist before.
    folders : list of Path
        Folders made by :func:`make_folder`.

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> (root / "theirs.txt").write_text("kept") and None
    >>> with recording_writes() as written:
    ...     _ = atomic_write_text(root / "run" / "ours.txt", "removed")
    >>> written.remove()
    >>> sorted(p.name for p in root.iterdir())
    ['theirs.txt']
    """

    files: list[Path] = field(default_factory=list)
    folders: list[Path] = field(default_factory=list)

    def remove(self) -> None:
        """Remove the files, then the folders that are empty (deepest first); nothing else is touched."""
        for file in reversed(self.files):
            try:
                file.unlink()
            except OSError:
                pass
        for folder in sorted(self.folders, key=lambda p: len(p.parts), reverse=True):
            try:
                folder.rmdir()  # only an empty folder: another program's files keep it
            except OSError:
                pass


_RECORDS: list[WrittenPaths] = []


@contextmanager
def recording_writes(record: WrittenPaths | None = None) -> Iterator[WrittenPaths]:
    """Record the files and folders created inside the block (a failed run removes exactly those).

    Parameters
    ----------
    record : WrittenPaths, optional
        Where to record (a new one by default).

    Yields
    ------
    WrittenPaths
        What was created, with :meth:`WrittenPaths.remove`.

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> with recording_writes() as written:
    ...     _ = atomic_write_text(root / "a.txt", "x")
    >>> [p.name for p in written.files]
    ['a.txt']
    """
    record = record if record is not None else WrittenPaths()
    _RECORDS.append(record)
    try:
        yield record
    finally:
        _RECORDS.remove(record)


def make_folder(path: str | os.PathLike[str]) -> Path:
    """Make ``path`` and its missing parents, recording the ones made (see :func:`recording_writes`).

    Parameters
    ----------
    path : path
        The folder.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> with recording_writes() as written:
    ...     _ = make_folder(root / "a" / "b")
    >>> [p.name for p in written.folders]
    ['a', 'b']
    """
    folder = Path(path)
    missing = []
    ancestor = folder
    while not os.path.lexists(ancestor) and ancestor != ancestor.parent:
        missing.append(ancestor)
        ancestor = ancestor.parent
    for made in reversed(missing):
        try:
            made.mkdir()
        except FileExistsError:
            continue
        for record in _RECORDS:
            record.folders.append(made)
    if not folder.is_dir():
        folder.mkdir(parents=True, exist_ok=True)  # raises what the system says
    return folder


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def remove_partial_writes(folder: str | os.PathLike[str]) -> list[Path]:
    """Remove what interrupted atomic writes left in ``folder`` (their ``.NAME.*.tmp`` files).

    A run killed between creating a temporary file and renaming it leaves
    such a file; resuming calls this first. Returns the paths removed.

    Parameters
    ----------
    folder : path
        The folder cleaned (not its sub-folders).

    Returns
    -------
    list of Path
        The files removed.

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = (folder / ".summary.json.x1y2.tmp").write_text("partial")
    >>> [p.name for p in remove_partial_writes(folder)]
    ['.summary.json.x1y2.tmp']
    """
    target = Path(folder)
    if not target.is_dir():
        return []
    removed = []
    for path in sorted(target.glob(".*.tmp")):
        if path.is_file():
            path.unlink(missing_ok=True)
            removed.append(path)
    return removed


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically (see :func:`atomic_write_bytes`).

    Parameters
    ----------
    path : path
        The file written.
    text : str
        Its content.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> atomic_write_text(folder / "a.txt", "done").read_text()
    'done'
    """
    return atomic_write_bytes(path, text.encode("utf-8"))


def write_csv(columns: Mapping[str, np.ndarray], path: str | os.PathLike[str]) -> Path:
    """Write equal-length columns to a CSV file atomically, numbers at full precision.

    Parameters
    ----------
    columns : mapping of str to ndarray
        Equal-length columns, in order.
    path : path
        The file written.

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
        writer.writerow([_cell(v) for v in row])
    return atomic_write_text(path, buffer.getvalue())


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
