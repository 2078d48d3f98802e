"""A hand identified from a measured driving-point impedance, with the machinery of the glove fit.

The data are ``|Z|`` and the phase of ``Z`` at increasing frequencies (optionally their standard
deviations). The residual of a value is the complex logarithm's: ``log10 |Z|`` and ``phase / ln 10``
(radians), so that a 10 % error of the modulus and a 2.5 degree error of the phase weigh about the
same; with standard deviations, ``sigma = std_|Z| / (|Z| ln 10)`` and ``sigma = std_phase / ln 10``
(radians). The topology is a preset's (or a hand file's): its parameters are fitted within bounds
(default: each value / 3 to x 3, stiffness and damping as ``log10``), from a seeded Sobol sample
screened in one batch, the best starts refined by :func:`scipy.optimize.least_squares`; the
intervals, the adequacy test, the identifiability and the outliers are the glove fit's
(:func:`~avglove.studies.fit.fit_glove`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ...core.hands import Hand, get_hand
from ...core.parameters import GEL_GLOVE, PHYSICAL_MAX, Parameters
from ...errors import AvgloveError
from ...limits import HAND_BOUND_FACTOR
from ...metrics.impedance import DrivingPoint, ImpedanceCheck, driving_point, hand_impedance
from ...results import TabularResult, flat_table
from .measurement import _increasing_frequencies
from .minimizer import ALPHA, OUTLIER_THRESHOLD
from .problem import _Curves
from .result import fitted_parameters
from .space import FitSpace, _check_settings, _checked_bounds, _enough_values
from .uncertainty import _solve

__all__ = ["IMPEDANCE_COLUMNS", "ImpedanceMeasurement", "hand_fit_space", "HandFit", "fit_hand"]

IMPEDANCE_COLUMNS = ("frequency_hz", "modulus", "phase_deg", "modulus_std", "phase_std_deg")
"""The columns of a measured-impedance CSV; the first three are required (|Z| in N s/m, phase in degrees)."""

_LN10 = np.log(10.0)


@dataclass(frozen=True, eq=False)
class ImpedanceMeasurement:
    """A measured driving-point impedance: ``|Z|`` (N s/m) and its phase (degrees), optionally their stds.

    Parameters
    ----------
    frequency_hz : array_like
        Increasing frequencies (Hz), > 0.
    modulus : array_like
        ``|Z|`` (N s/m), finite and > 0.
    phase_deg : array_like
        The phase of ``Z`` (degrees), from -180 to 180.
    modulus_std, phase_std_deg : array_like, optional
        Standard deviations (> 0), used as weights; give both or neither.
    source : str
        Where the data came from (named in messages).

    Examples
    --------
    >>> m = ImpedanceMeasurement([10.0, 20.0], [150.0, 200.0], [30.0, 25.0])
    >>> m.curves, m.n_values, m.weighted
    (('modulus', 'phase'), 4, False)
    """

    frequency_hz: np.ndarray
    modulus: np.ndarray
    phase_deg: np.ndarray
    modulus_std: np.ndarray | None = None
    phase_std_deg: np.ndarray | None = None
    source: str = "the measurement"

    def __post_init__(self) -> None:
        where = self.source
        f = _increasing_frequencies(self.frequency_hz, where)
        object.__setattr__(self, "frequency_hz", f)
        checks = {
            "modulus": (lambda v: np.isfinite(v) & (v > 0), "finite and > 0 (N s/m)"),
            "phase_deg": (lambda v: np.isfinite(v) & (np.abs(v) <= 180), "from -180 to 180 degrees"),
            "modulus_std": (lambda v: np.isfinite(v) & (v > 0), "finite and > 0"),
            "phase_std_deg": (lambda v: np.isfinite(v) & (v > 0), "finite and > 0"),
        }
        for name, (good, allowed) in checks.items():
            value = getattr(self, name)
            if value is None:
                continue
            v = np.asarray(value, dtype=float).reshape(-1)
            if v.shape != f.shape:
                raise AvgloveError(f"{where}: {name} has {v.size} values for {f.size} frequencies")
            if not np.all(good(v)):
                i = int(np.argmax(~good(v)))
                raise AvgloveError(
                    f"{where}: {name} {v[i]:g} (row {i + 1}) is not allowed: it must be {allowed}"
                )
            object.__setattr__(self, name, v)
        if (self.modulus_std is None) != (self.phase_std_deg is None):
            raise AvgloveError(f"{where}: give modulus_std and phase_std_deg together, or neither")

    @classmethod
    def from_csv(
        cls, path: str | Path, option: str = "--measured", records: Mapping[str, int] | None = None
    ) -> ImpedanceMeasurement:
        """Read ``frequency_hz, modulus, phase_deg[, modulus_std, phase_std_deg]`` (:data:`IMPEDANCE_COLUMNS`)."""
        from ...io import read_csv_columns
        from ...uff import is_uff, read_frfs

        if is_uff(path):  # one FRF record named Z (as impedance --uff writes it: "Z <hand>"), in N s/m
            f, frfs = read_frfs(path, option, ("Z",), quantity="impedance", records=records)
            z = frfs["Z"]
            data = {"frequency_hz": f, "modulus": np.abs(z), "phase_deg": np.degrees(np.angle(z))}
        else:
            if records:
                raise AvgloveError(
                    f"--record does not apply to {option} {str(path)!r}: it chooses a Universal File's records"
                )
            data = read_csv_columns(path, IMPEDANCE_COLUMNS, required=IMPEDANCE_COLUMNS[:3], option=option)
        return cls(**{k: data.get(k) for k in IMPEDANCE_COLUMNS}, source=f"{option} {str(path)!r}")

    @property
    def curves(self) -> tuple[str, ...]:
        """The fitted curves, after one another: ``("modulus", "phase")``."""
        return ("modulus", "phase")

    @property
    def n_values(self) -> int:
        """Measured values: frequencies x 2."""
        return 2 * self.frequency_hz.size

    @property
    def weighted(self) -> bool:
        """Whether standard deviations weight the values."""
        return self.modulus_std is not None

    def log10_values(self) -> np.ndarray:
        """``log10 |Z|`` then ``phase / ln 10`` (radians): the complex ``log10 Z``'s two parts."""
        return np.concatenate([np.log10(self.modulus), np.deg2rad(self.phase_deg) / _LN10])

    def log10_sigma(self) -> np.ndarray:
        """The standard deviation of each value in the same units (ones without std columns)."""
        if not self.weighted:
            return np.ones(self.n_values)
        return np.concatenate(
            [self.modulus_std / (self.modulus * _LN10), np.deg2rad(self.phase_std_deg) / _LN10]
        )


def hand_fit_space(
    hand: Hand,
    params: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    base: Parameters = GEL_GLOVE,
) -> FitSpace:
    """The hand's parameters fitted and their bounds (default all; each value / 3 to x 3).

    Parameters
    ----------
    hand : Hand
        The topology and the values the default bounds centre on.
    params : sequence of str, optional
        The fitted parameters (default every parameter of the hand).
    bounds : mapping of str to (float, float), optional
        Bounds (SI units) of fitted parameters.
    base : Parameters
        Where a hand that takes the parameter set's values (the thesis's) reads them.

    Returns
    -------
    FitSpace

    Examples
    --------
    >>> s = hand_fit_space(get_hand("dong2007-grip"), ["M1", "k1"])
    >>> s.names, s.log.tolist(), round(float(s.upper[1]))
    (('M1', 'k1'), [False, True], 10131)
    """
    values = hand.parameter_values(base)
    names = tuple(hand.symbols if params is None else params)
    bounds = _checked_bounds(names, bounds)
    unknown = [n for n in names if n not in hand.kinds]
    if unknown:
        raise AvgloveError(
            f"params: hand {hand.name!r} has no parameter {unknown[0]!r}; its parameters: {', '.join(hand.symbols)}"
        )
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise AvgloveError(f"params: {repeated[0]} is named twice")
    lower, upper = [], []
    for name in names:
        kind = hand.kinds[name]
        lo, hi = bounds.get(name, (values[name] / HAND_BOUND_FACTOR, values[name] * HAND_BOUND_FACTOR))
        least = 0.0 if kind != "mass" else np.nextafter(0.0, 1.0)
        if not (np.isfinite(lo) and np.isfinite(hi) and least <= lo < hi <= PHYSICAL_MAX[kind]):
            raise AvgloveError(
                f"variable {name}: bounds {lo:g} to {hi:g} are not allowed: a {kind} needs "
                f"{'0 <' if kind == 'mass' else '0 <='} lower < upper <= {PHYSICAL_MAX[kind]:g}"
            )
        lower.append(float(lo))
        upper.append(float(hi))
    log = np.array([hand.kinds[n] in ("stiffness", "damping") and lo > 0 for n, lo in zip(names, lower)])
    return FitSpace(names, np.array(lower), np.array(upper), log)


class _ImpedanceCurves(_Curves):
    """``log10 |Z|`` and ``phase / ln 10`` of a batch of hands at the measured frequencies."""

    def __init__(
        self, measurement: ImpedanceMeasurement, space: FitSpace, hand: Hand, values: Mapping[str, Any]
    ):
        self.space = space
        self.hand = hand
        self.values = dict(values)
        self.f = measurement.frequency_hz

    def impedance(self, U: np.ndarray) -> np.ndarray:
        """``Z`` of the designs ``U`` (fitting coordinates), ``(N, F)``."""
        theta = self.space.from_u(np.atleast_2d(U))
        values = dict(self.values)
        values.update({name: theta[:, j] for j, name in enumerate(self.space.names)})
        return hand_impedance(self.hand, values, self.f)

    def log10_T(self, U: np.ndarray) -> np.ndarray:
        Z = self.impedance(U)
        out = np.concatenate([np.log10(np.abs(Z)), np.angle(Z) / _LN10], axis=-1)
        if not np.all(np.isfinite(out)):
            raise AvgloveError("the hand gave a non-finite impedance inside the bounds (a singular system)")
        return out


@dataclass(frozen=True, eq=False)
class HandFit(TabularResult):
    """A hand identified from a measured impedance: its parameters, their uncertainty, the fit and the ISO check.

    Attributes
    ----------
    hand : Hand
        The fitted hand (its values: the fit and every parameter not fitted); ``hand.to_toml()`` is its file.
    names : tuple of str
    values, stderr : ndarray
        The fitted values and their standard errors (SI units).
    ci95, ci95_jacobian : ndarray, shape (p, 2)
        95% intervals (the bootstrap's where it ran, else the Jacobian's), and the Jacobian's.
    identifiable : ndarray of bool
    reasons : tuple of str
    correlation : ndarray, shape (p, p)
    measurement : ImpedanceMeasurement
    fitted : DrivingPoint
        The fitted hand's impedance at the measured frequencies.
    residual_rms_log10 : float
        The r.m.s. of the residuals in log10 units (modulus and phase together).
    goodness : Goodness
    at_bound : ndarray of bool
    check : ImpedanceCheck
        The fitted hand against the ISO 10068 range of its axis at the 18 centres.
    settings : dict

    Examples
    --------
    >>> from avglove.metrics.impedance import driving_point
    >>> z = driving_point("dong2007-grip")
    >>> fit = fit_hand(ImpedanceMeasurement(z.frequency_hz, z.modulus, z.phase_deg), "dong2007-grip",
    ...                params=["k1"], starts=1, candidates=64)
    >>> fit.hand.name, int(fit.check.modulus_inside.sum()) == int(driving_point("dong2007-grip").check().modulus_inside.sum())
    ('dong2007-grip-fitted', True)
    """

    hand: Hand
    names: tuple[str, ...]
    values: np.ndarray
    stderr: np.ndarray
    ci95: np.ndarray
    ci95_jacobian: np.ndarray
    identifiable: np.ndarray
    reasons: tuple[str, ...]
    correlation: np.ndarray
    measurement: ImpedanceMeasurement
    fitted: DrivingPoint
    residual_rms_log10: float
    goodness: Any
    at_bound: np.ndarray
    check: ImpedanceCheck
    settings: dict[str, Any]

    def columns(self) -> dict[str, np.ndarray]:
        """Measured and fitted ``|Z|`` and phase per frequency."""
        m = self.measurement
        return flat_table(
            m.frequency_hz,
            (),
            {
                "measured_modulus": m.modulus,
                "fitted_modulus": self.fitted.modulus,
                "measured_phase_deg": m.phase_deg,
                "fitted_phase_deg": self.fitted.phase_deg,
            },
        )

    def outliers(self) -> list[dict[str, Any]]:
        """The values named outliers: the curve, the frequency and the standardized residual."""
        f = self.measurement.frequency_hz
        return [
            {
                "curve": self.measurement.curves[int(i) // f.size],
                "frequency_hz": float(f[int(i) % f.size]),
                "standardized_residual": float(self.goodness.standardized[int(i)]),
            }
            for i in self.goodness.outliers
        ]

    def to_dict(self) -> dict[str, Any]:
        """The ``fit-hand.json`` of ``avglove fit-hand``."""
        return {
            "hand": self.hand.describe(),
            "parameters": fitted_parameters(self),
            "values": {k: float(v) for k, v in self.hand.values.items()},
            "goodness_of_fit": self.goodness.to_dict(),
            "outliers": self.outliers(),
            "residual_rms_log10": self.residual_rms_log10,
            "not_identifiable": [n for n, i in zip(self.names, self.identifiable) if not i],
            "correlation": {
                a: {b: float(self.correlation[i, j]) for j, b in enumerate(self.names)}
                for i, a in enumerate(self.names)
            },
            "iso": self.check.to_dict(),
            "settings": self.settings,
        }

    def plot(self, **kwargs: Any) -> Any:
        """Measured points and the fitted hand's impedance, the ISO range of its axis shaded; return the figure."""
        from ...metrics.impedance import iso10068_range
        from ...plotting.impedance import plot_impedance

        m = self.measurement
        curve = driving_point(self.hand, np.geomspace(m.frequency_hz[0], m.frequency_hz[-1], 200))
        return plot_impedance(
            curve, iso10068_range(self.hand.axis), measured=(m.frequency_hz, m.modulus, m.phase_deg), **kwargs
        )


def fit_hand(
    measurement: ImpedanceMeasurement,
    hand: str | Hand = "thesis",
    *,
    params: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    base: Parameters = GEL_GLOVE,
    name: str | None = None,
    axis: str | None = None,
    starts: int = 8,
    candidates: int = 4096,
    bootstrap: int = 0,
    bootstrap_method: str = "studentized",
    rng: np.random.Generator | int | None = 1,
    alpha: float = ALPHA,
    loss: str = "linear",
    outlier_threshold: float = OUTLIER_THRESHOLD,
    on_progress: Any = None,
) -> HandFit:
    """Identify a hand's parameters from a measured driving-point impedance.

    Parameters
    ----------
    measurement : ImpedanceMeasurement
    hand : str or Hand, default "thesis"
        The topology (a preset, a hand file or a :class:`~avglove.core.hands.Hand`); its values centre
        the default bounds and fix every parameter not fitted.
    params : sequence of str, optional
        The parameters fitted (default all of the hand's).
    bounds : mapping of str to (float, float), optional
        Bounds of fitted parameters (SI units).
    base : Parameters
        Where a hand that takes the parameter set's values (the thesis's) reads them.
    name : str, optional
        The fitted hand's name (default ``"<hand>-fitted"``).
    axis : {"x_h", "y_h", "z_h"}, optional
        The fitted hand's axis (default the topology's): the ISO 10068 range it is checked against.
    starts, candidates, bootstrap, bootstrap_method, rng, alpha, loss, outlier_threshold, on_progress
        As for :func:`~avglove.studies.fit.fit_glove`.

    Returns
    -------
    HandFit

    Examples
    --------
    A hand's own impedance is fitted back:

    >>> from avglove.metrics.impedance import driving_point
    >>> truth = get_hand("dong2013-x").replace(K2=5000.0, C2=40.0)
    >>> z = driving_point(truth)
    >>> data = ImpedanceMeasurement(z.frequency_hz, z.modulus, z.phase_deg)
    >>> fit = fit_hand(data, "dong2013-x", params=["K2", "C2"], starts=2)
    >>> [round(float(v)) for v in fit.values]
    [5000, 40]
    """
    rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    _check_settings(
        starts=starts,
        candidates=candidates,
        bootstrap=bootstrap,
        alpha=alpha,
        outlier_threshold=outlier_threshold,
        loss=loss,
        bootstrap_method=bootstrap_method,
    )
    topology = get_hand(hand)
    space = hand_fit_space(topology, params, bounds, base)
    _enough_values(measurement, len(space.names))
    start = topology.parameter_values(base)
    solved = _solve(
        _ImpedanceCurves(measurement, space, topology, start),
        measurement,
        space,
        loss=loss,
        starts=starts,
        candidates=candidates,
        bootstrap=bootstrap,
        bootstrap_method=bootstrap_method,
        rng=rng,
        alpha=alpha,
        outlier_threshold=outlier_threshold,
        on_progress=on_progress,
    )
    state = solved.state
    values = dict(start)
    values.update({n: float(v) for n, v in zip(space.names, state.spread.theta)})
    fitted = _fitted_hand(topology, values, measurement, name, axis)
    at_measured = DrivingPoint(
        fitted, measurement.frequency_hz, hand_impedance(fitted, values, measurement.frequency_hz)
    )
    return HandFit(
        hand=fitted,
        **solved.fields(),
        measurement=measurement,
        fitted=at_measured,
        check=driving_point(fitted).check(),
        settings=_settings(topology, measurement, space, starts, solved.candidates, bootstrap, loss),
    )


def _fitted_hand(
    topology: Hand,
    values: dict[str, float],
    measurement: ImpedanceMeasurement,
    name: str | None,
    axis: str | None,
) -> Hand:
    """The topology with the fitted values (and every other value it had), named and cited as fitted."""
    return dataclasses.replace(
        topology,
        name=name or f"{topology.name}-fitted",
        axis=axis or topology.axis,
        values=values,
        title=f"{topology.name}'s topology fitted to {measurement.source}",
        citation=f"identified by avglove fit-hand from {measurement.source}",
        provenance=f"the topology and the values not fitted: {topology.citation or topology.name}",
        natural_frequencies_hz=(),
        tolerance=0.0,
    )


def _settings(
    topology: Hand,
    measurement: ImpedanceMeasurement,
    space: FitSpace,
    starts: int,
    candidates: int,
    bootstrap: int,
    loss: str,
) -> dict[str, Any]:
    """What the fit did, for ``fit-hand.json``."""
    return {
        "model": f"the driving-point model of {topology.name!r} (its skin masses moving with the handle)",
        "residual": "log10 |Z| and phase / ln 10 (radians), each (model - measured) / sigma"
        + (", sigma from the std columns" if measurement.weighted else ", sigma = 1 without std columns"),
        "fitted_as": {n: "log10" if lg else "value" for n, lg in zip(space.names, space.log)},
        "bounds": {n: [float(a), float(b)] for n, a, b in zip(space.names, space.lower, space.upper)},
        "starts": int(starts),
        "candidates": candidates,
        "bootstrap": int(bootstrap),
        "loss": loss,
    }
