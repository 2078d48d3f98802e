"""The result of a glove fit: parameters, intervals, identifiability, goodness of fit and prediction."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...core.parameters import GEL_GLOVE, Parameters
from ...results import TabularResult
from .diagnostics import Goodness
from .measurement import Measurement, _value_labels

__all__ = ["GloveFit", "fitted_parameters"]


def fitted_parameters(fit: Any) -> dict[str, dict[str, Any]]:
    """Each fitted parameter of a fit (a glove's or a hand's) as JSON: value, stderr, intervals, identifiability.

    Parameters
    ----------
    fit : GloveFit or HandFit
        Any fit with ``names``, ``values``, ``stderr``, ``ci95``, ``ci95_jacobian``, ``identifiable``,
        ``reasons`` and ``at_bound``.

    Returns
    -------
    dict
        ``{name: {"value", "stderr", "ci95", "ci95_jacobian", "identifiable", "reason", "at_bound"}}``.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> fit = SimpleNamespace(names=("k",), values=[1.0], stderr=[0.1], ci95=[(0.8, 1.2)], ci95_jacobian=[(0.8, 1.2)],
    ...                       identifiable=[True], reasons=("seen",), at_bound=[False])
    >>> fitted_parameters(fit)["k"]["ci95"]
    [0.8, 1.2]
    """
    return {
        n: {
            "value": float(v),
            "stderr": float(s),
            "ci95": [float(a), float(b)],
            "ci95_jacobian": [float(c), float(d)],
            "identifiable": bool(i),
            "reason": r,
            "at_bound": bool(at),
        }
        for n, v, s, (a, b), (c, d), i, r, at in zip(
            fit.names,
            fit.values,
            fit.stderr,
            fit.ci95,
            fit.ci95_jacobian,
            fit.identifiable,
            fit.reasons,
            fit.at_bound,
        )
    }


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
        Whether the model explains the data (:func:`~avglove.studies.fit.diagnostics.goodness_of_fit`):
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
    >>> from avglove import GEL_GLOVE
    >>> from avglove.metrics.weighting import band_centre_hz
    >>> from avglove.studies.fit import fit_glove, synthetic_measurement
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

    def plot(self, title: str = "") -> Any:
        """Each measured curve and the fitted one, and the residuals (%) (:func:`~avglove.plotting.plot_fit`).

        Parameters
        ----------
        title : str, optional
            The figure's title (a default is given).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...plotting import plot_fit

        return plot_fit(self, title)

    def plot_prediction(self, title: str = "") -> Any:
        """The fitted glove on the steering wheel, with its 95% band (:func:`~avglove.plotting.plot_prediction`;
        a fit made with ``predict=True``).

        Parameters
        ----------
        title : str, optional
            The figure's title (a default is given).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...plotting import plot_prediction

        return plot_prediction(self, title)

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
                name: {
                    **entry,
                    "profile_rise_below": None if np.isnan(below) else float(below),
                    "profile_rise_above": None if np.isnan(above) else float(above),
                }
                for (name, entry), below, above in zip(
                    fitted_parameters(self).items(), self.profiles["below"], self.profiles["above"]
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
