"""Reading input files: measured data from CSV (named numeric columns, checked) and TOML tables."""

from __future__ import annotations

import csv
import io
import os
import stat
import tomllib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .errors import AvgloveError, ConfigError
from .limits import MAX_INPUT_BYTES

__all__ = [
    "load_toml",
    "read_csv_columns",
    "read_band_spectrum",
    "read_input",
    "SPECTRUM_COLUMNS",
    "MAX_INPUT_BYTES",
    "AXIS_COLUMNS",
    "ONE_AXIS_COLUMN",
    "read_acceleration_record",
]


def read_input(path: str | Path, option: str, kind: str) -> bytes:
    """The bytes of an input file that must be a regular file of at most :data:`MAX_INPUT_BYTES`.

    A FIFO, a device, a socket or a folder is refused before anything is read, so that reading can neither
    hang nor run forever.

    Parameters
    ----------
    path : path
        The file.
    option : str
        The option that named it, as messages give it.
    kind : str
        What the file should be (``"CSV"``, ``"TOML"``), as messages say it.

    Returns
    -------
    bytes
        Its content.

    Raises
    ------
    ConfigError
        One line naming the option, the path and why it is not read.

    Examples
    --------
    >>> read_input("/dev/null", "--measured", "CSV")
    Traceback (most recent call last):
    ...
    avglove.errors.ConfigError: --measured '/dev/null' is not a regular file (a device, a FIFO or a socket): give a CSV file
    """
    file = Path(path)
    where = f"{option} {str(file)!r}"
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0)
    try:  # open first, then look at what was opened: a FIFO swapped in after a check cannot block the open
        fd = os.open(file, flags)
    except FileNotFoundError:
        raise ConfigError(f"{where}: no such file") from None
    except IsADirectoryError:
        raise ConfigError(f"{where} is a directory, not a {kind} file") from None
    except (OSError, ValueError) as error:
        raise ConfigError(f"{where} cannot be read: {getattr(error, 'strerror', None) or error}") from None
    info = os.fstat(fd)
    if not stat.S_ISREG(info.st_mode):
        os.close(fd)
        if stat.S_ISDIR(info.st_mode):
            raise ConfigError(f"{where} is a directory, not a {kind} file")
        raise ConfigError(f"{where} is not a regular file (a device, a FIFO or a socket): give a {kind} file")
    with os.fdopen(fd, "rb", buffering=0) as handle:
        if info.st_size > MAX_INPUT_BYTES:
            raise ConfigError(
                f"{where} is {info.st_size:,} bytes; avglove reads {kind} files up to {MAX_INPUT_BYTES:,}"
            )
        try:
            data = _read_capped(handle, MAX_INPUT_BYTES + 1)
        except OSError as error:
            raise ConfigError(f"{where} cannot be read: {error.strerror or error}") from None
    if len(data) > MAX_INPUT_BYTES:
        raise ConfigError(f"{where} grew past {MAX_INPUT_BYTES:,} bytes while it was read")
    return data


def load_toml(path: str | Path, option: str = "--config") -> dict[str, Any]:
    """Parse a TOML file; every failure is a one-line :class:`ConfigError` naming ``option``.

    Parameters
    ----------
    path : path
        The file.
    option : str, default "--config"
        The option that named it, as messages give it.

    Returns
    -------
    dict
        The parsed table.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "a.toml").write_text("k_4 = 1000\\n")
    >>> load_toml(folder / "a.toml")
    {'k_4': 1000}
    """
    file = Path(path)
    if not str(path):
        raise ConfigError(f"{option} '' is not allowed: give a TOML file")
    data = read_input(file, option, "TOML")
    try:
        parsed = tomllib.loads(data.decode("utf-8-sig"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
        raise ConfigError(f"{option} {str(file)!r} is not valid TOML: {error}") from None
    huge = _huge_integer(parsed)
    if huge is not None:
        key, digits = huge
        raise ConfigError(
            f"{option} {str(file)!r}: {key} is an integer of {digits} digits, too large for a number (up to about "
            "1e308)"
        )
    return parsed


def _read_capped(handle: Any, limit: int) -> bytes:
    """At most ``limit`` bytes of an open file (a raw file may return fewer than asked: read until it ends)."""
    parts, size = [], 0
    while size < limit:
        chunk = handle.read(limit - size)
        if not chunk:
            break
        parts.append(chunk)
        size += len(chunk)
    return b"".join(parts)


def _huge_integer(value: Any, key: str = "") -> tuple[str, int] | None:
    """The first integer of a parsed TOML document that no float holds: its key and its number of digits."""
    if isinstance(value, dict):
        items: Any = ((f"{key}.{k}" if key else str(k), v) for k, v in value.items())
    elif isinstance(value, list):
        items = ((f"{key}[{i}]", v) for i, v in enumerate(value))
    else:
        if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 2**1023:
            return key, len(str(abs(value)))
        return None
    for name, item in items:
        found = _huge_integer(item, name)
        if found is not None:
            return found
    return None


def read_csv_columns(
    path: str | Path,
    allowed: Iterable[str],
    *,
    required: Iterable[str] = (),
    option: str = "CSV",
    aliases: Mapping[str, str] | None = None,
) -> dict[str, np.ndarray]:
    """Read a CSV file with a header row of column names and numeric rows.

    Parameters
    ----------
    path : path
        The file.
    allowed : iterable of str
        Every column name the file may have; others are rejected.
    required : iterable of str
        Columns that must be present.
    option : str
        Named in messages (e.g. ``"--measured"``).
    aliases : mapping of str to str, optional
        Other names accepted for a column (``{"palm_relative": "T_p"}``): read as the name they map to,
        which the result uses; a file that gives both is refused.

    Returns
    -------
    dict of str to ndarray
        The columns present, in file order.

    Raises
    ------
    ConfigError
        One line naming the file and the problem: missing file, no header,
        unknown, repeated or missing columns, a cell that is not a number,
        a ragged row, no data rows, NaN or infinite values.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "m.csv"
    >>> _ = path.write_text("frequency_hz,T_p\\n25,0.98\\n50,0.95\\n")
    >>> read_csv_columns(path, ["frequency_hz", "T_p", "T_f"], required=["frequency_hz"])["T_p"]
    array([0.98, 0.95])
    """
    file = Path(path)
    where = f"{option} {str(file)!r}"
    data = read_input(file, option, "CSV")
    try:
        text = data.decode("utf-8-sig")  # a BOM (Excel's "CSV UTF-8") is read past
        rows = [
            row for row in csv.reader(io.StringIO(text, newline="")) if row and any(c.strip() for c in row)
        ]
    except (UnicodeDecodeError, csv.Error) as error:
        raise ConfigError(f"{where} cannot be read: {error}") from None
    if not rows:
        raise ConfigError(f"{where} is empty: it needs a header row of column names")
    header = [name.strip() for name in rows[0]]
    aliases = dict(aliases or {})
    named = [aliases.get(name, name) for name in header]
    both = sorted({f"{a} and {b}" for a, b in zip(header, named) if a != b and b in header})
    if both:
        raise ConfigError(f"{where}: columns {both[0]} are the same quantity; give one of them")
    allowed = list(allowed)
    header_as_typed, header = header, named
    allowed += [alias for alias, name in aliases.items() if name in allowed]
    unknown = [name for name in header if name not in allowed]
    if unknown:
        raise ConfigError(f"{where}: unknown columns {unknown}; allowed: {', '.join(allowed)}")
    repeated = sorted({name for name in header if header.count(name) > 1})
    if repeated:
        raise ConfigError(f"{where}: columns {repeated} appear twice")
    missing = [name for name in required if name not in header]
    if missing:
        raise ConfigError(f"{where}: missing columns {missing} (has {', '.join(header)})")
    data = rows[1:]
    if not data:
        raise ConfigError(f"{where} has a header but no data rows")
    values = np.empty((len(data), len(header)))
    for i, row in enumerate(data, start=2):
        if len(row) != len(header):
            raise ConfigError(f"{where} line {i}: {len(row)} cells, the header has {len(header)}")
        for j, cell in enumerate(row):
            try:
                values[i - 2, j] = float(cell)
            except ValueError:
                raise ConfigError(
                    f"{where} line {i}, column {header_as_typed[j]}: {cell!r} is not a number"
                ) from None
            if not np.isfinite(values[i - 2, j]):
                raise ConfigError(
                    f"{where} line {i}, column {header_as_typed[j]}: {cell.strip()!r} is not finite"
                )
    return {name: values[:, j] for j, name in enumerate(header)}


SPECTRUM_COLUMNS = ("frequency_hz", "acceleration_rms_m_s2")
"""The columns of a one-third-octave acceleration spectrum file (band centre in Hz, band rms in m/s^2)."""


def read_band_spectrum(path: str | Path, option: str) -> tuple[np.ndarray, np.ndarray]:
    """The band centres and band rms accelerations of a spectrum CSV (:data:`SPECTRUM_COLUMNS`).

    Parameters
    ----------
    path : path
        The CSV file (:data:`SPECTRUM_COLUMNS`).
    option : str
        The option that named it, as messages give it.

    Returns
    -------
    frequency_hz, acceleration_rms_m_s2 : ndarray
        The band centres (Hz) and band r.m.s. accelerations (m/s^2).

    Raises
    ------
    AvgloveError
        Naming ``option`` and the file, for a file that cannot be read as such, or a negative value.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "s.csv"
    >>> _ = path.write_text("frequency_hz,acceleration_rms_m_s2\\n31.5,1.2\\n40,0.8\\n")
    >>> read_band_spectrum(path, "--spectrum")
    (array([31.5, 40. ]), array([1.2, 0.8]))
    """
    data = read_csv_columns(path, SPECTRUM_COLUMNS, required=SPECTRUM_COLUMNS, option=option)
    for column in reversed(SPECTRUM_COLUMNS):  # the acceleration is checked first, as before
        if any(data[column] < 0):
            raise AvgloveError(f"{option} {str(path)!r}: {column} must be >= 0 in every row")
    return data["frequency_hz"], data["acceleration_rms_m_s2"]


AXIS_COLUMNS = {
    "x_h": "acceleration_x_h_m_s2",
    "y_h": "acceleration_y_h_m_s2",
    "z_h": "acceleration_z_h_m_s2",
}
"""The column of each axis's acceleration (m/s^2) in a triaxial record (the basicentric axes of ISO 5349-1);
``acceleration_x_m_s2`` (and y, z) are read as the same."""

ONE_AXIS_COLUMN = "acceleration_m_s2"
"""The column of a record of one axis, not named (the hand's axis)."""


def read_acceleration_record(
    path: str | Path, option: str
) -> tuple[dict[str, np.ndarray], np.ndarray | None]:
    """An acceleration record: one axis (:data:`ONE_AXIS_COLUMN`, or one of :data:`AXIS_COLUMNS`) or all three.

    Parameters
    ----------
    path : path
        The CSV file: the acceleration columns, and ``time_s`` where the rate is not given otherwise.
    option : str
        The option that named it, as messages give it.

    Returns
    -------
    records : dict of str to ndarray
        The samples (m/s^2) per axis (``"x_h"``, ``"y_h"``, ``"z_h"``, in that order), or ``{None: samples}``
        for a record of one axis that does not name it.
    time_s : ndarray or None
        The ``time_s`` column, if there is one.

    Raises
    ------
    AvgloveError
        Naming ``option`` and the file: what :func:`read_csv_columns` refuses (an axis named twice, rows of
        unequal length, a NaN), no acceleration column, two axes of three, or an axis column beside
        :data:`ONE_AXIS_COLUMN`.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "r.csv"
    >>> _ = path.write_text("acceleration_x_h_m_s2,acceleration_y_h_m_s2,acceleration_z_h_m_s2\\n1,2,3\\n0,0,1\\n")
    >>> records, t = read_acceleration_record(path, "--signal")
    >>> list(records), records["z_h"], t
    (['x_h', 'y_h', 'z_h'], array([3., 1.]), None)
    """
    aliases = {column.replace("_h_m_s2", "_m_s2"): column for column in AXIS_COLUMNS.values()}
    data = read_csv_columns(
        path, ("time_s", ONE_AXIS_COLUMN, *AXIS_COLUMNS.values()), option=option, aliases=aliases
    )
    where = f"{option} {str(path)!r}"
    named = {axis: data[column] for axis, column in AXIS_COLUMNS.items() if column in data}
    if ONE_AXIS_COLUMN in data and named:
        raise ConfigError(
            f"{where}: {ONE_AXIS_COLUMN} (one axis, not named) beside {', '.join(AXIS_COLUMNS[a] for a in named)}: "
            "give either one column or the axes' columns"
        )
    if ONE_AXIS_COLUMN not in data and not named:
        raise ConfigError(
            f"{where}: no acceleration column; give {ONE_AXIS_COLUMN} (one axis) or "
            f"{', '.join(AXIS_COLUMNS.values())} (three)"
        )
    if len(named) == 2:
        absent = next(column for axis, column in AXIS_COLUMNS.items() if axis not in named)
        raise ConfigError(
            f"{where} has two axes of three: add {absent} (zeros if that axis did not vibrate), "
            "or give one axis alone"
        )
    return (named or {None: data[ONE_AXIS_COLUMN]}), data.get("time_s")
