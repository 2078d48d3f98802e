"""The parameters fitted and their bounds: stiffness and damping as ``log10`` of their value, masses as
they are."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ...core.handarm import GLOVED, UNGLOVED
from ...core.parameters import GEL_GLOVE, Parameters, parameter_kind
from ...errors import AvgloveError
from ...limits import BOOTSTRAP_METHODS, HAND_BOUND_FACTOR, LOSSES
from ...optimize.space import DesignSpace
from .measurement import Measurement

__all__ = ["FitSpace", "fit_space"]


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
    hand : Hand or None
        The hand the glove is fitted on (None: the thesis's).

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
    hand: Any = None

    def on_hand(self, base: Any) -> tuple[Any, Any, Any]:
        """The values the models assemble from, the ungloved and the gloved model, on this space's hand."""
        if self.hand is None:
            return base, UNGLOVED, GLOVED
        return self.hand.values_for(base), self.hand.ungloved, self.hand.gloved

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
    bounds = _checked_bounds(names, bounds)
    for name in names:
        parameter_kind(name)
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


def _checked_bounds(
    names: tuple[str, ...], bounds: Mapping[str, tuple[float, float]] | None
) -> dict[str, Any]:
    """``bounds`` as a dict, where at least one parameter is fitted and every bound is for a fitted one."""
    if not names:
        raise AvgloveError("params: name at least one parameter to fit")
    bounds = dict(bounds or {})
    stray = [n for n in bounds if n not in names]
    if stray:
        raise AvgloveError(
            f"bounds for {stray[0]} do not apply: {stray[0]} is not fitted (fitted: {', '.join(names)})"
        )
    return bounds


def _enough_values(measurement: Any, p: int) -> None:
    """Refuse a measurement with no more values than the ``p`` parameters fitted to it."""
    if measurement.n_values <= p:
        raise AvgloveError(
            f"{measurement.source}: {measurement.n_values} measured values for {p} fitted parameters: need "
            "more values than parameters (fit fewer with params, or measure more)"
        )


def _checked_space(
    measurement: Measurement, params: Any, bounds: Any, base: Parameters, hand: Any = None, **settings: Any
) -> FitSpace:
    """The fitted space on ``hand`` (None: the thesis's), with more values than parameters, and the settings
    checked."""
    _check_settings(**settings)
    space = fit_space(params, bounds, base)
    if hand is not None and not hand.is_thesis:
        space = replace(space, hand=hand)
    _enough_values(measurement, len(space.names))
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


def _varies_hand(space: FitSpace) -> bool:
    """Whether the fit varies a parameter of the bare hand (the ungloved model)."""
    return bool(set(space.names) & space.on_hand({})[1].symbols)
