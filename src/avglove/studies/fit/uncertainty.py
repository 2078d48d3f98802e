"""What the data say of each parameter: standard errors and 95% intervals from the Jacobian, profiles,
the residual bootstrap, and identifiability in words."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

from .diagnostics import Goodness, goodness_of_fit, leverage, profile_rises
from .measurement import Measurement
from .problem import RESOLUTION_LOG10, _Curves, _Problem, _robust, _screen, _sensitivity, _Stages
from .space import FitSpace

__all__ = [
    "CONFIDENCE",
    "MAX_CORRELATION",
    "AT_BOUND",
    "PROFILE_FRACTIONS",
    "PROFILE_TOL",
    "PROFILE_EVALUATIONS",
]


MAX_CORRELATION = 0.95
"""A correlation above this is reported; alone it does not make a parameter unidentified."""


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


def _percentiles(samples: np.ndarray) -> np.ndarray:
    return np.percentile(samples, [2.5, 97.5], axis=0).T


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
    from the fit (:func:`~avglove.studies.fit.diagnostics.profile_rises`)."""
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


@dataclass(frozen=True, eq=False)
class _Solved:
    """One fit carried through: the problem (with its robust scale), the assessed state, the Sobol sample's
    size and the bootstrap's parameter sets and intervals (None without it)."""

    problem: _Problem
    state: _State
    candidates: int
    samples_u: np.ndarray | None
    ci_bootstrap: np.ndarray | None

    def fields(self) -> dict[str, Any]:
        """What every fit result reports of it: the parameters, their spread, identifiability and goodness."""
        state = self.state
        return {
            "names": state.space.names,
            "values": state.spread.theta,
            "stderr": state.spread.stderr,
            "ci95": self.ci_bootstrap if self.ci_bootstrap is not None else state.ci_jacobian,
            "ci95_jacobian": state.ci_jacobian,
            "identifiable": state.identifiable,
            "reasons": state.reasons,
            "correlation": state.spread.correlation,
            "residual_rms_log10": state.rms,
            "goodness": state.goodness,
            "at_bound": state.at_bound,
        }


def _solve(
    model: _Curves,
    measurement: Any,
    space: FitSpace,
    *,
    loss: str,
    starts: int,
    candidates: int,
    bootstrap: int,
    bootstrap_method: str,
    rng: np.random.Generator,
    alpha: float,
    outlier_threshold: float,
    on_progress: Any,
) -> _Solved:
    """Screen, refine (with the robust loss where chosen), assess and bootstrap: the fit every study of this
    package makes of its model's curves (a glove's transmissibility, a hand's impedance)."""
    problem = _Problem(model, measurement.log10_values(), measurement.log10_sigma(), space, loss)
    progress = _Stages(on_progress, starts + len(space.names) * len(PROFILE_FRACTIONS) + bootstrap)
    best, m = _screen(problem, starts, candidates, rng, progress)
    problem, best = _robust(problem, best, measurement.weighted)
    state = _assess(problem, measurement, best, alpha, outlier_threshold, progress, starts)
    samples_u, ci_bootstrap = _bootstrap(problem, state, bootstrap, bootstrap_method, rng, progress)
    return _Solved(problem, state, m, samples_u, ci_bootstrap)
