"""The design variables of an optimization: parameter symbols (or extra variables) and their bounds."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.parameters import GEL_GLOVE, Parameters, parameter_kind
from ..errors import ParameterError
from ..thesis import thesis_values

__all__ = ["DesignSpace"]


@dataclass(frozen=True, eq=False)
class DesignSpace:
    """Design variables (parameter symbols) and their bounds.

    Parameters
    ----------
    names : sequence of str
        Parameter symbols to optimize.
    lower, upper : array_like
        Bounds, in the symbols' SI units; ``lower < upper``.
    extra : mapping of str to {"positive", "nonnegative"}, optional
        Variables that are not parameter symbols (e.g. an absorber's mass
        ratio), with the sign their lower bound must have.

    Raises
    ------
    ParameterError
        For an unknown or repeated name, reversed or equal bounds, or a bound
        outside the parameter's physical range.

    Examples
    --------
    >>> space = DesignSpace.thesis()
    >>> space.names[:3], float(space.upper[0])
    (('m_g3', 'k_4', 'k_5'), 0.1302)
    """

    names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    extra: Mapping[str, str] = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "extra", dict(self.extra))
        names = tuple(self.names)
        lower = np.array(self.lower, dtype=float).reshape(-1)
        upper = np.array(self.upper, dtype=float).reshape(-1)
        if not names:
            raise ParameterError("variables: give at least one design variable")
        if len(lower) != len(names) or len(upper) != len(names):
            raise ParameterError(
                f"variables: {len(names)} names but {len(lower)} lower and {len(upper)} upper bounds"
            )
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise ParameterError(f"variables: {', '.join(repeated)} given twice")
        for name, lo, hi in zip(names, lower.tolist(), upper.tolist()):
            if name not in self.extra:
                parameter_kind(name)  # rejects unknown names
            if not (np.isfinite(lo) and np.isfinite(hi)):
                raise ParameterError(f"variable {name}: bounds [{lo!r}, {hi!r}] must be finite")
            if lo >= hi:
                raise ParameterError(f"variable {name}: lower bound {lo!r} is not below upper bound {hi!r}")
            if name in self.extra:
                if lo < 0 or (self.extra[name] == "positive" and lo <= 0):
                    rule = "> 0" if self.extra[name] == "positive" else ">= 0"
                    raise ParameterError(f"variable {name}: lower bound {lo!r} must be {rule}")
            else:
                GEL_GLOVE.replace(**{name: lo})  # bounds must be physical
        lower.setflags(write=False)
        upper.setflags(write=False)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "lower", lower)
        object.__setattr__(self, "upper", upper)

    @classmethod
    def thesis(cls) -> DesignSpace:
        """The nine variables and bounds of Sec. 5.2."""
        opt = thesis_values()["optimization"]
        return cls(tuple(opt["variables"]), opt["lower"], opt["upper"])

    @classmethod
    def from_bounds(cls, bounds: Mapping[str, Any]) -> DesignSpace:
        """Build from ``{name: (lower, upper)}``."""
        names, lower, upper = [], [], []
        for name, pair in bounds.items():
            try:
                lo, hi = (float(v) for v in pair)
            except (TypeError, ValueError):
                raise ParameterError(
                    f"variable {name}: bounds {pair!r} must be two numbers [lower, upper]"
                ) from None
            names.append(name)
            lower.append(lo)
            upper.append(hi)
        return cls(tuple(names), lower, upper)

    def as_dict(self) -> dict[str, list[float]]:
        return {n: [float(lo), float(hi)] for n, lo, hi in zip(self.names, self.lower, self.upper)}

    def designs(self, X: np.ndarray, base: Parameters = GEL_GLOVE) -> Parameters:
        """Return ``base`` with the variables set from the columns of ``X`` (shape (N, k))."""
        X = np.asarray(X, dtype=float)
        return base.replace(**{name: X[..., j] for j, name in enumerate(self.names)})
