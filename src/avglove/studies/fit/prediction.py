"""The fitted glove on the steering wheel: T_pw, T_fw per range and the screening estimate with 95%
intervals, the relative curves over 1-1250 Hz with their band."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...core.parameters import Parameters
from ...limits import RANGES_SPAN
from .measurement import Measurement
from .problem import _solved
from .space import FitSpace

__all__ = ["CURVE_HZ", "COVARIANCE_DRAWS"]


CURVE_HZ = (1.0, 1250.0)
"""The frequency range (Hz) of the prediction's relative curves (200 points, geometric)."""


COVARIANCE_DRAWS = 1000
"""Parameter sets drawn from the fit's covariance for the prediction's intervals without a bootstrap."""


def _predict(
    space: FitSpace, base: Parameters, u: np.ndarray, samples_u: np.ndarray, measured_hz: np.ndarray
) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    from ...metrics.screening import screening_estimate
    from ...metrics.weighting import RANGES, band_centre_hz, band_numbers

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
