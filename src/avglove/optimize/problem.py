"""The vectorised pymoo problems every study's problem derives from: ``(T_pw, T_fw)`` over a band range
(:class:`GloveProblem`), the VPA-based pair (:class:`VPAProblem`), and the hypervolume reference points."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from pymoo.core.problem import Problem

from ..core.parameters import GEL_GLOVE, Parameters, as_values
from ..errors import ParameterError
from ..limits import OBJECTIVE_SETS
from ..metrics.designs import evaluate_designs
from ..metrics.objectives import OBJECTIVES, VPA_OBJECTIVES
from ..metrics.weighting import RANGES, band_centre_hz, band_numbers
from ..results import jsonable
from .space import DesignSpace

__all__ = ["GloveProblem", "VPAProblem", "PROBLEMS", "REFERENCE_POINTS", "DEFAULT_REFERENCE_POINT"]


REFERENCE_POINTS: Mapping[str, tuple[float, float]] = dict(
    zip(RANGES, ((1.0, 1.0), (1.1, 1.2), (0.5, 0.5)), strict=True)
)
"""Hypervolume reference points ``(T_pw, T_fw)`` per named range.

``T = 1`` is a glove that changes nothing; the medium point is wider because
the thesis's medium front reaches ``T_pw = 1.0008`` and ``T_fw = 1.1263``;
the high point bounds the thesis's high front (``T <= 0.37``) with margin.
"""


DEFAULT_REFERENCE_POINT = (2.0, 2.0)
"""Hypervolume reference point of a range that has none in :data:`REFERENCE_POINTS`."""


class GloveProblem(Problem):
    """The vectorized pymoo problem: minimise ``(T_pw, T_fw)`` over a band range.

    A whole population is evaluated at once by :func:`evaluate_designs`
    (designs x bands, structure-aware kernel); the ungloved reference is
    solved once unless a design variable is a hand-arm parameter.

    Parameters
    ----------
    bands : str or (int, int), default "medium"
        A named range (low, medium, high) or first and last band numbers.
    space : DesignSpace, optional
        Variables and bounds; default the nine of Sec. 5.2.
    base : Parameters, optional
        Values of every parameter that is not a variable; default the gel glove.
    name : str, optional
        The range's name; default ``bands`` when it is a name.
    backend : {"auto", "numpy", "numba"}
        The kernel's executor.
    hand : Hand, optional
        The hand the glove is designed on (:mod:`avglove.core.hands`); default the thesis's.

    Raises
    ------
    ParameterError
        If the bounds admit a design whose glove leaves the hand loose (the
        lower corner of the bounds is checked: it has the fewest links).

    Examples
    --------
    >>> import numpy as np
    >>> problem = GloveProblem("high")
    >>> F = problem.evaluate(np.vstack([problem.xl, problem.xu]))
    >>> F.shape
    (2, 2)
    """

    objectives: tuple[str, str] = OBJECTIVES
    """The names of the two objectives, in the order of ``F``'s columns."""

    def __init__(
        self,
        bands: Any = "medium",
        space: DesignSpace | None = None,
        base: Parameters = GEL_GLOVE,
        name: str | None = None,
        backend: str = "auto",
        hand: Any = None,
    ) -> None:
        self.space = space if space is not None else DesignSpace.thesis()
        self.base = base
        self.hand = _other_hand(hand)
        self.bands = band_numbers(bands)
        self._check_lower_corner()
        self.range_name = name or (bands if isinstance(bands, str) else None)
        self.backend = backend
        super().__init__(n_var=len(self.space.names), n_obj=2, xl=self.space.lower, xu=self.space.upper)

    def _check_lower_corner(self) -> None:
        """Refuse bounds that let a design leave the hand loose (every glove link of a path at 0).

        A link carries force where its coefficient is non-zero, and the lower
        corner of the bounds has the fewest non-zero coefficients: where it
        ties the hand to the handle, every design does.
        """
        from ..errors import ModelError

        corner = {n: float(lo) for n, lo in zip(self.space.names, self.space.lower) if n in self.base.names()}
        values, models = self.on_hand(self.base.replace(**corner))
        try:
            models["model"].assemble(values)
        except ModelError as error:
            zero = ", ".join(n for n, v in corner.items() if v == 0) or "none"
            raise ParameterError(
                f"variables: the lower bounds (0 for {zero}) allow a glove that does not tie the "
                f"hand to the handle ({error}); raise one of them above 0"
            ) from None

    def on_hand(self, params: Parameters) -> tuple[Mapping[str, Any], dict[str, Any]]:
        """The values the models assemble from and ``{reference, model}``, on this problem's hand."""
        from ..core.handarm import GLOVED, UNGLOVED

        if self.hand is None:
            return params, {"reference": UNGLOVED, "model": GLOVED}
        return self.hand.values_for(params), self.hand.on_wheel

    def evaluate_designs(self, X: np.ndarray) -> np.ndarray:
        """Return ``[T_pw, T_fw]`` for each row of ``X``, shape (N, 2) (:func:`evaluate_designs`)."""
        base, models = self.on_hand(self.base)
        return evaluate_designs(
            X,
            self.space.names,
            (int(self.bands[0]), int(self.bands[-1])),
            base=base,
            backend=self.backend,
            **models,
        ).F

    def _evaluate(self, X: np.ndarray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
        out["F"] = self.evaluate_designs(X)

    def default_reference_point(self, range_name: str) -> tuple[float, float]:
        """The hypervolume reference point of ``range_name`` for these objectives."""
        return tuple(REFERENCE_POINTS.get(range_name, DEFAULT_REFERENCE_POINT))

    def fingerprint(self) -> dict[str, Any]:
        """Everything about the problem that shapes a front (for checkpoints)."""
        out = {
            "problem": type(self).__name__,
            "bands": [int(b) for b in self.bands],
            "variables": self.space.as_dict(),
            "base": {k: jsonable(v) for k, v in self.base.as_dict().items()},
        }
        if self.hand is not None:  # the thesis's hand adds nothing: its runs resume as they always did
            out["hand"] = {
                **self.hand.describe(),
                "values": {k: float(v) for k, v in self.hand.parameter_values(self.base).items()},
            }
        return out


class VPAProblem(GloveProblem):
    """Minimise the VPA-based transmissibility of the palm and of the fingers over a band range.

    Each objective is the power absorbed by the substructure with the glove
    over the power it absorbs without (:mod:`avglove.metrics.power`), both
    summed over the range's bands for a band spectrum (``"flat"``: 1 m/s^2
    rms per band; ``"wh"``: W_h-weighted). The ungloved power is computed once.

    Parameters
    ----------
    bands : str or (int, int), default "medium"
        The range.
    space : DesignSpace, optional
        The variables (default the nine of Sec. 5.2).
    base : Parameters
        Every parameter that is not a variable.
    spectrum : {"flat", "wh"}
        The band spectrum the powers are summed over.
    name : str, optional
        The range's name in results.
    backend : {"auto", "numpy", "numba"}
        The kernel's executor.
    hand : Hand, optional
        The hand the glove is designed on (default the thesis's); its dampers grouped by
        :func:`~avglove.metrics.power.hand_groups`.

    Examples
    --------
    >>> import numpy as np
    >>> problem = VPAProblem("high")
    >>> F = problem.evaluate(np.vstack([problem.xl, problem.xu]))
    >>> F.shape, problem.objectives
    ((2, 2), ('VPA_palm', 'VPA_fingers'))
    """

    objectives = VPA_OBJECTIVES

    def __init__(
        self,
        bands: Any = "medium",
        space: DesignSpace | None = None,
        base: Parameters = GEL_GLOVE,
        name: str | None = None,
        backend: str = "auto",
        spectrum: str = "flat",
        hand: Any = None,
    ) -> None:
        from ..metrics.power import DEFAULT_GROUPS, band_spectrum, damper_power, hand_groups

        super().__init__(bands, space, base, name=name, backend=backend, hand=hand)
        self.spectrum = spectrum
        a = band_spectrum(spectrum, (int(self.bands[0]), int(self.bands[-1])))
        self._weight = 2 * a**2
        groups = DEFAULT_GROUPS if self.hand is None else hand_groups(self.hand)
        self._groups = (groups["palm"], groups["fingers"])
        values, models = self.on_hand(base)
        reference = damper_power(as_values(values), band_centre_hz(self.bands), models["reference"])
        self._ungloved = np.array([np.sum(self._weight * reference.of(g)[0]) for g in self._groups])

    def evaluate_designs(self, X: np.ndarray) -> np.ndarray:
        """``[VPA_palm, VPA_fingers]`` for each row of ``X``, shape (N, 2)."""
        from ..metrics.power import damper_power

        X = np.atleast_2d(np.asarray(X, dtype=float))
        base, models = self.on_hand(self.base)
        values = as_values(base)
        values.update({name: X[:, j] for j, name in enumerate(self.space.names)})
        power = damper_power(values, band_centre_hz(self.bands), models["model"], n_designs=X.shape[0])
        gloved = np.column_stack([power.of(g) @ self._weight for g in self._groups])
        return gloved / self._ungloved

    def default_reference_point(self, range_name: str) -> tuple[float, float]:
        return DEFAULT_REFERENCE_POINT

    def fingerprint(self) -> dict[str, Any]:
        return {**super().fingerprint(), "spectrum": self.spectrum}


def _other_hand(hand: Any) -> Any:
    """``hand``, or None for the thesis's (whose problem is the one it always was, fingerprint and all)."""
    return None if hand is None or hand.is_thesis else hand


PROBLEMS: dict[str, type[GloveProblem]] = dict(zip(OBJECTIVE_SETS, (GloveProblem, VPAProblem), strict=True))
"""The objectives ``optimize --objectives`` offers, by name."""
