"""Universal File Format data-set 58 (time records and FRFs), read and written with pyuff, in SI units.

Acquisition systems (Simcenter Testlab, Bruel & Kjaer, m+p, Dewesoft) write their records as UFF 58: a
function of time or frequency at a response node and direction, with the abscissa's and the ordinate's
units. :func:`read_uff` reads every data-set 58 of a file (other data-sets are passed over), converts
the units it states to SI (:data:`UNITS`) and refuses a unit it does not know; :func:`select_records`
picks records by number or by response node and direction; :func:`write_frfs` writes complex curves as
FRFs. pyuff is an optional dependency (``pip install "avglove[uff]"``).
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .errors import AvgloveError, ConfigError

__all__ = [
    "UNITS",
    "DIRECTIONS",
    "QUANTITIES",
    "UffRecord",
    "read_uff",
    "select_records",
    "write_frfs",
    "is_uff",
]

G_M_S2 = 9.80665
"""Standard gravity (m/s^2): a record in g is converted with it."""

UNITS: dict[str, dict[str, float]] = {
    "acceleration": {
        "m/s^2": 1.0,
        "m/s2": 1.0,
        "m/s**2": 1.0,
        "m s^-2": 1.0,
        "m/s/s": 1.0,
        "mm/s^2": 1e-3,
        "mm/s2": 1e-3,
        "g": G_M_S2,
        "in/s^2": 0.0254,
        "in/s2": 0.0254,
        "ft/s^2": 0.3048,
    },
    "time": {"s": 1.0, "sec": 1.0, "ms": 1e-3},
    "frequency": {"hz": 1.0, "1/s": 1.0, "khz": 1e3},
    "force": {"n": 1.0, "kn": 1e3, "lbf": 4.4482216152605},
    "velocity": {"m/s": 1.0, "mm/s": 1e-3, "in/s": 0.0254},
    "ratio": {
        "": 1.0,
        "-": 1.0,
        "1": 1.0,
        "none": 1.0,
        "m/s^2/m/s^2": 1.0,
        "g/g": 1.0,
        "(m/s^2)/(m/s^2)": 1.0,
    },
}
"""The units a label may state, by quantity, each with its factor to SI (labels compared in lower case: ``G`` is ``g``)."""

DIRECTIONS = {"x": 1, "y": 2, "z": 3, "+x": 1, "+y": 2, "+z": 3, "-x": -1, "-y": -2, "-z": -3}
"""Response directions by name, as UFF codes them (1, 2, 3 for X, Y, Z; negative for the opposite sense)."""

FUNCTIONS = {
    1: "time response",
    4: "frequency response function",
    6: "coherence",
    9: "power spectral density",
}
"""The UFF 58 function types named in messages."""


def _unit(label: Any, quantity: str, where: str, what: str) -> float:
    text = str(label or "").strip()
    factor = UNITS[quantity].get(text.lower())
    if factor is None:
        known = ", ".join(repr(u) for u in UNITS[quantity] if u)
        raise ConfigError(
            f"{where}: {what} unit {text!r} is not known for {quantity}; allowed: {known}"
            if text
            else f"{where}: {what} states no unit; a {quantity} needs one of {known}"
        )
    return factor


@dataclass(frozen=True, eq=False)
class UffRecord:
    """One data-set 58 as read: its abscissa and ordinate in the units the file states, and where it is.

    Attributes
    ----------
    number : int
        Its place among the file's data-sets 58, from 1.
    func_type : int
        UFF's function type (1 time response, 4 FRF, ...).
    x : ndarray
        The abscissa (s or Hz, as stated).
    data : ndarray
        The ordinate (real or complex), as stated.
    rsp_node, rsp_dir, ref_node, ref_dir : int
        The response and reference node and direction.
    x_unit, data_unit, denominator_unit : str
        The units the file states (the denominator's for an FRF).
    name : str
        Its first ID line.

    Examples
    --------
    >>> UffRecord(1, 1, np.arange(3.0), np.zeros(3), 1, 3, 0, 0, "s", "g", "palm").where
    'record 1 (node 1, direction +3: palm)'
    """

    number: int
    func_type: int
    x: np.ndarray
    data: np.ndarray
    rsp_node: int
    rsp_dir: int
    ref_node: int
    ref_dir: int
    x_unit: str
    data_unit: str
    name: str = ""
    denominator_unit: str = ""

    @property
    def where(self) -> str:
        """The record as messages name it."""
        label = f": {self.name}" if self.name else ""
        return f"record {self.number} (node {self.rsp_node}, direction {self.rsp_dir:+d}{label})"

    def time_record(self, option: str) -> tuple[np.ndarray, float]:
        """The samples in m/s^2 and the sample rate (Hz) of an evenly sampled acceleration time record."""
        where = self._of_type(1, option)
        if np.iscomplexobj(self.data):
            raise ConfigError(f"{where}: a time response must be real")
        step = np.diff(self.x)
        if self.x.size < 2 or not np.all(step > 0) or np.ptp(step) > 1e-9 * step.mean():
            raise ConfigError(f"{where}: its time is not evenly spaced and increasing")
        seconds = _unit(self.x_unit, "time", where, "the abscissa's")
        scale = _unit(self.data_unit, "acceleration", where, "the ordinate's")
        return self.data * scale, 1.0 / (float(step.mean()) * seconds)

    def frf(self, quantity: str, option: str) -> tuple[np.ndarray, np.ndarray]:
        """A frequency response record's frequencies (Hz) and complex values in SI (a ratio, or N s/m)."""
        where = self._of_type(4, option)
        hz = _unit(self.x_unit, "frequency", where, "the abscissa's")
        if quantity == "impedance":
            scale = _unit(self.data_unit, "force", where, "the ordinate's") / _unit(
                self.denominator_unit, "velocity", where, "the denominator's"
            )
        elif self.denominator_unit:
            scale = _unit(self.data_unit, "acceleration", where, "the ordinate's") / _unit(
                self.denominator_unit, "acceleration", where, "the denominator's"
            )
        else:
            scale = _unit(self.data_unit, "ratio", where, "the ordinate's")
        return self.x * hz, np.asarray(self.data, dtype=complex) * scale

    def _of_type(self, func_type: int, option: str) -> str:
        """The record as messages name it, refused where it is not of UFF's function type ``func_type``."""
        where = f"{option} {self.where}"
        if self.func_type != func_type:
            kind = FUNCTIONS.get(self.func_type, f"function type {self.func_type}")
            raise ConfigError(
                f"{where} is a {kind}, not a {FUNCTIONS[func_type]} (function type {func_type})"
            )
        return where


def read_frfs(
    path: str | os.PathLike[str],
    option: str,
    columns: Sequence[str],
    *,
    aliases: Mapping[str, str] | None = None,
    quantity: str = "transmissibility",
    records: Mapping[str, int] | None = None,
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The FRF records of a Universal File that name a column (their first ID line), in SI, on one frequency axis.

    Parameters
    ----------
    path : path
        The file.
    option : str
        The option that named it.
    columns : sequence of str
        The column names a record may carry (as :func:`write_frfs` writes them).
    aliases : mapping of str to str, optional
        Other names read as a column (``T_p`` for ``palm_relative``).
    quantity : {"transmissibility", "impedance"}
        A ratio of accelerations (or a dimensionless ratio), or force per velocity.
    records : mapping of str to int, optional
        The record (its number, from 1) of each column, whatever its ID lines say (``--record T_p=3``).

    Returns
    -------
    frequency_hz : ndarray
    curves : dict of str to ndarray, complex

    Raises
    ------
    ConfigError
        For a file with no such record, a column given twice, or records on different frequencies.
    """
    where = f"{option} {str(path)!r}"
    found, chosen = read_uff(path, option), dict(records or {})
    aliases = dict(aliases or {})
    known = {name.lower(): name for name in columns} | {a.lower(): c for a, c in aliases.items()}
    if chosen:
        named = []
        for column, number in chosen.items():
            if column.lower() not in known:
                raise ConfigError(
                    f"{where}: --record {column}={number}: {column!r} is not one of {', '.join(columns)}"
                )
            record = select_records(found, where, number=number)[0]
            named.append((known[column.lower()], record))
    else:
        named = [(known[r.name.lower()], r) for r in found if r.name.lower() in known]
    if not named:
        have = ", ".join(f"{r.where}" for r in found)
        raise ConfigError(
            f"{where}: no record names a column ({', '.join(columns)}) in its first ID line; the file has {have} "
            "(choose them with --record COLUMN=N)"
        )
    curves: dict[str, np.ndarray] = {}
    f_hz = None
    for column, record in named:
        if column in curves:
            raise ConfigError(f"{where}: two records name {column}")
        f, values = record.frf(quantity, where)
        if f_hz is not None and not np.array_equal(f, f_hz):
            raise ConfigError(f"{where}: {record.where} is on other frequencies than the records before it")
        f_hz, curves[column] = f, values
    return f_hz, curves


def is_uff(path: str | os.PathLike[str]) -> bool:
    """Whether a path names a Universal File (``.uff``, ``.unv``), by its suffix.

    Parameters
    ----------
    path : path
        The file's name.

    Returns
    -------
    bool

    Examples
    --------
    >>> is_uff("run.UFF"), is_uff("run.csv")
    (True, False)
    """
    return Path(path).suffix.lower() in (".uff", ".unv")


def read_uff(path: str | os.PathLike[str], option: str) -> list[UffRecord]:
    """Every data-set 58 of a Universal File, checked whole.

    Parameters
    ----------
    path : path
        The file (a regular file of at most :data:`~avglove.limits.MAX_INPUT_BYTES`).
    option : str
        The option that named it, as messages give it.

    Returns
    -------
    list of UffRecord

    Raises
    ------
    ConfigError
        Naming the file: pyuff is not installed, the file is not a Universal File, is truncated, or has
        no data-set 58.

    Examples
    --------
    >>> import tempfile
    >>> path = write_frfs(Path(tempfile.mkdtemp()) / "z.uff", [10.0, 20.0], {"Z": [100 + 50j, 120 + 60j]},
    ...                   quantity="impedance")
    >>> [(r.number, r.name, r.data_unit, r.denominator_unit) for r in read_uff(path, "--measured")]
    [(1, 'Z', 'N', 'm/s')]
    """
    from .io import read_input

    where = f"{option} {str(path)!r}"
    try:
        import pyuff
    except ImportError:
        raise ConfigError(
            f"{where}: reading a Universal File needs pyuff: pip install 'avglove[uff]'"
        ) from None
    raw = read_input(path, option, "UFF")
    opens = raw.lstrip().split(b"\n", 1)[0].strip() == b"-1"
    if not (opens and raw.rstrip().endswith(b"-1")):  # a binary data-set's last -1 follows its data directly
        raise ConfigError(
            f"{where} is not a whole Universal File: its data-sets must open and close with a -1 line"
            + (" (it ends inside one: truncated?)" if opens else "")
        )
    with tempfile.TemporaryDirectory(prefix="avglove-uff-") as folder:
        copy = Path(folder) / "read.uff"
        copy.write_bytes(raw)  # read what was checked, not a file that may change meanwhile
        try:
            sets = pyuff.UFF(str(copy)).read_sets()
        except Exception as error:  # noqa: BLE001 - pyuff raises bare Exceptions for every malformed file
            raise ConfigError(f"{where} cannot be read as a Universal File: {error}") from None
    sets = [sets] if isinstance(sets, dict) else list(sets)
    records = []
    for d in (s for s in sets if s.get("type") == 58):
        number = len(records) + 1
        data, x = np.asarray(d.get("data", [])), np.asarray(d.get("x", []), dtype=float)
        if data.size != d.get("num_pts", -1) or x.size != data.size:
            raise ConfigError(
                f"{where}: data-set 58 number {number} has fewer values than it states (truncated?)"
            )
        if not (np.all(np.isfinite(data)) and np.all(np.isfinite(x))):
            raise ConfigError(f"{where}: data-set 58 number {number} has a value that is not finite")
        records.append(
            UffRecord(
                number=number,
                func_type=int(d.get("func_type", 0)),
                x=x,
                data=data,
                rsp_node=int(d.get("rsp_node", 0)),
                rsp_dir=int(d.get("rsp_dir", 0)),
                ref_node=int(d.get("ref_node", 0)),
                ref_dir=int(d.get("ref_dir", 0)),
                x_unit=str(d.get("abscissa_axis_units_lab", "")).strip(),
                data_unit=str(d.get("ordinate_axis_units_lab", "")).strip(),
                name=str(d.get("id1", "")).strip(),
                denominator_unit=str(d.get("orddenom_axis_units_lab", "")).strip(),
            )
        )
    if not records:
        raise ConfigError(f"{where} has no data-set 58 (a time record or a function at a node)")
    return records


def select_records(
    records: Sequence[UffRecord],
    option: str,
    *,
    number: int | None = None,
    node: int | None = None,
    direction: str | None = None,
) -> list[UffRecord]:
    """The records asked for: by ``number``, or by response ``node`` (and ``direction``), else all.

    Parameters
    ----------
    records : sequence of UffRecord
    option : str
        The option that named the file, as messages give it.
    number : int, optional
        A record's number (from 1).
    node : int, optional
        A response node: its records (one per direction).
    direction : str, optional
        With ``node``: ``x``, ``y``, ``z`` (:data:`DIRECTIONS`).

    Returns
    -------
    list of UffRecord

    Raises
    ------
    ConfigError
        For a missing record, node or direction.

    Examples
    --------
    >>> r = [UffRecord(i + 1, 1, np.arange(2.0), np.zeros(2), 7, d, 0, 0, "s", "g") for i, d in enumerate((1, 2, 3))]
    >>> [x.number for x in select_records(r, "--signal", node=7, direction="z")]
    [3]
    """
    have = ", ".join(f"{r.number} (node {r.rsp_node} {r.rsp_dir:+d})" for r in records)
    if number is not None:
        if node is not None or direction is not None:
            raise ConfigError(f"{option}: give a record's number or its node and direction, not both")
        chosen = [r for r in records if r.number == number]
        if not chosen:
            raise ConfigError(f"{option}: there is no record {number}; the file has {have}")
        return chosen
    if direction is not None and node is None:
        raise ConfigError(f"{option}: a direction needs its node")
    chosen = list(records) if node is None else [r for r in records if r.rsp_node == node]
    if direction is not None:
        code = DIRECTIONS[direction.lower()]
        chosen = [r for r in chosen if abs(r.rsp_dir) == abs(code)]
    if not chosen:
        what = f"node {node}" + (f" direction {direction}" if direction else "")
        raise ConfigError(f"{option}: there is no record at {what}; the file has {have}")
    return chosen


QUANTITIES = {
    "transmissibility": (("Acceleration", "m/s^2", 12), ("Acceleration", "m/s^2", 12)),
    "impedance": (("Force", "N", 13), ("Velocity", "m/s", 11)),
}
"""What an FRF written is: its ordinate and denominator (axis label, unit, UFF's specific data type)."""


def write_frfs(
    path: str | os.PathLike[str],
    f_hz: Any,
    curves: Mapping[str, Any],
    *,
    quantity: str = "transmissibility",
    node: int = 1,
    reference_node: int = 0,
) -> Path:
    """Write complex curves as UFF 58 FRFs (binary, double precision), one data-set each, atomically.

    Parameters
    ----------
    path : path
        The file (``.uff``).
    f_hz : array_like
        Evenly spaced or not, the frequencies (Hz).
    curves : mapping of str to array_like
        Each curve (complex) by name; their numbers follow the mapping's order as response directions
        1, 2, 3, ... of ``node``.
    quantity : {"transmissibility", "impedance"}
        Acceleration per acceleration (a ratio), or force per velocity (N s/m) (:data:`QUANTITIES`).
    node, reference_node : int
        The response and reference nodes.

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "t.uff"
    >>> _ = write_frfs(path, [10.0, 20.0], {"palm": [1.0 + 0j, 0.9 - 0.1j]})
    >>> r = read_uff(path, "--uff")[0]
    >>> r.func_type, r.name, r.data[1]
    (4, 'palm', np.complex128(0.9-0.1j))
    """
    import pyuff

    from .files import atomic_write_bytes

    if quantity not in QUANTITIES:
        raise AvgloveError(f"quantity = {quantity!r} is not allowed; allowed: {', '.join(QUANTITIES)}")
    f = np.asarray(f_hz, dtype=float)
    sets = []
    for i, (name, curve) in enumerate(curves.items(), start=1):
        data = np.asarray(curve, dtype=complex)
        sets.append(_frf_set(name, f, data, node, i, reference_node, QUANTITIES[quantity]))
    with tempfile.TemporaryDirectory(prefix="avglove-uff-") as folder:
        scratch = Path(folder) / "write.uff"
        _write_sets(pyuff, scratch, sets)
        return atomic_write_bytes(path, scratch.read_bytes())


def _write_sets(pyuff: Any, path: Path, sets: Sequence[dict]) -> None:
    """pyuff's ``write_sets``, one data-set at a time; pyuff leaves the handle of a binary data-set's last line
    open, which closes (and writes it) when it is dropped: its ResourceWarning is not ours to show."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResourceWarning)
        writer = pyuff.UFF(str(path))
        for dataset in sets:
            writer.write_sets(dataset, mode="add")


def _frf_set(
    name: str, f: np.ndarray, data: np.ndarray, node: int, direction: int, reference: int, axes: tuple
) -> dict:
    empty = {"len_unit_exp": 0, "force_unit_exp": 0, "temp_unit_exp": 0, "axis_lab": "", "axis_units_lab": ""}
    out = {
        "type": 58,
        "binary": 1,
        "func_type": 4,
        "func_id": 0,
        "ver_num": 0,
        "load_case_id": 0,
        "rsp_ent_name": "avglove",
        "rsp_node": node,
        "rsp_dir": direction,
        "ref_ent_name": "base",
        "ref_node": reference,
        "ref_dir": 3,
        "ord_data_type": 6,
        "abscissa_spacing": int(f.size > 1 and np.ptp(np.diff(f)) < 1e-12 * f[-1]),
        "z_axis_value": 0.0,
        "id1": name[:80],
        "id2": "avglove",
        "id3": "",
        "id4": "",
        "id5": "",
        "data": data,
        "x": f,
        "abscissa_spec_data_type": 18,
        "ordinate_spec_data_type": axes[0][2],
        "orddenom_spec_data_type": axes[1][2],
        "z_axis_spec_data_type": 0,
    }
    for prefix, axis, unit in (
        ("abscissa", "Frequency", "Hz"),
        ("ordinate", *axes[0][:2]),
        ("orddenom", *axes[1][:2]),
        ("z_axis", "", ""),
    ):
        out |= {f"{prefix}_{key}": value for key, value in empty.items()}
        out[f"{prefix}_axis_lab"] = axis
        out[f"{prefix}_axis_units_lab"] = unit
    return out
