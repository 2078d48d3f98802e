"""Comparing the model with measured transmissibility (Fig. 3.2 with the user's data).

The measured CSV has a ``frequency_hz`` column and any of:

- ``palm_relative``, ``finger_relative``: relative transmissibility ``T_p``, ``T_f``;
- ``palm``, ``finger``: unweighted transmissibility ``t`` measured with the glove;
- ``palm_ungloved``, ``finger_ungloved``: unweighted ``t`` with the bare hand.

Each column is compared with the model at the same frequencies: the r.m.s.
of ``log10(measured / model)`` (also in dB, ``20 log10``), the largest
``|measured / model - 1|``, and that largest deviation per one-third-octave
band (band ``n`` holds the frequencies with ``round(10 log10 f) = n``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import AvgloveError
from ..io import read_csv_columns
from ..metrics.transmissibility import transmissibility
from ..metrics.weighting import band_centre_hz
from ..results import TabularResult

__all__ = [
    "MEASURED_COLUMNS",
    "MEASURED_ALIASES",
    "ColumnComparison",
    "MeasuredComparison",
    "read_measured",
    "compare_measured",
]

MEASURED_COLUMNS: Mapping[str, tuple[str, str]] = {
    "palm_relative": ("palm", "relative"),
    "finger_relative": ("finger", "relative"),
    "palm": ("palm", "gloved"),
    "finger": ("finger", "gloved"),
    "palm_ungloved": ("palm", "ungloved"),
    "finger_ungloved": ("finger", "ungloved"),
}
"""Measured column name -> (site, kind) of the model quantity it is compared with."""

MEASURED_ALIASES = {"T_p": "palm_relative", "T_f": "finger_relative"}
"""The column names of ``fit`` (:data:`avglove.studies.fit.FIT_COLUMNS`), accepted by ``compare`` too."""


def read_measured(
    path: str | Path, option: str = "--measured", records: Mapping[str, int] | None = None
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Read a measured transmissibility: ``(frequency_hz, {column: values})``.

    Parameters
    ----------
    path : path
        The CSV file, or a Universal File (``.uff``, ``.unv``) of FRF records whose first ID line names
        their column (their moduli are compared; :func:`avglove.uff.read_frfs`).
    option : str, default "--measured"
        The option that named it, as messages give it.
    records : mapping of str to int, optional
        A Universal File's record of each column, by number (else the records' ID lines name them).

    Returns
    -------
    frequency_hz : ndarray
        The frequencies (Hz).
    columns : dict of str to ndarray
        The measured columns by name.

    Raises
    ------
    ConfigError or AvgloveError
        For missing or unknown columns, non-numbers, frequencies that are not
        > 0 and increasing, or transmissibilities that are not > 0.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "m.csv"
    >>> _ = path.write_text("frequency_hz,palm_relative\\n25,0.98\\n50,0.95\\n")
    >>> read_measured(path)
    (array([25., 50.]), {'palm_relative': array([0.98, 0.95])})
    """
    from ..uff import is_uff, read_frfs

    if is_uff(path):  # FRF records named after the columns (as transmissibility --uff writes them)
        gloved = {f"{site}_gloved": site for site in ("palm", "finger")}  # transmissibility_frfs's names
        f, frfs = read_frfs(
            path, option, tuple(MEASURED_COLUMNS), aliases=MEASURED_ALIASES | gloved, records=records
        )
        columns = {name: np.abs(values) for name, values in frfs.items()}
    else:
        if records:
            raise AvgloveError(
                f"--record does not apply to {option} {str(path)!r}: it chooses a Universal File's records"
            )
        columns = read_csv_columns(
            path,
            ("frequency_hz", *MEASURED_COLUMNS),
            required=("frequency_hz",),
            option=option,
            aliases=MEASURED_ALIASES,
        )
        f = columns.pop("frequency_hz")
    where = f"{option} {str(path)!r}"
    if not columns:
        raise AvgloveError(f"{where}: no measured column; give any of {', '.join(MEASURED_COLUMNS)}")
    if np.any(f <= 0) or np.any(np.diff(f) <= 0):
        raise AvgloveError(f"{where}: frequency_hz must be > 0 and increasing")
    for name, values in columns.items():
        if np.any(values <= 0):
            raise AvgloveError(
                f"{where}: {name} must be > 0 (a transmissibility); row {int(np.argmax(values <= 0)) + 1}"
            )
    return f, columns


@dataclass(frozen=True, eq=False)
class ColumnComparison:
    """One measured column against the model.

    Attributes
    ----------
    name : str
        The measured column (:data:`MEASURED_COLUMNS`).
    measured, model : ndarray
        The measured and the model's values at the measured frequencies.
    bands : ndarray of int
        The one-third-octave bands that hold measured frequencies.
    band_max_deviation : ndarray
        The largest ``|measured / model - 1|`` in each of them.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> f = np.geomspace(25.0, 500.0, 30)
    >>> c = compare_measured(GEL_GLOVE, f, {"palm_relative": 1.1 * transmissibility(GEL_GLOVE, f).palm.relative})
    >>> column = c.comparisons["palm_relative"]
    >>> bool(np.allclose(column.ratio, 1.1)), bool(np.allclose(column.band_max_deviation, 0.1))
    (True, True)
    """

    name: str
    measured: np.ndarray
    model: np.ndarray
    bands: np.ndarray
    band_max_deviation: np.ndarray

    @property
    def ratio(self) -> np.ndarray:
        return self.measured / self.model

    @property
    def rms_log10_error(self) -> float:
        return float(np.sqrt(np.mean(np.log10(self.ratio) ** 2)))

    @property
    def max_deviation(self) -> float:
        return float(np.max(np.abs(self.ratio - 1)))

    def to_dict(self) -> dict[str, Any]:
        return {
            "rms_log10_error": self.rms_log10_error,
            "rms_error_db": 20 * self.rms_log10_error,
            "max_relative_deviation": self.max_deviation,
            "bands": [
                {"band": int(b), "centre_hz": float(band_centre_hz(b)), "max_relative_deviation": float(d)}
                for b, d in zip(self.bands, self.band_max_deviation)
            ],
        }


@dataclass(frozen=True, eq=False)
class MeasuredComparison(TabularResult):
    """Every measured column against the model, at the measured frequencies.

    Attributes
    ----------
    frequency_hz : ndarray
        The measured frequencies (Hz).
    comparisons : dict of str to ColumnComparison
        One per measured column.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> f = np.geomspace(25.0, 500.0, 30)
    >>> c = compare_measured(GEL_GLOVE, f, {"finger_relative": transmissibility(GEL_GLOVE, f).finger.relative})
    >>> list(c.comparisons), list(c.columns())[:2]
    (['finger_relative'], ['frequency_hz', 'finger_relative_measured'])
    """

    frequency_hz: np.ndarray
    comparisons: dict[str, ColumnComparison]

    def plot(self) -> Any:
        """Model and measurement on one axis per site (:func:`~avglove.plotting.plot_measured_overlay`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plotting import plot_measured_overlay

        return plot_measured_overlay(self)

    def plot_errors(self) -> Any:
        """Model over measurement per site (:func:`~avglove.plotting.plot_measured_errors`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plotting import plot_measured_errors

        return plot_measured_errors(self)

    def to_dict(self) -> dict[str, Any]:
        return {
            "frequency_hz": self.frequency_hz.tolist(),
            "columns": {k: v.to_dict() for k, v in self.comparisons.items()},
        }

    def columns(self) -> dict[str, np.ndarray]:
        out = {"frequency_hz": self.frequency_hz}
        for name, c in self.comparisons.items():
            out.update({f"{name}_measured": c.measured, f"{name}_model": c.model})
        return out


def compare_measured(
    params: Mapping[str, Any],
    f_hz: Any,
    measured: Mapping[str, Any],
    *,
    reference: Any = None,
    model: Any = None,
) -> MeasuredComparison:
    """Compare measured columns (see :data:`MEASURED_COLUMNS`) with the model.

    Parameters
    ----------
    params : Parameters or mapping
        The glove and hand-arm parameters.
    f_hz : array_like
        The measured frequencies (Hz).
    measured : mapping of str to array_like
        Measured columns by name (:data:`MEASURED_COLUMNS`).
    reference, model : Model, optional
        The ungloved and gloved models (default the thesis's; a hand's ``on_wheel``).

    Returns
    -------
    MeasuredComparison
        Each column against the model.

    Examples
    --------
    The model compared with itself has no error:

    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> f = np.geomspace(10, 500, 30)
    >>> c = compare_measured(GEL_GLOVE, f, {"palm_relative": transmissibility(GEL_GLOVE, f).palm.relative})
    >>> c.comparisons["palm_relative"].rms_log10_error < 1e-14
    True
    """
    f = np.asarray(f_hz, dtype=float)
    models = {k: v for k, v in (("reference", reference), ("model", model)) if v is not None}
    model = transmissibility(params, f, **models)
    bands = np.rint(10 * np.log10(f)).astype(int)
    out = {}
    for name, values in measured.items():
        if name not in MEASURED_COLUMNS:
            raise AvgloveError(
                f"measured column {name!r} is not known; allowed: {', '.join(MEASURED_COLUMNS)}"
            )
        site, kind = MEASURED_COLUMNS[name]
        predicted = getattr(model.site(site), kind)
        values = np.asarray(values, dtype=float)
        deviation = np.abs(values / predicted - 1)
        unique = np.unique(bands)
        worst = np.array([deviation[bands == b].max() for b in unique])
        out[name] = ColumnComparison(name, values, predicted, unique, worst)
    return MeasuredComparison(f, out)
