"""Whether a fitted model explains its data, which values stand out, and which parameters the data pin.

The checks a fit of :func:`~avglove.studies.fit.fit_glove` makes of itself:

- :func:`goodness_of_fit`: with stated standard deviations, the chi-square of
  the weighted residuals on ``n - p`` degrees of freedom and its p-value;
  without them the noise is estimated from the residuals, so their size cannot
  be tested, and the test made is whether they look like noise: the runs test
  of their signs along frequency (too few runs: a model that misses a trend)
  and the largest standardized residual (Bonferroni over the values), combined
  by Bonferroni. The model is adequate when the p-value is at least ``alpha``.
  With std columns, residuals much larger than stated but without structure
  along frequency point at a stated noise too small; with structure, at the
  model.
- :func:`standardized_residuals`: each residual over its own standard
  deviation, ``r / (s sqrt(1 - h))`` with the leverage ``h`` of the value
  (the diagonal of the hat matrix ``J (J^T J)^+ J^T``) and ``s`` 1 (stated
  noise) or the estimated one; values beyond a threshold are outliers.
- :func:`profile_rises`: each parameter fixed across its bounds and the
  others refitted; how far the chi-square rises below and above the fit. A
  parameter whose profile stays within the threshold on a side is not pinned
  by the data on that side, whatever the correlations say.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

__all__ = [
    "Goodness",
    "goodness_of_fit",
    "leverage",
    "standardized_residuals",
    "runs_test",
    "profile_rises",
]


def leverage(J: np.ndarray) -> np.ndarray:
    """The diagonal of the hat matrix ``J (J^T J)^+ J^T``: each value's leverage on its own fit.

    Parameters
    ----------
    J : ndarray, shape (n, p)
        The Jacobian of the weighted residuals.

    Returns
    -------
    ndarray, shape (n,)
        Leverages in ``[0, 1]``; they sum to the rank of ``J``.

    Examples
    --------
    A straight line through five points: the end points lean hardest on it.

    >>> import numpy as np
    >>> x = np.arange(5.0)
    >>> np.round(leverage(np.column_stack([np.ones(5), x])), 2).tolist()
    [0.6, 0.3, 0.2, 0.3, 0.6]
    """
    J = np.asarray(J, dtype=float)
    u, singular, _ = np.linalg.svd(J, full_matrices=False)
    rank = int(np.sum(singular > singular[0] * max(J.shape) * np.finfo(float).eps)) if singular.size else 0
    return np.clip(np.sum(u[:, :rank] ** 2, axis=1), 0.0, 1.0)


def standardized_residuals(residual: np.ndarray, h: np.ndarray, scale: float) -> np.ndarray:
    """``r / (scale sqrt(1 - h))``: residuals of equal variance under the model (internally studentized).

    A value of leverage 1 (the fit passes through it whatever it is) says nothing of the fit: its
    standardized residual is 0.

    Parameters
    ----------
    residual : ndarray, shape (n,)
        The weighted residuals.
    h : ndarray, shape (n,)
        Their leverages (:func:`leverage`).
    scale : float
        The residuals' standard deviation: 1 where the weights are the stated noise, else its estimate.

    Returns
    -------
    ndarray, shape (n,)

    Examples
    --------
    >>> import numpy as np
    >>> standardized_residuals(np.array([1.0, -2.0]), np.array([0.0, 0.75]), 1.0).tolist()
    [1.0, -4.0]
    """
    room = 1.0 - np.asarray(h, dtype=float)
    with np.errstate(all="ignore"):
        z = np.asarray(residual, dtype=float) / (scale * np.sqrt(room))
    return np.where(room > 1e-8, z, 0.0)


def runs_test(residual: np.ndarray, groups: Sequence[int]) -> tuple[int, float, float]:
    """The Wald-Wolfowitz runs test of the residuals' signs, each group (curve) in its own order.

    Residuals that only fluctuate change sign often; a model that misses a trend
    leaves long runs of one sign. The runs of the groups are added, and so are
    their expected numbers and variances under independence.

    Parameters
    ----------
    residual : ndarray, shape (n,)
        Residuals, each group's in order of frequency.
    groups : sequence of int, shape (n,)
        The group (curve) of each residual.

    Returns
    -------
    runs : int
        The runs observed.
    expected : float
        Their expected number under independence.
    p_value : float
        One-sided: the probability of as few runs or fewer (normal approximation).

    Examples
    --------
    >>> import numpy as np
    >>> runs, expected, p = runs_test(np.array([1.0, 2, 3, 4, -1, -2, -3, -4]), [0] * 8)
    >>> runs, expected, p < 0.05
    (2, 5.0, True)
    """
    r = np.asarray(residual, dtype=float)
    g = np.asarray(groups)
    runs, mean, var = 0, 0.0, 0.0
    for group in np.unique(g):
        signs = np.sign(r[g == group])
        signs = signs[signs != 0]
        n_plus, n_minus = int(np.sum(signs > 0)), int(np.sum(signs < 0))
        n = n_plus + n_minus
        if n < 2:
            continue
        runs += 1 + int(np.sum(signs[1:] != signs[:-1]))
        mean += 2 * n_plus * n_minus / n + 1
        var += 2 * n_plus * n_minus * (2 * n_plus * n_minus - n) / (n**2 * (n - 1))
    p = float(stats.norm.cdf((runs - mean) / np.sqrt(var))) if var > 0 else 1.0
    return runs, float(mean), p


@dataclass(frozen=True, eq=False)
class Goodness:
    """Whether the model explains the data: the test, its p-value and the verdict, with the reason in words.

    Attributes
    ----------
    weighted : bool
        Whether the residuals are weighted by stated standard deviations.
    chi2 : float or None
        The sum of squared weighted residuals (None without stated noise).
    dof : int
        Degrees of freedom: values fitted less parameters fitted.
    p_value : float
        The p-value of the test made (see :attr:`test`).
    alpha : float
        The level: the model is adequate when ``p_value >= alpha``.
    test : str
        The test made, in words.
    reduced_variance : float
        The residual variance per degree of freedom (of the weighted residuals: 1 expected with stated noise).
    runs_p_value : float
        The runs test's p-value (:func:`runs_test`).
    standardized : ndarray, shape (n,)
        The standardized residuals (:func:`standardized_residuals`).
    outliers : ndarray of int
        Indices of the values whose standardized residual exceeds ``threshold`` in magnitude.
    threshold : float
        That threshold.
    reason : str
        The verdict in words.

    Examples
    --------
    See :func:`goodness_of_fit`.
    """

    weighted: bool
    chi2: float | None
    dof: int
    p_value: float
    alpha: float
    test: str
    reduced_variance: float
    runs_p_value: float
    standardized: np.ndarray
    outliers: np.ndarray
    threshold: float
    reason: str

    @property
    def model_adequate(self) -> bool:
        """Whether the test does not reject the model at level :attr:`alpha`."""
        return bool(self.p_value >= self.alpha)

    def to_dict(self) -> dict[str, Any]:
        """``fit.json``'s ``goodness_of_fit``."""
        return {
            "chi2": self.chi2,
            "dof": self.dof,
            "p_value": self.p_value,
            "model_adequate": self.model_adequate,
            "reason": self.reason,
            "test": self.test,
            "alpha": self.alpha,
            "reduced_residual_variance": self.reduced_variance,
            "runs_test_p_value": self.runs_p_value,
            "outlier_threshold": self.threshold,
        }


def goodness_of_fit(
    residual: np.ndarray,
    h: np.ndarray,
    groups: Sequence[int],
    n_params: int,
    *,
    weighted: bool,
    alpha: float,
    threshold: float,
) -> Goodness:
    """Test whether the fitted model explains the data, and name the values that stand out.

    Parameters
    ----------
    residual : ndarray, shape (n,)
        The weighted residuals at the fit, each group's (curve's) in order of frequency.
    h : ndarray, shape (n,)
        Their leverages.
    groups : sequence of int
        The group (curve) of each residual.
    n_params : int
        Parameters fitted.
    weighted : bool
        Whether the weights are stated standard deviations (then the chi-square is the test).
    alpha : float
        The level.
    threshold : float
        The standardized residual beyond which a value is an outlier.

    Returns
    -------
    Goodness

    Examples
    --------
    Residuals as large as the stated noise pass; ten times larger fail, and say so:

    >>> import numpy as np
    >>> r = np.random.default_rng(0).standard_normal(40)
    >>> ok = goodness_of_fit(r, np.full(40, 0.1), [0] * 40, 4, weighted=True, alpha=0.01, threshold=3.5)
    >>> bad = goodness_of_fit(10 * r, np.full(40, 0.1), [0] * 40, 4, weighted=True, alpha=0.01, threshold=3.5)
    >>> ok.model_adequate, bad.model_adequate, "stated noise is too small" in bad.reason
    (True, False, True)
    """
    r = np.asarray(residual, dtype=float)
    n = r.size
    dof = n - int(n_params)
    rss = float(np.sum(r**2))
    reduced = rss / dof
    _, _, runs_p = runs_test(r, groups)
    z = standardized_residuals(r, h, 1.0 if weighted else np.sqrt(reduced))
    outliers = np.flatnonzero(np.abs(z) > threshold)
    worst = float(np.max(np.abs(z)))
    if weighted:
        p = float(stats.chi2.sf(rss, dof))
        test = f"chi-square of the residuals weighted by the std columns, on {dof} degrees of freedom"
        reason = _weighted_reason(rss, dof, p, alpha, runs_p)
        if outliers.size and p < alpha:
            reason += (
                f"; {outliers.size} value{'s stand' if outliers.size > 1 else ' stands'} more than {threshold:g} "
                "standard deviations off (outlier_bands): a bad value, or one the model cannot follow"
            )
    else:
        p_outlier = min(1.0, n * 2 * float(stats.t.sf(worst, max(dof - 1, 1))))
        p = min(1.0, 2 * min(runs_p, p_outlier))
        test = (
            "without std columns the noise is estimated from the residuals, so their size cannot be tested; "
            "the test is whether they look like noise: the runs test of their signs along frequency and the "
            f"largest standardized residual (Bonferroni over the {n} values), combined by Bonferroni"
        )
        reason = (
            f"the residuals look like noise (p = {p:.3g} >= {alpha:g}; runs test p = {runs_p:.3g}, largest "
            f"standardized residual {worst:.3g})"
            if p >= alpha
            else f"the residuals do not look like noise (p = {p:.3g} < {alpha:g}): "
            + (
                f"their signs run in long stretches along frequency (runs test p = {runs_p:.3g}), a trend the "
                "model cannot follow"
                if runs_p <= p_outlier
                else f"a value stands {worst:.3g} standard deviations off (Bonferroni p = {p_outlier:.3g})"
            )
        )
    return Goodness(
        weighted,
        rss if weighted else None,
        dof,
        p,
        float(alpha),
        test,
        reduced,
        runs_p,
        z,
        outliers,
        float(threshold),
        reason,
    )


def _weighted_reason(rss: float, dof: int, p: float, alpha: float, runs_p: float) -> str:
    """The chi-square verdict in words: adequate, or which of the stated noise and the model is at fault."""
    head = f"chi-square {rss:.4g} on {dof} degrees of freedom (p = {p:.3g})"
    ratio = float(np.sqrt(rss / dof))
    if p >= alpha:
        low = float(stats.chi2.cdf(rss, dof))
        return (
            head
            + ": the model explains the data within the stated noise"
            + (
                f"; the residuals are {ratio:.2g} times the std columns, which overstate the noise (lower tail "
                f"p = {low:.3g})"
                if low < alpha
                else ""
            )
        )
    if runs_p >= alpha:
        return head + (
            f" < {alpha:g}: the residuals are {ratio:.3g} times the std columns, yet show no structure along "
            f"frequency (runs test p = {runs_p:.3g}): the stated noise is too small (or the model inadequate)"
        )
    return head + (
        f" < {alpha:g}: the residuals, {ratio:.3g} times the std columns, run in long stretches along frequency "
        f"(runs test p = {runs_p:.3g}): the model is inadequate (or the stated noise too small)"
    )


def profile_rises(
    u: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    cost: float,
    refit: Callable[[int, float], float],
    scale: float,
    fractions: Sequence[float],
    threshold: float,
    skip: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, list[list[tuple[float, float]]]]:
    """Each parameter's profile: fixed at ``fractions`` of its bounds, the others refitted.

    On each side of the fit the points are tried from the bound inward, and the side is settled by the first
    whose rise exceeds ``threshold`` (the profile pins the parameter there); a side none exceeds is tried at
    every point of it.

    Parameters
    ----------
    u : ndarray, shape (p,)
        The fit (fitting coordinates).
    lower, upper : ndarray, shape (p,)
        The bounds (fitting coordinates).
    cost : float
        The fit's cost, half the sum of squared weighted residuals.
    refit : callable
        ``refit(j, value)``: the least cost with parameter ``j`` fixed at ``value``.
    scale : float
        The residuals' variance (1 for stated noise): the chi-square rise is ``2 (cost_j - cost) / scale``.
    fractions : sequence of float
        Where across the bounds to fix each parameter (0: the lower bound, 1: the upper).
    threshold : float
        The rise that pins a side.
    skip : ndarray of bool, shape (p,), optional
        Parameters not profiled (their rises are NaN).

    Returns
    -------
    below, above : ndarray, shape (p,)
        On each side of the fit, the first rise above the threshold, else the largest (0 where no point of
        the profile lies on that side).
    profiles : list of list of (float, float)
        Per parameter, each fixed value tried and its chi-square rise.

    Examples
    --------
    A quadratic cost ``(u_0 - 0.3)^2 / 0.01``: the rise is the squared distance in standard deviations.

    >>> import numpy as np
    >>> below, above, _ = profile_rises(np.array([0.3]), np.zeros(1), np.ones(1), 0.0,
    ...                                 lambda j, v: 0.5 * (v - 0.3) ** 2 / 0.01, 1.0, [0.0, 0.5, 1.0], 3.84)
    >>> [round(float(v), 6) for v in (below[0], above[0])]
    [9.0, 49.0]
    """
    p = u.size
    below, above = np.zeros(p), np.zeros(p)
    profiles: list[list[tuple[float, float]]] = []
    for j in range(p):
        if skip is not None and skip[j]:
            below[j] = above[j] = np.nan
            profiles.append([])
            continue
        width = upper[j] - lower[j]
        values = [float(lower[j] + f * width) for f in fractions]
        values = [v for v in values if abs(v - u[j]) > 1e-6 * width]
        points = []
        for side, ordered in (
            (below, sorted(v for v in values if v < u[j])),
            (above, sorted((v for v in values if v > u[j]), reverse=True)),
        ):
            for value in ordered:
                rise = max(0.0, 2.0 * (refit(j, value) - cost) / scale)
                points.append((value, rise))
                side[j] = max(side[j], rise)
                if rise > threshold:
                    break
        profiles.append(sorted(points))
    return below, above, profiles
