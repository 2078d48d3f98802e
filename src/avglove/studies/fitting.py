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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats
from scipy.optimize import least_squares
from scipy.stats import qmc

from ..core.handarm import GLOVED, UNGLOVED
from ..core.parameters import GEL_GLOVE, Parameters, parameter_kind
from ..errors import AvgloveError
from ..results import TabularResult
from .optimization import DesignSpace

__all__ = [
    "FIT_COLUMNS",
    "Measurement",
    "FitSpace",
    "fit_space",
    "GloveFit",
    "fit_glove",
    "synthetic_measurement",
    "HAND_BOUND_FACTOR",
    "MAX_FREQUENCY_HZ",
]

FIT_COLUMNS = ("frequency_hz", "T_p", "T_f", "T_p_std", "T_f_std")
"""The columns of a measured-transmissibility CSV; ``frequency_hz`` and ``T_p`` are required."""

MAX_FREQUENCY_HZ = 20000.0
"""The highest measured frequency accepted (Hz): the top of one-third-octave band 43."""

HAND_BOUND_FACTOR = 3.0
"""A fitted parameter outside the nine glove variables, named without ``bounds``, spans its value / 3 to x 3."""

MAX_RELATIVE_STDERR = 1.0
MAX_CORRELATION = 0.95
RESOLUTION_LOG10 = float(np.log10(1.001))
"""The finest change of a curve a measurement resolves (0.1%), the floor of the noise in the sensitivity test."""

CURVE_HZ = (1.0, 1250.0)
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
        """Read ``frequency_hz, T_p[, T_f][, T_p_std][, T_f_std]`` (:data:`FIT_COLUMNS`)."""
        from ..io import read_csv_columns

        data = read_csv_columns(path, FIT_COLUMNS, required=FIT_COLUMNS[:2], option=option)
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
        self.hand = bool(set(space.names) & UNGLOVED.symbols)
        if not self.hand:
            bare = harmonic_response(UNGLOVED.assemble(base.as_dict()), self.f)
            self.bare = {s: np.abs(bare.dof(s)) for s in self.sites}

    def log10_T(self, U: np.ndarray) -> np.ndarray:
        """``(N, F x curves)`` for ``(N, p)`` parameter vectors in fitting coordinates."""
        from ..metrics.designs import _design_values, site_responses

        U = np.atleast_2d(U)
        values, n = _design_values(self.space.from_u(U), self.space.names, self.base, {})
        gloved = site_responses(values, n, self.f, GLOVED)
        if self.hand:
            bare = {s: np.abs(x) for s, x in site_responses(values, n, self.f, UNGLOVED).items()}
        else:
            bare = self.bare
        with np.errstate(all="ignore"):
            out = np.concatenate([np.log10(np.abs(gloved[s]) / bare[s]) for s in self.sites], axis=-1)
        if not np.all(np.isfinite(out)):
            raise AvgloveError(
                "the model gave a non-finite transmissibility inside the bounds (a singular system)"
            )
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
        95% intervals: the bootstrap's percentiles with ``bootstrap > 0``, else the Jacobian's.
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
                }
                for n, v, s, (a, b), (c, d), i, r in zip(
                    self.names,
                    self.values,
                    self.stderr,
                    self.ci95,
                    self.ci95_jacobian,
                    self.identifiable,
                    self.reasons,
                )
            },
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
) -> Any:
    def fun(u: np.ndarray) -> np.ndarray:
        return (model.log10_T(u)[0] - y) / sigma

    def jac(u: np.ndarray) -> np.ndarray:
        # keep the differences inside the bounds
        return model.jacobian(np.clip(u, lo + steps, hi - steps), steps) / sigma[:, None]

    return least_squares(
        fun,
        np.clip(u0, lo, hi),
        jac=jac,
        bounds=(lo, hi),
        method="trf",
        x_scale=hi - lo,
        ftol=1e-15,
        xtol=1e-15,
        gtol=1e-15,
        max_nfev=100 * u0.size,
    )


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


def fit_glove(
    measurement: Measurement,
    *,
    params: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    base: Parameters = GEL_GLOVE,
    starts: int = 8,
    candidates: int = 4096,
    bootstrap: int = 0,
    rng: np.random.Generator | int | None = 1,
    predict: bool = True,
    on_progress: Any = None,
) -> GloveFit:
    """Fit glove parameters to a measured relative transmissibility; predict the glove on the wheel.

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
    rng : numpy.random.Generator or int
        Seeds the Sobol sample, the bootstrap and the covariance draws.
    predict : bool, default True
        Also the performance, screening and curves with their intervals.
    on_progress : callable, optional
        ``on_progress(done, total, stage)`` after each start and bootstrap refit.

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
    for name, value, least in (
        ("starts", starts, 1),
        ("candidates", candidates, 1),
        ("bootstrap", bootstrap, 0),
    ):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
            raise AvgloveError(f"{name} = {value!r} is not allowed: a whole number >= {least}")
    space = fit_space(params, bounds, base)
    p = len(space.names)
    n = measurement.n_values
    if n <= p:
        raise AvgloveError(
            f"{measurement.source}: {n} measured values for {p} fitted parameters: need more values "
            f"than parameters (fit fewer with params, or measure more)"
        )
    model = _Model(measurement, space, base)
    y = measurement.log10_values()
    sigma = measurement.log10_sigma()
    progress = _Stages(on_progress, starts + bootstrap)
    best, m = _screen(model, y, sigma, space, starts, candidates, rng, progress)
    u = best.x
    fitted_log = model.log10_T(u)[0]
    spread = _uncertainty(measurement, space, best)
    samples_u = _bootstrap(model, y, sigma, space, best, fitted_log, bootstrap, rng, progress)
    ci95 = _percentiles(space.from_u(samples_u)) if samples_u is not None else spread.ci_jacobian
    rms = float(np.sqrt(np.mean((fitted_log - y) ** 2)))
    noise = max(float(np.median(sigma)) if measurement.weighted else rms, RESOLUTION_LOG10)
    identifiable, reasons = _identifiability(space, spread, _sensitivity(model, u), noise)
    settings = _settings(measurement, space, starts, m, bootstrap, spread.quantile, noise)
    performance: dict[str, Any] = {}
    screening: dict[str, Any] = {}
    curves: dict[str, Any] = {}
    if predict:
        if samples_u is None:
            draws = rng.multivariate_normal(u, spread.cov_u, size=1000, method="svd", check_valid="ignore")
            samples_u = np.clip(draws, space.u_lower, space.u_upper)
            settings["prediction_intervals"] = (
                "1,000 parameter sets drawn from the fit's covariance (clipped to the bounds)"
            )
        else:
            settings["prediction_intervals"] = f"the {bootstrap} bootstrap parameter sets"
        performance, screening, curves = _predict(space, base, u, samples_u)
    return GloveFit(
        names=space.names,
        values=spread.theta,
        stderr=spread.stderr,
        ci95=ci95,
        ci95_jacobian=spread.ci_jacobian,
        identifiable=np.array(identifiable),
        reasons=tuple(reasons),
        correlation=spread.correlation,
        measurement=measurement,
        fitted=10.0**fitted_log,
        residual_rms_log10=rms,
        n_starts=int(starts),
        bootstrap=int(bootstrap),
        performance=performance,
        screening=screening,
        curves=curves,
        settings=settings,
    )


@dataclass(frozen=True)
class _Stages:
    """Progress over the starts and the bootstrap refits: ``on_progress(done, total, stage)``."""

    on_progress: Any
    total: int

    def __call__(self, done: int, stage: str) -> None:
        if self.on_progress is not None:
            self.on_progress(done, self.total, stage)


def _steps(space: Any) -> np.ndarray:
    """The finite-difference steps of the refinement, in fitting coordinates."""
    return 1e-6 * (space.u_upper - space.u_lower)


def _screen(
    model: _Model,
    y: np.ndarray,
    sigma: np.ndarray,
    space: Any,
    starts: int,
    candidates: int,
    rng: np.random.Generator,
    progress: _Stages,
) -> tuple[Any, int]:
    """Screen a Sobol sample with the batched kernel, refine the best ``starts``; the best fit and the sample size."""
    lo, hi = space.u_lower, space.u_upper
    p = len(space.names)
    m = int(2 ** np.ceil(np.log2(max(candidates, starts))))
    sample = lo + qmc.Sobol(p, scramble=True, seed=rng).random(m) * (hi - lo)
    cost = np.sum(((model.log10_T(sample) - y) / sigma) ** 2, axis=1)
    best = None
    for k, i in enumerate(np.argsort(cost)[:starts]):
        result = _refine(model, y, sigma, sample[i], lo, hi, _steps(space))
        if best is None or result.cost < best.cost:
            best = result
        progress(k + 1, "starts")
    return best, m


@dataclass(frozen=True)
class _Spread:
    """The fit's linearised uncertainty: covariance, standard errors, Jacobian intervals, correlation."""

    theta: np.ndarray
    cov_u: np.ndarray
    se_u: np.ndarray
    stderr: np.ndarray
    quantile: float
    ci_jacobian: np.ndarray
    correlation: np.ndarray


def _uncertainty(measurement: Measurement, space: Any, best: Any) -> _Spread:
    """The covariance from least squares' own Jacobian at the fit (scaled by the residual variance without std)."""
    u, residual, J = best.x, best.fun, best.jac
    lo, hi = space.u_lower, space.u_upper
    dof = measurement.n_values - len(space.names)
    scale = 1.0 if measurement.weighted else float(np.sum(residual**2) / dof)
    cov_u = np.linalg.pinv(J.T @ J) * scale
    se_u = np.sqrt(np.clip(np.diag(cov_u), 0.0, None))
    quantile = float(stats.norm.ppf(0.975) if measurement.weighted else stats.t.ppf(0.975, dof))
    theta = space.from_u(u)
    stderr = np.where(space.log, theta * np.log(10) * se_u, se_u)
    # a parameter cannot leave its bounds: the intervals are cut there
    ci_jacobian = np.column_stack(
        [
            space.from_u(np.clip(u - quantile * se_u, lo, hi)),
            space.from_u(np.clip(u + quantile * se_u, lo, hi)),
        ]
    )
    with np.errstate(all="ignore"):
        correlation = cov_u / np.outer(se_u, se_u)
    correlation = np.where(np.outer(se_u, se_u) > 0, correlation, 0.0)
    np.fill_diagonal(correlation, 1.0)
    return _Spread(theta, cov_u, se_u, stderr, quantile, ci_jacobian, correlation)


def _bootstrap(
    model: _Model,
    y: np.ndarray,
    sigma: np.ndarray,
    space: Any,
    best: Any,
    fitted_log: np.ndarray,
    bootstrap: int,
    rng: np.random.Generator,
    progress: _Stages,
) -> np.ndarray | None:
    """The residual bootstrap: the fitted curve plus resampled residuals, refitted from the fit (None for 0)."""
    if not bootstrap:
        return None
    centred = best.fun - best.fun.mean()
    samples_u = np.empty((bootstrap, len(space.names)))
    starts = progress.total - bootstrap
    for b in range(bootstrap):
        y_b = fitted_log + sigma * rng.choice(centred, size=y.size, replace=True)
        samples_u[b] = _refine(model, y_b, sigma, best.x, space.u_lower, space.u_upper, _steps(space)).x
        progress(starts + b + 1, "bootstrap")
    return samples_u


def _identifiability(
    space: Any, spread: _Spread, sensitivity: np.ndarray, noise: float
) -> tuple[list[bool], list[str]]:
    """Per parameter: identified or not, and why (visibility, relative standard error, correlation)."""
    p = len(space.names)
    correlation, theta = spread.correlation, spread.theta
    identifiable, reasons = [], []
    for j in range(p):
        others = [(abs(correlation[j, k]), space.names[k]) for k in range(p) if k != j]
        r_max, partner = max(others) if others else (0.0, "")
        relative = spread.stderr[j] / abs(theta[j]) if theta[j] else np.inf
        if sensitivity[j] < noise:
            identifiable.append(False)
            reasons.append(
                f"the data cannot see it: across its bounds it moves the curves by at most "
                f"{100 * (10 ** sensitivity[j] - 1):.3g}%, below the noise ({100 * (10**noise - 1):.3g}%)"
            )
        elif relative > MAX_RELATIVE_STDERR:
            identifiable.append(False)
            reasons.append(
                f"its relative standard error is {100 * relative:.3g}% (above {MAX_RELATIVE_STDERR:.0%})"
            )
        elif r_max > MAX_CORRELATION:
            identifiable.append(False)
            reasons.append(
                f"it is correlated with {partner} (r = {correlation[j, space.names.index(partner)]:+.3f}): "
                "the data fix a combination of the two, not each"
            )
        else:
            identifiable.append(True)
            reasons.append(
                f"identified: relative standard error {100 * relative:.3g}%, largest correlation "
                f"{r_max:.2f}" + (f" (with {partner})" if partner else "")
            )
    return identifiable, reasons


def _settings(
    measurement: Measurement, space: Any, starts: int, m: int, bootstrap: int, quantile: float, noise: float
) -> dict[str, Any]:
    """What the fit did, in words, for ``fit.json``."""
    return {
        "model": "the 6-DOF gloved model against the 4-DOF bare hand (relative transmissibility)",
        "residual": "(log10 T_model - log10 T_measured) / sigma, sigma = std / (T ln 10)"
        + (
            " from the std columns"
            if measurement.weighted
            else ", 1 without std columns (the covariance scaled by the residual variance)"
        ),
        "fitted_as": {n: "log10" if lg else "value" for n, lg in zip(space.names, space.log)},
        "bounds": {n: [float(a), float(b)] for n, a, b in zip(space.names, space.lower, space.upper)},
        "fixed": "every other parameter from the base set (Table 4.1 unless --set/--config)",
        "starts": int(starts),
        "candidates": m,
        "bootstrap": int(bootstrap),
        "intervals": (
            "bootstrap percentiles (2.5, 97.5)"
            if bootstrap
            else f"Jacobian: u +- {quantile:.4g} se in fitting coordinates"
        )
        + ", cut at the bounds",
        "identifiable_when": f"relative standard error <= {MAX_RELATIVE_STDERR:.0%}, every |correlation| <= "
        f"{MAX_CORRELATION:g}, and the curve moves across the bounds by more than the noise "
        f"({100 * (10**noise - 1):.3g}%)",
    }


def _predict(
    space: FitSpace, base: Parameters, u: np.ndarray, samples_u: np.ndarray
) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    from ..metrics.screening import screening_estimate
    from ..metrics.transmissibility import transmissibility, weighted_transmissibility
    from ..metrics.weighting import RANGES

    def values(U: np.ndarray) -> dict[str, Any]:
        out = base.as_dict()
        out.update({n: space.from_u(U)[:, j] for j, n in enumerate(space.names)})
        return out

    best, spread = values(u[None]), values(samples_u)
    performance = {}
    for name in RANGES:
        w, s = weighted_transmissibility(best, name), weighted_transmissibility(spread, name)
        performance[name] = {
            "T_pw": float(np.ravel(w.T_pw)[0]),
            "T_fw": float(np.ravel(w.T_fw)[0]),
            "T_pw_ci95": np.percentile(s.T_pw, [2.5, 97.5]).tolist(),
            "T_fw_ci95": np.percentile(s.T_fw, [2.5, 97.5]).tolist(),
        }
    screen, screen_s = screening_estimate(best), screening_estimate(spread)
    screening = {}
    for criterion, sampled in ((screen.weighted, screen_s.weighted), (screen.band_mean, screen_s.band_mean)):
        medium, high = float(np.ravel(criterion.medium)[0]), float(np.ravel(criterion.high)[0])
        passes = (np.asarray(sampled.medium) <= criterion.medium_max) & (
            np.asarray(sampled.high) <= criterion.high_max
        )
        screening[criterion.convention] = {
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
    f = np.geomspace(*CURVE_HZ, 200)
    curve_best, curve_spread = transmissibility(best, f), transmissibility(spread, f)
    curves = {"frequency_hz": f}
    for site in ("palm", "finger"):
        curves[site] = np.ravel(curve_best.site(site).relative)
        curves[f"{site}_ci95"] = np.percentile(curve_spread.site(site).relative, [2.5, 97.5], axis=0)
    return performance, screening, curves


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
