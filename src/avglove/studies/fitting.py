"""Identify a glove's model from its measured transmissibility, then predict it on the steering wheel.

A glove maker measures the relative palm transmissibility ``T_p`` of their
glove (the ISO 10819 quantity: gloved over bare-hand palm response) in
one-third-octave bands or narrow band, sometimes the fingers' ``T_f`` too.
:func:`fit_glove` finds the glove parameters of the 6-DOF model that
reproduce it:

- **Weighted least squares on log transmissibility**, ``r = (log10 T_model -
  log10 T_measured) / sigma``, with ``sigma = std / (T ln 10)`` from the
  standard deviation columns where given (else 1, and the covariance is
  scaled by the residual variance). Stiffness and damping are fitted as
  ``log10`` of their value, masses as they are, within bounds (the Sec. 5.2
  design space by default), by :func:`scipy.optimize.least_squares`
  (trust-region reflective) with a central-difference Jacobian evaluated in
  one batched kernel call.
- **Multi-start**: a scrambled Sobol sample of the bounds (seeded) is screened
  with the batched kernel, thousands of candidates at once, and the best
  ``starts`` are refined; the best refinement is the fit.
- **Uncertainty**: each parameter's standard error and 95% interval from the
  Jacobian (``t`` quantile of ``n - p`` degrees of freedom where the noise is
  estimated), and with ``bootstrap = B`` from a seeded residual bootstrap (B
  refits to the fitted curve plus resampled residuals, percentile intervals).
- **Identifiability**, in words: a parameter is not identified where its
  relative standard error exceeds 100%, its correlation with another has
  magnitude above 0.95, or sweeping it across its bounds (the others at the
  fit) moves the model curve by less than the noise.
- **Prediction**: T_pw and T_fw per range and the ISO 10819 screening
  estimate of the fitted glove (both conventions), with 95% intervals from the
  bootstrap's parameter sets or, without it, from parameter sets drawn from
  the fit's covariance; the fitted relative curves over 1-1250 Hz with their band.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats
from scipy.optimize import least_squares
from scipy.stats import qmc

from ..core.handarm import GLOVED, UNGLOVED
from ..core.parameters import GEL_GLOVE, Parameters, parameter_kind
from ..errors import AvgloveError
from ..limits import BOOTSTRAP_METHODS, HAND_BOUND_FACTOR, LOSSES, RANGES_SPAN
from ..optimize.space import DesignSpace
from ..results import TabularResult
from .fit_diagnostics import Goodness, goodness_of_fit, leverage, profile_rises

__all__ = [
    "FIT_COLUMNS",
    "FIT_ALIASES",
    "Measurement",
    "FitSpace",
    "fit_space",
    "GloveFit",
    "fit_glove",
    "synthetic_measurement",
    "HAND_BOUND_FACTOR",
    "MAX_FREQUENCY_HZ",
    "ALPHA",
    "OUTLIER_THRESHOLD",
    "AT_BOUND",
    "PROFILE_FRACTIONS",
    "CONFIDENCE",
    "LOSSES",
    "BOOTSTRAP_METHODS",
    "EXAMPLE_GLOVE",
]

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


MAX_RELATIVE_STDERR = 1.0
"""A relative standard error above this is reported beside the profile's verdict."""
MAX_CORRELATION = 0.95
"""A correlation above this is reported; alone it does not make a parameter unidentified."""
ALPHA = 0.01
"""The level of the adequacy test: the model explains the data when its p-value is at least this."""
OUTLIER_THRESHOLD = 3.5
"""A value whose standardized residual exceeds this in magnitude is named an outlier."""
AT_BOUND = 1e-3
"""A parameter within this fraction of its range (fitting coordinates) of a bound is at the bound."""
PROFILE_FRACTIONS = (0.0, 0.5, 1.0)
"""Where across its bounds (fitting coordinates) each parameter is fixed for its profile: at each bound and
half-way (on each side of the fit, from the bound inward, until the chi-square rises above the threshold)."""
PROFILE_TOL = 1e-10
"""The relative tolerance of a profile's refits (the rises are needed to a few digits, not the parameters)."""
PROFILE_EVALUATIONS = 30
"""A profile's refit stops after this many evaluations per parameter (its rise is then an upper bound)."""
CONFIDENCE = 0.95
"""The level of the intervals and of the profile's threshold."""
RESOLUTION_LOG10 = float(np.log10(1.001))
"""The finest change of a curve a measurement resolves (0.1%), the floor of the noise in the sensitivity test."""

CURVE_HZ = (1.0, 1250.0)
EXAMPLE_GLOVE = {
    "m_g3": 0.05,
    "k_4": 1500.0,
    "k_5": 1500.0,
    "k_6": 3e5,
    "k_7": 5e5,
    "c_4": 0.01,
    "c_5": 0.01,
    "c_6": 60.0,
    "c_7": 40.0,
}
"""A glove of the nine variables of Sec. 5.2, inside its bounds: the report's worked example and the ``fit``
sample's "measured" glove."""
COVARIANCE_DRAWS = 1000
"""Parameter sets drawn from the fit's covariance for the prediction's intervals without a bootstrap."""
_SITES = {"T_p": "palm", "T_f": "finger"}
_SINGULAR = "the model gave a non-finite transmissibility inside the bounds (a singular system)"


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
        f = np.asarray(self.frequency_hz, dtype=float).reshape(-1)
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
    def from_csv(cls, path: str | Path, option: str = "--measured") -> Measurement:
        """Read ``frequency_hz, T_p[, T_f][, T_p_std][, T_f_std]`` (:data:`FIT_COLUMNS`; or ``compare``'s names,
        :data:`FIT_ALIASES`)."""
        from ..io import read_csv_columns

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


@dataclass(frozen=True, eq=False)
class FitSpace:
    """The fitted parameters, their bounds and which are fitted as ``log10`` (stiffness and damping).

    Attributes
    ----------
    names : tuple of str
        The fitted parameters.
    lower, upper : ndarray
        Their bounds (SI units).
    log : ndarray of bool
        Which are fitted as ``log10`` of their value.

    Examples
    --------
    >>> space = fit_space(["k_6", "m_g3"])
    >>> space.to_u([1e5, 0.05]).tolist(), space.from_u([5.0, 0.05]).tolist()
    ([5.0, 0.05], [100000.0, 0.05])
    """

    names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    log: np.ndarray

    def to_u(self, theta: np.ndarray) -> np.ndarray:
        theta = np.asarray(theta, dtype=float)
        return np.where(self.log, np.log10(np.where(self.log, theta, 1.0)), theta)

    def from_u(self, u: np.ndarray) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        return np.where(self.log, 10.0 ** np.where(self.log, u, 0.0), u)

    @property
    def u_lower(self) -> np.ndarray:
        return self.to_u(self.lower)

    @property
    def u_upper(self) -> np.ndarray:
        return self.to_u(self.upper)


def fit_space(
    params: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    base: Parameters = GEL_GLOVE,
) -> FitSpace:
    """The parameters to fit and their bounds.

    By default the nine glove variables of Sec. 5.2 within its bounds.
    ``bounds`` overrides a fitted parameter's bounds; a parameter outside
    the nine, named without bounds, spans its ``base`` value divided and
    multiplied by :data:`HAND_BOUND_FACTOR`.

    Parameters
    ----------
    params : sequence of str, optional
        The parameters to fit (default the nine glove variables).
    bounds : mapping of str to (float, float), optional
        Bounds (SI units) of fitted parameters.
    base : Parameters
        The parameter set whose values centre the default bounds of parameters outside the nine.

    Returns
    -------
    FitSpace

    Raises
    ------
    AvgloveError
        For an unknown or repeated name, bounds for a parameter not fitted,
        reversed bounds or bounds outside the physical range.

    Examples
    --------
    >>> s = fit_space(["k_6", "c_6", "m_p"])
    >>> s.names, s.log.tolist(), round(float(s.lower[2]), 4)
    (('k_6', 'c_6', 'm_p'), [True, True, False], 0.4873)
    """
    thesis = DesignSpace.thesis()
    names = tuple(thesis.names if params is None else params)
    if not names:
        raise AvgloveError("params: name at least one parameter to fit")
    bounds = dict(bounds or {})
    for name in names:
        parameter_kind(name)
    stray = [n for n in bounds if n not in names]
    if stray:
        raise AvgloveError(
            f"bounds for {stray[0]} do not apply: {stray[0]} is not fitted (fitted: {', '.join(names)})"
        )
    lower, upper = [], []
    for name in names:
        if name in bounds:
            lo, hi = bounds[name]
        elif name in thesis.names:
            j = thesis.names.index(name)
            lo, hi = float(thesis.lower[j]), float(thesis.upper[j])
        else:
            value = float(base[name])
            if value <= 0:
                raise AvgloveError(f"{name} is {value:g} in the base parameters: give its bounds")
            lo, hi = value / HAND_BOUND_FACTOR, value * HAND_BOUND_FACTOR
        lower.append(float(lo))
        upper.append(float(hi))
    checked = DesignSpace(names, lower, upper)  # physical, not reversed, not repeated
    log = np.array(
        [parameter_kind(n) in ("stiffness", "damping") and lo > 0 for n, lo in zip(names, checked.lower)]
    )
    return FitSpace(names, checked.lower, checked.upper, log)


class _Model:
    """The fitted curves, ``log10`` of the relative transmissibility at the measured frequencies, batched."""

    def __init__(self, measurement: Measurement, space: FitSpace, base: Parameters) -> None:
        from ..solvers.harmonic import harmonic_response

        self.space = space
        self.base = base
        self.f = measurement.frequency_hz
        self.sites = [_SITES[c] for c in measurement.curves]
        self.bare = None  # the bare hand, solved once here where the fit leaves it alone
        if not _varies_hand(space):
            bare = harmonic_response(UNGLOVED.assemble(base.as_dict()), self.f)
            self.bare = {s: np.abs(bare.dof(s)) for s in self.sites}

    def log10_T(self, U: np.ndarray) -> np.ndarray:
        """``(N, F x curves)`` for ``(N, p)`` parameter vectors in fitting coordinates."""
        gloved, bare = _amplitudes(self.space, self.base, U, self.f, self.bare)
        with np.errstate(all="ignore"):
            out = np.concatenate([np.log10(gloved[s] / bare[s]) for s in self.sites], axis=-1)
        if not np.all(np.isfinite(out)):
            raise AvgloveError(_SINGULAR)
        return out

    def jacobian(self, u: np.ndarray, steps: np.ndarray) -> np.ndarray:
        """``d log10 T / du`` by central differences, every perturbed design in one batch."""
        p = u.size
        E = np.diag(steps)
        T = self.log10_T(np.vstack([u + E, u - E]))
        return ((T[:p] - T[p:]) / (2 * steps)[:, None]).T


@dataclass(frozen=True, eq=False)
class GloveFit(TabularResult):
    """A fitted glove: parameters with their uncertainty and identifiability, the fit, and its prediction.

    Attributes
    ----------
    names : tuple of str
    values : ndarray
        The best fit (SI units).
    stderr : ndarray
        Standard errors from the Jacobian (SI units; delta method for the log-fitted ones).
    ci95 : ndarray, shape (p, 2)
        95% intervals: the bootstrap's with ``bootstrap > 0``, else the Jacobian's (one-sided at a bound).
    ci95_jacobian : ndarray, shape (p, 2)
    identifiable : ndarray of bool
    reasons : tuple of str
        Why each parameter is or is not identified, in words.
    correlation : ndarray, shape (p, p)
    measurement : Measurement
    fitted : ndarray
        The fitted curves at the measured frequencies (relative T, curves after one another).
    residual_rms_log10 : float
    n_starts : int
        Starts refined.
    bootstrap : int
    performance : dict
        ``{range: {"T_pw", "T_fw", "T_pw_ci95", "T_fw_ci95"}}``.
    screening : dict
        Both conventions, each with medium and high values, their 95% intervals and the verdict.
    curves : dict
        ``frequency_hz`` over 1-1250 Hz and per site the fitted relative curve and its 95% band.
    settings : dict
        How the fit was made, in words and numbers (``fit.json``'s ``settings``).
    goodness : Goodness
        Whether the model explains the data (:func:`~avglove.studies.fit_diagnostics.goodness_of_fit`):
        the test, its p-value, the verdict and its reason, the standardized residuals and the outliers.
    at_bound : ndarray of bool
        Which parameters sit at a bound (their intervals are one-sided).
    profiles : dict
        ``below``, ``above`` (each parameter's largest chi-square rise on each side of the fit), the
        ``threshold`` and the ``points`` of each profile (value, rise).
    without_outliers : dict or None
        Where values are named outliers, the fit without them: ``excluded``, ``parameters``,
        ``goodness_of_fit`` and, with the prediction, ``performance`` and ``screening``.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.metrics.weighting import band_centre_hz
    >>> data = synthetic_measurement(GEL_GLOVE.replace(k_6=3e5), band_centre_hz(np.arange(14, 32)), rng=2)
    >>> fit = fit_glove(data, params=["k_6", "c_6"], starts=2, predict=False)
    >>> sorted(fit.to_dict()["parameters"]), bool(fit.identifiable.all())
    (['c_6', 'k_6'], True)
    """

    names: tuple[str, ...]
    values: np.ndarray
    stderr: np.ndarray
    ci95: np.ndarray
    ci95_jacobian: np.ndarray
    identifiable: np.ndarray
    reasons: tuple[str, ...]
    correlation: np.ndarray
    measurement: Measurement
    fitted: np.ndarray
    residual_rms_log10: float
    n_starts: int
    bootstrap: int
    performance: dict[str, Any]
    screening: dict[str, Any]
    curves: dict[str, Any]
    settings: dict[str, Any] = field(default_factory=dict)
    goodness: Goodness | None = None
    at_bound: np.ndarray | None = None
    profiles: dict[str, Any] = field(default_factory=dict)
    without_outliers: dict[str, Any] | None = None

    @property
    def model_adequate(self) -> bool:
        """Whether the adequacy test does not reject the model (the intervals hold only where it does)."""
        return self.goodness is None or self.goodness.model_adequate

    def residual_map(self) -> dict[str, dict[str, float]]:
        """The standardized residuals, ``{site: {frequency (Hz, as text): value}}``."""
        out: dict[str, dict[str, float]] = {}
        for (site, f), z in zip(_value_labels(self.measurement), self.goodness.standardized):
            out.setdefault(site, {})[f"{f:.6g}"] = float(z)
        return out

    def outlier_bands(self) -> list[dict[str, Any]]:
        """The values whose standardized residual exceeds the threshold: site, frequency, residual."""
        labels = _value_labels(self.measurement)
        z = self.goodness.standardized
        return [
            {"site": labels[i][0], "frequency_hz": labels[i][1], "standardized_residual": float(z[i])}
            for i in self.goodness.outliers
        ]

    @property
    def identifiability_note(self) -> str | None:
        """Said where the degrees of freedom are fewer than the parameters identified, else None."""
        dof = self.goodness.dof
        count = int(self.identifiable.sum())
        if dof >= count:
            return None
        return (
            f"only {dof} degree{'s' if dof != 1 else ''} of freedom for {count} parameters identified: the data "
            "pin them only if the model is exactly right; measure more values to test that"
        )

    @property
    def residual_rms_percent(self) -> float:
        """The RMS residual as a multiplicative error, ``100 (10^rms - 1)`` (%)."""
        return float(100 * (10**self.residual_rms_log10 - 1))

    def parameters(self, base: Parameters = GEL_GLOVE) -> Parameters:
        """The fitted glove as a parameter set (the rest from ``base``)."""
        return base.replace(**dict(zip(self.names, self.values.tolist())))

    def columns(self) -> dict[str, np.ndarray]:
        m = self.measurement
        f = m.frequency_hz
        out: dict[str, np.ndarray] = {"frequency_hz": f}
        for k, curve in enumerate(m.curves):
            measured = getattr(m, curve)
            fitted = self.fitted[k * f.size : (k + 1) * f.size]
            out[f"{curve}_measured"] = measured
            out[f"{curve}_fitted"] = fitted
            out[f"{curve}_residual_log10"] = np.log10(fitted / measured)
        return out

    def to_dict(self) -> dict[str, Any]:
        """The ``fit.json`` of ``avglove fit``."""
        return {
            "parameters": {
                n: {
                    "value": float(v),
                    "stderr": float(s),
                    "ci95": [float(a), float(b)],
                    "ci95_jacobian": [float(c), float(d)],
                    "identifiable": bool(i),
                    "reason": r,
                    "at_bound": bool(at),
                    "profile_rise_below": None if np.isnan(below) else float(below),
                    "profile_rise_above": None if np.isnan(above) else float(above),
                }
                for n, v, s, (a, b), (c, d), i, r, at, below, above in zip(
                    self.names,
                    self.values,
                    self.stderr,
                    self.ci95,
                    self.ci95_jacobian,
                    self.identifiable,
                    self.reasons,
                    self.at_bound,
                    self.profiles["below"],
                    self.profiles["above"],
                )
            },
            "goodness_of_fit": self.goodness.to_dict(),
            "intervals_conditional": not self.model_adequate,
            "residuals": self.residual_map(),
            "outlier_bands": self.outlier_bands(),
            "without_outlier_bands": self.without_outliers,
            "identifiability_note": self.identifiability_note,
            "correlation": {
                a: {b: float(self.correlation[i, j]) for j, b in enumerate(self.names)}
                for i, a in enumerate(self.names)
            },
            "residual_rms_log10": self.residual_rms_log10,
            "residual_rms_percent": self.residual_rms_percent,
            "n_points": int(self.measurement.n_values),
            "n_frequencies": int(self.measurement.frequency_hz.size),
            "curves_fitted": list(self.measurement.curves),
            "not_identifiable": [n for n, i in zip(self.names, self.identifiable) if not i],
            "curves": {k: np.asarray(v).tolist() for k, v in self.curves.items()},
            "performance": self.performance,
            "screening": self.screening,
            "settings": self.settings,
        }


def _refine(
    model: _Model,
    y: np.ndarray,
    sigma: np.ndarray,
    u0: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    steps: np.ndarray,
    *,
    keep: np.ndarray | None = None,
    fixed: int | None = None,
    loss: str = "linear",
    f_scale: float = 1.0,
    tol: float = 1e-15,
    max_nfev: int | None = None,
) -> Any:
    """Least squares from ``u0`` on the values ``keep`` (default all), with parameter ``fixed`` held at
    ``u0``'s value (for a profile), to the relative tolerance ``tol`` within ``max_nfev`` evaluations (default
    100 per parameter); the result's ``x`` is the full parameter vector."""
    rows = np.ones(y.size, dtype=bool) if keep is None else keep
    free = np.ones(u0.size, dtype=bool)
    if fixed is not None:
        free[fixed] = False

    def full(v: np.ndarray) -> np.ndarray:
        u = u0.copy()
        u[free] = v
        return u

    def fun(v: np.ndarray) -> np.ndarray:
        return ((model.log10_T(full(v))[0] - y) / sigma)[rows]

    def jac(v: np.ndarray) -> np.ndarray:
        # keep the differences inside the bounds
        J = model.jacobian(np.clip(full(v), lo + steps, hi - steps), steps) / sigma[:, None]
        return J[rows][:, free]

    result = least_squares(
        fun,
        np.clip(u0, lo, hi)[free],
        jac=jac,
        bounds=(lo[free], hi[free]),
        method="trf",
        x_scale=(hi - lo)[free],
        loss=loss,
        f_scale=f_scale,
        ftol=tol,
        xtol=tol,
        gtol=tol,
        max_nfev=max_nfev if max_nfev is not None else 100 * u0.size,
    )
    result.x = full(result.x)
    return result


def _sensitivity(model: _Model, u: np.ndarray, n: int = 25) -> np.ndarray:
    """Per parameter, the largest change of the model curve (log10) as it sweeps its bounds, the others at ``u``."""
    p = u.size
    grid = np.linspace(model.space.u_lower, model.space.u_upper, n)  # (n, p)
    U = np.repeat(u[None], n * p, axis=0)
    for j in range(p):
        U[j * n : (j + 1) * n, j] = grid[:, j]
    T = model.log10_T(U).reshape(p, n, -1)
    return np.max(np.max(T, axis=1) - np.min(T, axis=1), axis=1)


def _percentiles(samples: np.ndarray) -> np.ndarray:
    return np.percentile(samples, [2.5, 97.5], axis=0).T


def _checked_space(
    measurement: Measurement, params: Any, bounds: Any, base: Parameters, **settings: Any
) -> FitSpace:
    """The fitted space, with more values than parameters, and the settings checked."""
    _check_settings(**settings)
    space = fit_space(params, bounds, base)
    p = len(space.names)
    if measurement.n_values <= p:
        raise AvgloveError(
            f"{measurement.source}: {measurement.n_values} measured values for {p} fitted parameters: need "
            "more values than parameters (fit fewer with params, or measure more)"
        )
    return space


def _check_settings(**settings: Any) -> None:
    """Whole-number budgets, the level, the threshold, the loss and the bootstrap's method."""
    for name, least in (("starts", 1), ("candidates", 1), ("bootstrap", 0)):
        value = settings[name]
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
            raise AvgloveError(f"{name} = {value!r} is not allowed: a whole number >= {least}")
    alpha, threshold = settings["alpha"], settings["outlier_threshold"]
    if isinstance(alpha, bool) or not (isinstance(alpha, (int, float)) and 0 < alpha < 1):
        raise AvgloveError(f"alpha = {alpha!r} is not allowed: a number > 0 and < 1")
    if isinstance(threshold, bool) or not (isinstance(threshold, (int, float)) and 1 <= threshold < np.inf):
        raise AvgloveError(f"outlier_threshold = {threshold!r} is not allowed: a number >= 1")
    for name, allowed in (("loss", LOSSES), ("bootstrap_method", BOOTSTRAP_METHODS)):
        if settings[name] not in allowed:
            raise AvgloveError(f"{name} = {settings[name]!r} is not allowed: one of {', '.join(allowed)}")


def fit_glove(
    measurement: Measurement,
    *,
    params: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    base: Parameters = GEL_GLOVE,
    starts: int = 8,
    candidates: int = 4096,
    bootstrap: int = 0,
    bootstrap_method: str = "studentized",
    rng: np.random.Generator | int | None = 1,
    predict: bool = True,
    alpha: float = ALPHA,
    loss: str = "linear",
    outlier_threshold: float = OUTLIER_THRESHOLD,
    on_progress: Any = None,
) -> GloveFit:
    """Fit glove parameters to a measured relative transmissibility, test the fit, predict the glove on the wheel.

    Parameters
    ----------
    measurement : Measurement
    params : sequence of str, optional
        The parameters fitted (default the nine glove variables of Sec. 5.2).
    bounds : mapping of str to (float, float), optional
        Bounds of fitted parameters (SI units), overriding :func:`fit_space`'s.
    base : Parameters
        Every other parameter (default the gel glove of Table 4.1).
    starts : int
        Best screened candidates refined by least squares.
    candidates : int
        Sobol candidates screened (rounded up to a power of two).
    bootstrap : int
        Residual-bootstrap refits (0: intervals from the Jacobian).
    bootstrap_method : {"studentized", "percentile"}
        How the bootstrap's intervals are formed (see the module's notes).
    rng : numpy.random.Generator or int
        Seeds the Sobol sample, the bootstrap and the covariance draws.
    predict : bool, default True
        Also the performance, screening and curves with their intervals.
    alpha : float
        The level of the adequacy test (:func:`~avglove.studies.fit_diagnostics.goodness_of_fit`).
    loss : {"linear", "soft_l1", "huber"}
        :func:`scipy.optimize.least_squares`' loss: a robust one gives less weight to outlying values.
    outlier_threshold : float
        Values whose standardized residual exceeds this are named outliers (and refitted without).
    on_progress : callable, optional
        ``on_progress(done, total, stage)`` after each start, profile and bootstrap refit.

    Returns
    -------
    GloveFit

    Raises
    ------
    AvgloveError
        For fewer measured values than fitted parameters, or bad settings.

    Examples
    --------
    Data made by the model are fitted back:

    >>> import numpy as np
    >>> from avglove.metrics.weighting import band_centre_hz
    >>> true = GEL_GLOVE.replace(k_6=3e5, c_6=60.0, k_7=5e5)
    >>> data = synthetic_measurement(true, band_centre_hz(np.arange(14, 32)), noise=0.0)
    >>> fit = fit_glove(data, params=["k_6", "c_6", "k_7"], starts=2, predict=False)
    >>> [round(float(v / t), 6) for v, t in zip(fit.values, [3e5, 60.0, 5e5])]
    [1.0, 1.0, 1.0]
    """
    rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    space = _checked_space(
        measurement,
        params,
        bounds,
        base,
        starts=starts,
        candidates=candidates,
        bootstrap=bootstrap,
        alpha=alpha,
        outlier_threshold=outlier_threshold,
        loss=loss,
        bootstrap_method=bootstrap_method,
    )
    model = _Model(measurement, space, base)
    problem = _Problem(model, measurement.log10_values(), measurement.log10_sigma(), space, loss)
    progress = _Stages(on_progress, starts + len(space.names) * len(PROFILE_FRACTIONS) + bootstrap)
    best, m = _screen(problem, starts, candidates, rng, progress)
    problem, best = _robust(problem, best, measurement.weighted)
    state = _assess(problem, measurement, best, alpha, outlier_threshold, progress, starts)
    samples_u, ci_bootstrap = _bootstrap(problem, state, bootstrap, bootstrap_method, rng, progress)
    settings = _settings(measurement, space, starts, m, bootstrap, bootstrap_method, state, loss)
    performance, screening, curves = _prediction(
        predict, rng, best.x, state, base, measurement, samples_u, settings
    )
    without = _without_outliers(problem, measurement, state, alpha, outlier_threshold, base, predict, rng)
    return GloveFit(
        names=space.names,
        values=state.spread.theta,
        stderr=state.spread.stderr,
        ci95=ci_bootstrap if ci_bootstrap is not None else state.ci_jacobian,
        ci95_jacobian=state.ci_jacobian,
        identifiable=state.identifiable,
        reasons=state.reasons,
        correlation=state.spread.correlation,
        measurement=measurement,
        fitted=10.0**state.fitted_log,
        residual_rms_log10=state.rms,
        n_starts=int(starts),
        bootstrap=int(bootstrap),
        performance=performance,
        screening=screening,
        curves=curves,
        settings=settings,
        goodness=state.goodness,
        at_bound=state.at_bound,
        profiles=state.profiles,
        without_outliers=without,
    )


@dataclass(frozen=True)
class _Stages:
    """Progress over the starts, the profiles and the bootstrap refits: ``on_progress(done, total, stage)``."""

    on_progress: Any
    total: int

    def __call__(self, done: int, stage: str) -> None:
        if self.on_progress is not None:
            self.on_progress(done, self.total, stage)


def _steps(space: Any) -> np.ndarray:
    """The finite-difference steps of the refinement, in fitting coordinates."""
    return 1e-6 * (space.u_upper - space.u_lower)


@dataclass(frozen=True, eq=False)
class _Problem:
    """What every refit shares: the model, the data, their weights, the space and the loss."""

    model: _Model
    y: np.ndarray
    sigma: np.ndarray
    space: FitSpace
    loss: str
    f_scale: float = 1.0

    def refine(self, u0: np.ndarray, **options: Any) -> Any:
        """:func:`_refine` from ``u0`` with this problem's data, bounds, loss and ``options``."""
        options.setdefault("loss", self.loss)
        options.setdefault("f_scale", self.f_scale)
        s = self.space
        return _refine(self.model, self.y, self.sigma, u0, s.u_lower, s.u_upper, _steps(s), **options)

    def jacobian(self, u: np.ndarray) -> np.ndarray:
        """The weighted residuals' Jacobian at ``u`` (every value)."""
        s = self.space
        steps = _steps(s)
        return (
            self.model.jacobian(np.clip(u, s.u_lower + steps, s.u_upper - steps), steps) / self.sigma[:, None]
        )


def _screen(
    problem: _Problem, starts: int, candidates: int, rng: np.random.Generator, progress: _Stages
) -> tuple[Any, int]:
    """Screen a Sobol sample with the batched kernel, refine the best ``starts``; the best fit and the sample size.

    The screening and the starts use the plain loss (:func:`_robust` refines with a robust one)."""
    space = problem.space
    lo, hi = space.u_lower, space.u_upper
    p = len(space.names)
    m = int(2 ** np.ceil(np.log2(max(candidates, starts))))
    sample = lo + qmc.Sobol(p, scramble=True, seed=rng).random(m) * (hi - lo)
    cost = np.sum(((problem.model.log10_T(sample) - problem.y) / problem.sigma) ** 2, axis=1)
    best = None
    for k, i in enumerate(np.argsort(cost)[:starts]):
        result = problem.refine(sample[i], loss="linear")
        if best is None or result.cost < best.cost:
            best = result
        progress(k + 1, "starts")
    return best, m


def _robust(problem: _Problem, best: Any, weighted: bool) -> tuple[_Problem, Any]:
    """With a robust loss, the problem with its ``f_scale`` (1 for stated noise, else the plain fit's robust
    spread, 1.4826 MAD) and the best refined with that loss; unchanged with the plain loss."""
    if problem.loss == "linear":
        return problem, best
    spread = 1.4826 * float(np.median(np.abs(best.fun - np.median(best.fun))))
    problem = replace(problem, f_scale=1.0 if weighted else max(spread, RESOLUTION_LOG10))
    return problem, problem.refine(best.x)


@dataclass(frozen=True)
class _Spread:
    """The fit's linearised uncertainty: covariance, standard errors, Jacobian intervals, correlation."""

    theta: np.ndarray
    cov_u: np.ndarray
    se_u: np.ndarray
    stderr: np.ndarray
    quantile: float
    correlation: np.ndarray


def _uncertainty(weighted: bool, space: Any, u: np.ndarray, residual: np.ndarray, J: np.ndarray) -> _Spread:
    """The covariance from the Jacobian at the fit (scaled by the residual variance without std columns)."""
    dof = residual.size - len(space.names)
    scale = 1.0 if weighted else float(np.sum(residual**2) / dof)
    cov_u = np.linalg.pinv(J.T @ J) * scale
    se_u = np.sqrt(np.clip(np.diag(cov_u), 0.0, None))
    quantile = float(_quantile(weighted, dof, (1 + CONFIDENCE) / 2))
    theta = space.from_u(u)
    stderr = np.where(space.log, theta * np.log(10) * se_u, se_u)
    with np.errstate(all="ignore"):
        correlation = cov_u / np.outer(se_u, se_u)
    correlation = np.where(np.outer(se_u, se_u) > 0, correlation, 0.0)
    np.fill_diagonal(correlation, 1.0)
    return _Spread(theta, cov_u, se_u, stderr, quantile, correlation)


def _quantile(weighted: bool, dof: int, level: float) -> float:
    """The normal quantile for stated noise, Student's ``t`` of ``dof`` where the noise is estimated."""
    return float(stats.norm.ppf(level) if weighted else stats.t.ppf(level, dof))


@dataclass(frozen=True, eq=False)
class _State:
    """The fit assessed: its uncertainty, goodness, bounds, profiles and identifiability."""

    best: Any
    keep: np.ndarray
    fitted_log: np.ndarray
    rms: float
    J: np.ndarray
    h: np.ndarray
    spread: _Spread
    goodness: Goodness
    at_bound: np.ndarray
    ci_jacobian: np.ndarray
    profiles: dict[str, Any]
    identifiable: np.ndarray
    reasons: tuple[str, ...]
    space: FitSpace


def _assess(
    problem: _Problem,
    measurement: Measurement,
    best: Any,
    alpha: float,
    threshold: float,
    progress: _Stages | None,
    done: int,
    keep: np.ndarray | None = None,
) -> _State:
    """Everything the fit says of itself, on the values ``keep`` (default all)."""
    space = problem.space
    keep = np.ones(problem.y.size, dtype=bool) if keep is None else keep
    u = best.x
    fitted_log = problem.model.log10_T(u)[0]
    residual = ((fitted_log - problem.y) / problem.sigma)[keep]
    J = problem.jacobian(u)[keep]
    h = leverage(J)
    weighted = measurement.weighted
    spread = _uncertainty(weighted, space, u, residual, J)
    groups = np.repeat(np.arange(len(measurement.curves)), measurement.frequency_hz.size)[keep]
    goodness = goodness_of_fit(
        residual, h, groups, len(space.names), weighted=weighted, alpha=alpha, threshold=threshold
    )
    lo, hi = space.u_lower, space.u_upper
    at_bound = np.minimum(u - lo, hi - u) <= AT_BOUND * (hi - lo)
    ci_jacobian = _jacobian_intervals(space, u, spread, at_bound, weighted, goodness.dof)
    sensitivity = _sensitivity(problem.model, u)
    rms = float(np.sqrt(np.mean(((fitted_log - problem.y)[keep]) ** 2)))
    noise = max(float(np.median(problem.sigma)) if weighted else rms, RESOLUTION_LOG10)
    # a parameter the data cannot see, or one at a bound, is settled without its profile
    profiles = _profiles(
        problem, best, keep, goodness, weighted, progress, done, (sensitivity < noise) | at_bound
    )
    if progress is not None:  # the profiles end early where they can: count their whole budget as done
        progress(done + len(space.names) * len(PROFILE_FRACTIONS), "profiles")
    identifiable, reasons = _identifiability(
        space, u, spread, sensitivity, noise, at_bound, profiles, goodness
    )
    return _State(
        best,
        keep,
        fitted_log,
        rms,
        J,
        h,
        spread,
        goodness,
        at_bound,
        ci_jacobian,
        profiles,
        np.array(identifiable),
        tuple(reasons),
        space,
    )


def _jacobian_intervals(
    space: FitSpace, u: np.ndarray, spread: _Spread, at_bound: np.ndarray, weighted: bool, dof: int
) -> np.ndarray:
    """``u +- q se`` in fitting coordinates, cut at the bounds; one-sided (95% beyond the fit) at a bound."""
    lo, hi = space.u_lower, space.u_upper
    q, q_one = spread.quantile, _quantile(weighted, dof, CONFIDENCE)
    low = np.clip(u - q * spread.se_u, lo, hi)
    high = np.clip(u + q * spread.se_u, lo, hi)
    at_low = at_bound & (u - lo <= hi - u)
    at_high = at_bound & ~at_low
    low = np.where(at_low, lo, np.where(at_high, np.clip(u - q_one * spread.se_u, lo, hi), low))
    high = np.where(at_high, hi, np.where(at_low, np.clip(u + q_one * spread.se_u, lo, hi), high))
    return np.column_stack([space.from_u(low), space.from_u(high)])


def _profiles(
    problem: _Problem,
    best: Any,
    keep: np.ndarray,
    goodness: Goodness,
    weighted: bool,
    progress: _Stages | None,
    done: int,
    skip: np.ndarray,
) -> dict[str, Any]:
    """Each parameter not in ``skip`` fixed at :data:`PROFILE_FRACTIONS` of its bounds, the others refitted
    from the fit (:func:`~avglove.studies.fit_diagnostics.profile_rises`)."""
    space = problem.space
    count = [done]

    def least(j: int, value: float) -> float:
        u0 = best.x.copy()
        u0[j] = value
        return float(
            problem.refine(
                u0, keep=keep, fixed=j, tol=PROFILE_TOL, max_nfev=PROFILE_EVALUATIONS * u0.size
            ).cost
        )

    def refit(j: int, value: float) -> float:
        count[0] += 1
        if progress is not None:
            progress(count[0], "profiles")
        return least(j, value)

    scale = 1.0 if weighted else goodness.reduced_variance
    threshold = float(stats.chi2.ppf(CONFIDENCE, 1) if weighted else stats.f.ppf(CONFIDENCE, 1, goodness.dof))
    below, above, points = profile_rises(
        best.x,
        space.u_lower,
        space.u_upper,
        float(best.cost),
        refit,
        scale,
        PROFILE_FRACTIONS,
        threshold,
        skip,
    )
    return {
        "below": below,
        "above": above,
        "threshold": threshold,
        "points": {
            n: [(float(space.from_u(np.full(len(space.names), v))[j]), r) for v, r in pts]
            for j, (n, pts) in enumerate(zip(space.names, points))
        },
    }


def _bootstrap(
    problem: _Problem, state: _State, bootstrap: int, method: str, rng: np.random.Generator, progress: _Stages
) -> tuple[np.ndarray | None, np.ndarray | None]:
    """The residual bootstrap on leverage-corrected residuals: the fitted curve plus resampled residuals
    ``r / sqrt(1 - h)`` (centred), refitted from the fit; its parameter sets and intervals (None for 0)."""
    if not bootstrap:
        return None, None
    space = problem.space
    u = state.best.x
    keep = state.keep
    residual = ((state.fitted_log - problem.y) / problem.sigma)[keep]
    corrected = residual / np.sqrt(np.clip(1.0 - state.h, 1e-12, None))
    corrected -= corrected.mean()
    samples_u = np.empty((bootstrap, len(space.names)))
    t = np.empty_like(samples_u)
    done = progress.total - bootstrap
    for b in range(bootstrap):
        y_b = problem.y.copy()
        y_b[keep] = state.fitted_log[keep] + problem.sigma[keep] * rng.choice(
            corrected, size=keep.sum(), replace=True
        )
        fit_b = _Problem(problem.model, y_b, problem.sigma, space, problem.loss, problem.f_scale).refine(
            u, keep=keep
        )
        samples_u[b] = fit_b.x
        r_b = fit_b.fun
        J_b = problem.jacobian(fit_b.x)[keep]  # the Jacobian does not depend on the data
        se_b = _uncertainty(state.goodness.weighted, space, fit_b.x, r_b, J_b).se_u
        with np.errstate(all="ignore"):
            t[b] = np.where(se_b > 0, (fit_b.x - u) / se_b, 0.0)
        progress(done + b + 1, "bootstrap")
    lo, hi = space.u_lower, space.u_upper
    if method == "percentile":
        low, high = np.percentile(samples_u, [2.5, 97.5], axis=0)
    else:
        t_low, t_high = np.percentile(t, [2.5, 97.5], axis=0)
        se = state.spread.se_u
        low, high = u - t_high * se, u - t_low * se
    low, high = np.clip(low, lo, hi), np.clip(high, lo, hi)
    at = state.at_bound
    jac_low, jac_high = space.to_u(state.ci_jacobian[:, 0]), space.to_u(state.ci_jacobian[:, 1])
    low, high = np.where(at, jac_low, low), np.where(at, jac_high, high)
    return samples_u, np.column_stack([space.from_u(low), space.from_u(high)])


def _identifiability(
    space: Any,
    u: np.ndarray,
    spread: _Spread,
    sensitivity: np.ndarray,
    noise: float,
    at_bound: np.ndarray,
    profiles: Mapping[str, Any],
    goodness: Goodness,
) -> tuple[list[bool], list[str]]:
    """Per parameter: identified or not, and why: whether the data see it, whether it sits at a bound, and
    whether its profile rises above the threshold on both sides; correlations and errors are said beside."""
    p = len(space.names)
    correlation, theta = spread.correlation, spread.theta
    threshold = profiles["threshold"]
    identifiable, reasons = [], []
    for j in range(p):
        others = [(abs(correlation[j, k]), space.names[k]) for k in range(p) if k != j]
        r_max, partner = max(others) if others else (0.0, "")
        relative = spread.stderr[j] / abs(theta[j]) if theta[j] else np.inf
        below, above = profiles["below"][j], profiles["above"][j]
        beside = f"relative standard error {100 * relative:.3g}%, largest correlation {r_max:.2f}" + (
            f" (with {partner})" if partner else ""
        )
        if sensitivity[j] < noise:
            ok, why = (
                False,
                (
                    f"the data cannot see it: across its bounds it moves the curves by at most "
                    f"{100 * (10 ** sensitivity[j] - 1):.3g}%, below the noise ({100 * (10**noise - 1):.3g}%)"
                ),
            )
        elif at_bound[j]:
            side = "lower" if u[j] - space.u_lower[j] <= space.u_upper[j] - u[j] else "upper"
            ok, why = (
                False,
                f"at its {side} bound: the data want a value beyond the bound (the interval is one-sided)",
            )
        elif min(below, above) < threshold:
            side = "below" if below < threshold else "above"
            ok, why = (
                False,
                (
                    f"not identified: fixed anywhere {side} the fit within its bounds, the others make up for it "
                    f"(the chi-square rises by at most {min(below, above):.3g}, under the {threshold:.3g} of "
                    f"{CONFIDENCE:.0%})"
                ),
            )
        else:
            ok, why = (
                True,
                (
                    f"identified: fixed below or above the fit, the chi-square rises by {below:.3g} and {above:.3g} "
                    f"(threshold {threshold:.3g})"
                    + (
                        f"; correlated with {partner}, which the profile shows the data still pin"
                        if r_max > MAX_CORRELATION
                        else ""
                    )
                ),
            )
        if not goodness.model_adequate:
            why += " (conditional on a model that does not fit the data)"
        identifiable.append(ok)
        reasons.append(f"{why}; {beside}")
    return identifiable, reasons


def _settings(
    measurement: Measurement,
    space: Any,
    starts: int,
    m: int,
    bootstrap: int,
    method: str,
    state: _State,
    loss: str,
) -> dict[str, Any]:
    """What the fit did, in words, for ``fit.json``."""
    noise = max(
        float(np.median(measurement.log10_sigma())) if measurement.weighted else state.rms, RESOLUTION_LOG10
    )
    return {
        "model": "the 6-DOF gloved model against the 4-DOF bare hand (relative transmissibility)",
        "residual": "(log10 T_model - log10 T_measured) / sigma, sigma = std / (T ln 10)"
        + (
            " from the std columns (the covariance is not rescaled: the adequacy test says whether they hold)"
            if measurement.weighted
            else ", 1 without std columns (the covariance scaled by the residual variance)"
        ),
        "loss": loss,
        "fitted_as": {n: "log10" if lg else "value" for n, lg in zip(space.names, space.log)},
        "bounds": {n: [float(a), float(b)] for n, a, b in zip(space.names, space.lower, space.upper)},
        "fixed": "every other parameter from the base set (Table 4.1 unless --set/--config)",
        "starts": int(starts),
        "candidates": m,
        "bootstrap": int(bootstrap),
        "intervals": (
            f"{method} residual bootstrap of leverage-corrected residuals ({CONFIDENCE:.0%})"
            if bootstrap
            else f"Jacobian: u +- {state.spread.quantile:.4g} se in fitting coordinates"
        )
        + f", cut at the bounds; one-sided ({CONFIDENCE:.0%} beyond the fit) for a parameter at a bound",
        "identifiable_when": f"the data see it (the curve moves across the bounds by more than the noise, "
        f"{100 * (10**noise - 1):.3g}%), it is not at a bound, and its profile (fixed at "
        f"{', '.join(f'{100 * f:g}%' for f in PROFILE_FRACTIONS)} of its bounds, the others refitted) raises the "
        f"chi-square above {state.profiles['threshold']:.3g} on both sides of the fit",
        "at_bound_when": f"within {AT_BOUND:g} of its range (fitting coordinates) of a bound",
    }


def _varies_hand(space: FitSpace) -> bool:
    """Whether the fit varies a parameter of the bare hand (the ungloved model)."""
    return bool(set(space.names) & UNGLOVED.symbols)


def _amplitudes(
    space: FitSpace, base: Parameters, U: np.ndarray, f_hz: np.ndarray, bare: dict[str, np.ndarray] | None
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """``|x|`` at the palm and fingers with the glove and, from ``bare`` or solved here, without it: the
    designs ``U`` (fitting coordinates) at ``f_hz``, by the batched kernel.

    The bare hand is solved per design where the fit varies it, once for all where it does not."""
    from ..metrics.designs import _design_values, site_responses

    values, n = _design_values(space.from_u(np.atleast_2d(U)), space.names, base, {})
    gloved = {s: np.abs(x) for s, x in site_responses(values, n, f_hz, GLOVED).items()}
    if bare is None:
        hand = _varies_hand(space)
        solved = site_responses(values if hand else base.as_dict(), n if hand else 1, f_hz, UNGLOVED)
        bare = {s: np.abs(x) for s, x in solved.items()}
    return gloved, bare


def _solved(space: FitSpace, base: Parameters, U: np.ndarray, f_hz: np.ndarray) -> Any:
    """The transmissibility of the designs ``U`` (fitting coordinates) at ``f_hz``, by the batched kernel
    (:func:`_amplitudes`); a non-finite value (a singular system) is refused as in the fit."""
    from ..metrics.transmissibility import SiteTransmissibility, TransmissibilityResult

    gloved, bare = _amplitudes(space, base, U, f_hz, None)
    sites = {s: SiteTransmissibility.from_pair(bare[s], gloved[s]) for s in ("palm", "finger")}
    if not all(np.all(np.isfinite(site.relative)) for site in sites.values()):
        raise AvgloveError(_SINGULAR)
    return TransmissibilityResult(frequency_hz=np.asarray(f_hz, dtype=float), **sites)


def _predict(
    space: FitSpace, base: Parameters, u: np.ndarray, samples_u: np.ndarray, measured_hz: np.ndarray
) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    from ..metrics.screening import screening_estimate
    from ..metrics.weighting import RANGES, band_centre_hz, band_numbers

    curve_hz = np.geomspace(*CURVE_HZ, 200)
    f = np.concatenate([band_centre_hz(np.arange(RANGES_SPAN[0], RANGES_SPAN[1] + 1)), curve_hz])
    best, spread = _solved(space, base, u[None], f), _solved(space, base, samples_u, f)
    performance = {}
    for name in RANGES:
        w, s = best.weighted(name), spread.weighted(name)
        performance[name] = {
            "T_pw": float(np.ravel(w.T_pw)[0]),
            "T_fw": float(np.ravel(w.T_fw)[0]),
            "T_pw_ci95": np.percentile(s.T_pw, [2.5, 97.5]).tolist(),
            "T_fw_ci95": np.percentile(s.T_fw, [2.5, 97.5]).tolist(),
            **_extrapolation(band_centre_hz(band_numbers(name)), measured_hz),
        }
    screen, screen_s = screening_estimate(None, response=best), screening_estimate(None, response=spread)
    screening = {}
    for criterion, sampled in ((screen.weighted, screen_s.weighted), (screen.band_mean, screen_s.band_mean)):
        medium, high = float(np.ravel(criterion.medium)[0]), float(np.ravel(criterion.high)[0])
        passes = (np.asarray(sampled.medium) <= criterion.medium_max) & (
            np.asarray(sampled.high) <= criterion.high_max
        )
        screening[criterion.convention] = {
            **_extrapolation(
                band_centre_hz(np.concatenate([band_numbers(r) for r in ("medium", "high")])), measured_hz
            ),
            "label": criterion.label,
            "medium": medium,
            "high": high,
            "medium_ci95": np.percentile(sampled.medium, [2.5, 97.5]).tolist(),
            "high_ci95": np.percentile(sampled.high, [2.5, 97.5]).tolist(),
            "medium_max": criterion.medium_max,
            "high_max": criterion.high_max,
            "passed": bool(criterion.passed),
            "pass_probability": float(np.mean(passes)),
        }
    curve_best, curve_spread = best.at(curve_hz), spread.at(curve_hz)
    curves = {"frequency_hz": curve_hz}
    for site in ("palm", "finger"):
        curves[site] = np.ravel(curve_best.site(site).relative)
        curves[f"{site}_ci95"] = np.percentile(curve_spread.site(site).relative, [2.5, 97.5], axis=0)
    return performance, screening, curves


def _prediction(
    predict: bool,
    rng: np.random.Generator,
    u: np.ndarray,
    state: Any,
    base: Parameters,
    measurement: Measurement,
    samples_u: np.ndarray | None,
    settings: dict[str, Any],
) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    """The prediction with intervals from the bootstrap's parameter sets or, without them, the covariance's;
    ``settings`` says which (nothing without ``predict``)."""
    if not predict:
        return {}, {}, {}
    space = state.space
    if samples_u is None:
        samples_u = _covariance_draws(rng, u, state.spread.cov_u, space)
        settings["prediction_intervals"] = (
            f"{COVARIANCE_DRAWS:,} parameter sets drawn from the fit's covariance (clipped to the bounds)"
        )
    else:
        settings["prediction_intervals"] = f"the {len(samples_u)} bootstrap parameter sets"
    return _predict(space, base, u, samples_u, measurement.frequency_hz)


def _covariance_draws(
    rng: np.random.Generator, u: np.ndarray, cov: np.ndarray, space: FitSpace
) -> np.ndarray:
    """:data:`COVARIANCE_DRAWS` parameter sets from the fit's normal approximation, clipped to the bounds."""
    draws = rng.multivariate_normal(u, cov, size=COVARIANCE_DRAWS, method="svd", check_valid="ignore")
    return np.clip(draws, space.u_lower, space.u_upper)


def _extrapolation(centres_hz: np.ndarray, measured_hz: np.ndarray) -> dict[str, Any]:
    """Whether band centres lie outside the measured frequencies, and which."""
    low, high = float(measured_hz.min()), float(measured_hz.max())
    outside = [float(f) for f in centres_hz if not low * (1 - 1e-9) <= f <= high * (1 + 1e-9)]
    return {
        "extrapolated": bool(outside),
        "bands_outside_hz": outside,
        "measured_hz": [low, high],
    }


def _value_labels(measurement: Measurement) -> list[tuple[str, float]]:
    """``(site, frequency)`` of each measured value, curves after one another."""
    return [(_SITES[c], float(f)) for c in measurement.curves for f in measurement.frequency_hz]


def _without_outliers(
    problem: _Problem,
    measurement: Measurement,
    state: _State,
    alpha: float,
    threshold: float,
    base: Parameters,
    predict: bool,
    rng: np.random.Generator,
) -> dict[str, Any] | None:
    """The fit refitted without the values named outliers (None where none is): its parameters, adequacy
    and prediction."""
    outliers = state.goodness.outliers
    if not outliers.size:
        return None
    labels = _value_labels(measurement)
    keep = np.ones(problem.y.size, dtype=bool)
    keep[outliers] = False
    excluded = [{"site": labels[i][0], "frequency_hz": labels[i][1]} for i in outliers]
    space = problem.space
    if keep.sum() <= len(space.names):
        return {"excluded": excluded, "note": "too few values are left to refit"}
    best = problem.refine(state.best.x, keep=keep)
    again = _assess(problem, measurement, best, alpha, threshold, None, 0, keep=keep)
    out: dict[str, Any] = {
        "excluded": excluded,
        "parameters": {
            n: {
                "value": float(v),
                "ci95_jacobian": [float(a), float(b)],
                "identifiable": bool(i),
                "at_bound": bool(at),
            }
            for n, v, (a, b), i, at in zip(
                space.names, again.spread.theta, again.ci_jacobian, again.identifiable, again.at_bound
            )
        },
        "goodness_of_fit": again.goodness.to_dict(),
        "residual_rms_log10": again.rms,
    }
    if predict:
        draws = _covariance_draws(rng, best.x, again.spread.cov_u, space)
        performance, screening, _ = _predict(space, base, best.x, draws, measurement.frequency_hz)
        out["performance"], out["screening"] = performance, screening
    return out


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
    from ..metrics.transmissibility import transmissibility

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
