"""A measured relative transmissibility (palm, fingers, their standard deviations), checked, and synthetic
measurements drawn from a model."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ...errors import AvgloveError

__all__ = ["FIT_COLUMNS", "FIT_ALIASES", "MAX_FREQUENCY_HZ", "Measurement", "synthetic_measurement"]


FIT_COLUMNS = ("frequency_hz", "T_p", "T_f", "T_p_std", "T_f_std")
"""The columns of a measured-transmissibility CSV; ``frequency_hz`` and ``T_p`` are required."""


FIT_ALIASES = {
    "palm_relative": "T_p",
    "finger_relative": "T_f",
    "palm_relative_std": "T_p_std",
    "finger_relative_std": "T_f_std",
}
"""The column names of ``compare`` (``avglove.studies.measured.MEASURED_COLUMNS``), accepted by ``fit`` too."""


MAX_FREQUENCY_HZ = 20000.0
"""The highest measured frequency accepted (Hz): the top of one-third-octave band 43."""


_SITES = {"T_p": "palm", "T_f": "finger"}


@dataclass(frozen=True, eq=False)
class Measurement:
    """A measured relative transmissibility: ``T_p`` (palm) and optionally ``T_f`` (fingers).

    Parameters
    ----------
    frequency_hz : array_like
        Increasing, positive frequencies (Hz), narrow band or band centres.
    T_p : array_like
        Relative palm transmissibility (gloved over bare hand), finite and > 0.
    T_f : array_like, optional
        Relative finger transmissibility.
    T_p_std, T_f_std : array_like, optional
        Standard deviations (> 0), used as weights; give them for every curve or none.
    source : str
        Where the data came from (named in messages).

    Examples
    --------
    >>> m = Measurement([25.0, 50.0, 100.0], [1.0, 0.95, 0.9], T_p_std=[0.03, 0.03, 0.03])
    >>> m.curves, m.n_values, m.weighted
    (('T_p',), 3, True)
    >>> Measurement([50.0, 25.0], [1.0, 1.0])
    Traceback (most recent call last):
    ...
    avglove.errors.AvgloveError: the measurement: frequency_hz must increase; row 2 (25) follows 50
    """

    frequency_hz: np.ndarray
    T_p: np.ndarray
    T_f: np.ndarray | None = None
    T_p_std: np.ndarray | None = None
    T_f_std: np.ndarray | None = None
    source: str = "the measurement"

    def __post_init__(self) -> None:
        where = self.source
        f = _increasing_frequencies(self.frequency_hz, where)
        object.__setattr__(self, "frequency_hz", f)
        for name in ("T_p", "T_f", "T_p_std", "T_f_std"):
            value = getattr(self, name)
            if value is None:
                continue
            v = np.asarray(value, dtype=float).reshape(-1)
            if v.shape != f.shape:
                raise AvgloveError(f"{where}: {name} has {v.size} values for {f.size} frequencies")
            bad = ~np.isfinite(v) | (v <= 0)
            if np.any(bad):
                i = int(np.argmax(bad))
                raise AvgloveError(
                    f"{where}: {name} {v[i]:g} (row {i + 1}) is not allowed: it must be finite and > 0"
                )
            object.__setattr__(self, name, v)
        if self.T_f is None and self.T_f_std is not None:
            raise AvgloveError(f"{where}: T_f_std is given without T_f")
        weighted = [self.T_p_std is not None] + ([self.T_f_std is not None] if self.T_f is not None else [])
        if any(weighted) and not all(weighted):
            raise AvgloveError(
                f"{where}: give a std column for every curve or none (weights for T_p and T_f alike)"
            )

    @classmethod
    def from_csv(
        cls, path: str | Path, option: str = "--measured", records: Mapping[str, int] | None = None
    ) -> Measurement:
        """Read ``frequency_hz, T_p[, T_f][, T_p_std][, T_f_std]`` (:data:`FIT_COLUMNS`; or ``compare``'s names,
        :data:`FIT_ALIASES`) from a CSV, or ``T_p`` and ``T_f`` from a Universal File's FRF records named so."""
        from ...io import read_csv_columns
        from ...uff import is_uff, read_frfs

        if is_uff(path):  # FRF records named T_p, T_f (or palm_relative, finger_relative): their moduli
            f, frfs = read_frfs(path, option, ("T_p", "T_f"), aliases=FIT_ALIASES, records=records)
            if "T_p" not in frfs:
                raise AvgloveError(f"{option} {str(path)!r}: no record named T_p (palm_relative)")
            data = {"frequency_hz": f, **{name: np.abs(values) for name, values in frfs.items()}}
        else:
            if records:
                raise AvgloveError(
                    f"--record does not apply to {option} {str(path)!r}: it chooses a Universal File's records"
                )
            data = read_csv_columns(
                path, FIT_COLUMNS, required=FIT_COLUMNS[:2], option=option, aliases=FIT_ALIASES
            )
        return cls(**{k: data.get(k) for k in FIT_COLUMNS}, source=f"{option} {str(path)!r}")

    @property
    def curves(self) -> tuple[str, ...]:
        """``("T_p",)`` or ``("T_p", "T_f")``."""
        return ("T_p",) if self.T_f is None else ("T_p", "T_f")

    @property
    def n_values(self) -> int:
        """Measured values: frequencies x curves."""
        return self.frequency_hz.size * len(self.curves)

    @property
    def weighted(self) -> bool:
        return self.T_p_std is not None

    def log10_values(self) -> np.ndarray:
        return np.concatenate([np.log10(getattr(self, c)) for c in self.curves])

    def log10_sigma(self) -> np.ndarray:
        """The standard deviation of each value in log10 (ones where no std column is given)."""
        if not self.weighted:
            return np.ones(self.n_values)
        return np.concatenate(
            [getattr(self, f"{c}_std") / (getattr(self, c) * np.log(10)) for c in self.curves]
        )


def _increasing_frequencies(value: Any, where: str) -> np.ndarray:
    """A measurement's frequencies: some, finite, > 0, at most :data:`MAX_FREQUENCY_HZ`, increasing."""
    f = np.asarray(value, dtype=float).reshape(-1)
    if f.size == 0:
        raise AvgloveError(f"{where}: no frequencies")
    if not np.all(np.isfinite(f)) or np.any(f <= 0) or np.any(f > MAX_FREQUENCY_HZ):
        i = int(np.argmax(~np.isfinite(f) | (f <= 0) | (f > MAX_FREQUENCY_HZ)))
        raise AvgloveError(
            f"{where}: frequency_hz {f[i]:g} (row {i + 1}) is not allowed: frequencies must be "
            f"> 0 and <= {MAX_FREQUENCY_HZ:g} Hz"
        )
    if np.any(np.diff(f) <= 0):
        i = int(np.argmax(np.diff(f) <= 0)) + 1
        raise AvgloveError(
            f"{where}: frequency_hz must increase; row {i + 1} ({f[i]:g}) follows {f[i - 1]:g}"
        )
    return f


def _value_labels(measurement: Measurement) -> list[tuple[str, float]]:
    """``(site, frequency)`` of each measured value, curves after one another."""
    return [(_SITES[c], float(f)) for c in measurement.curves for f in measurement.frequency_hz]


def synthetic_measurement(
    true: Mapping[str, Any],
    f_hz: Any,
    *,
    noise: float = 0.03,
    fingers: bool = True,
    rng: np.random.Generator | int | None = None,
    std: bool = False,
) -> Measurement:
    """A "measured" glove made by the model plus multiplicative noise: ``T 10^(e log10(1 + noise))``.

    ``e`` is standard normal per value (seeded by ``rng``). For tests, the
    documentation and the report's worked example.

    Parameters
    ----------
    true : Parameters or mapping
        The glove the "measurement" is made of.
    f_hz : array_like
        Increasing frequencies (Hz).
    noise : float, default 0.03
        The multiplicative noise (0 for exact model data).
    fingers : bool, default True
        Also ``T_f``.
    rng : numpy.random.Generator or int, optional
        The noise's seed.
    std : bool, default False
        Add std columns ``noise x T``.

    Returns
    -------
    Measurement

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> m = synthetic_measurement(GEL_GLOVE, [25.0, 100.0, 400.0], rng=1, std=True)
    >>> m.curves, m.weighted
    (('T_p', 'T_f'), True)
    """
    from ...metrics.transmissibility import transmissibility

    rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    f = np.asarray(f_hz, dtype=float)
    r = transmissibility(true, f)
    curves = {"T_p": np.ravel(r.palm.relative)}
    if fingers:
        curves["T_f"] = np.ravel(r.finger.relative)
    scale = np.log10(1 + noise)
    noisy = {k: v * 10 ** (scale * rng.standard_normal(v.size)) for k, v in curves.items()}
    stds = {f"{k}_std": noise * v for k, v in noisy.items()} if std else {}
    return Measurement(frequency_hz=f, **noisy, **stds, source="the synthetic measurement")
