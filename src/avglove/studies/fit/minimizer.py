"""The fit itself: screening, refinement, assessment, outliers and prediction in one call."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ...core.parameters import GEL_GLOVE, Parameters
from .measurement import Measurement, _value_labels
from .prediction import _covariance_draws, _predict, _prediction
from .problem import _Model, _Problem
from .result import GloveFit
from .space import _checked_space
from .uncertainty import _assess, _settings, _solve, _State

__all__ = ["ALPHA", "OUTLIER_THRESHOLD", "EXAMPLE_GLOVE", "fit_glove"]


ALPHA = 0.01
"""The level of the adequacy test: the model explains the data when its p-value is at least this."""


OUTLIER_THRESHOLD = 3.5
"""A value whose standardized residual exceeds this in magnitude is named an outlier."""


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
    hand: Any = None,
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
    starts, candidates : int
        Best screened candidates refined by least squares; Sobol candidates screened (rounded up to a power of 2).
    bootstrap, bootstrap_method : int, {"studentized", "percentile"}
        Residual-bootstrap refits (0: intervals from the Jacobian), and how their intervals are formed.
    rng : numpy.random.Generator or int
        Seeds the Sobol sample, the bootstrap and the covariance draws.
    predict : bool, default True
        Also the performance, screening and curves with their intervals.
    alpha, loss : float, {"linear", "soft_l1", "huber"}
        The level of the adequacy test (:func:`~avglove.studies.fit.diagnostics.goodness_of_fit`), and
        :func:`scipy.optimize.least_squares`' loss (a robust one gives outlying values less weight).
    outlier_threshold : float
        Values whose standardized residual exceeds this are named outliers (and refitted without).
    on_progress : callable, optional
        ``on_progress(done, total, stage)`` after each start, profile and bootstrap refit.
    hand : Hand, optional
        The hand the glove was measured on and is predicted on (default the thesis's).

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
    >>> from avglove.studies.fit import synthetic_measurement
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
        hand=hand,
    )
    solved = _solve(
        _Model(measurement, space, base),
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
    problem, state = solved.problem, solved.state
    settings = _settings(
        measurement, space, starts, solved.candidates, bootstrap, bootstrap_method, state, loss
    )
    performance, screening, curves = _prediction(
        predict, rng, state.best.x, state, base, measurement, solved.samples_u, settings
    )
    without = _without_outliers(problem, measurement, state, alpha, outlier_threshold, base, predict, rng)
    return GloveFit(
        **solved.fields(),
        measurement=measurement,
        fitted=10.0**state.fitted_log,
        n_starts=int(starts),
        bootstrap=int(bootstrap),
        performance=performance,
        screening=screening,
        curves=curves,
        settings=settings,
        profiles=state.profiles,
        without_outliers=without,
    )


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
