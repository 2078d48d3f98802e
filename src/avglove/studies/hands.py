"""A glove designed for several hands at once: the hands as a population, and its NSGA-II problem.

``robust optimize --hands a,b,c`` designs against the published hand-arm models (or hand files) together:
each design's ``(T_pw, T_fw)`` is evaluated on every hand (:class:`~avglove.optimize.problem.GloveProblem`
with that hand), and the objective is a statistic over the hands, as the robust study takes it over its
subjects: ``"mean"``, or a percentile (``"p100"``: the worst hand).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.hands import Hand, get_hand
from ..core.parameters import GEL_GLOVE, Parameters
from ..errors import AvgloveError
from ..optimize.problem import GloveProblem
from ..optimize.space import DesignSpace
from .robust import statistic

__all__ = ["HandSet", "HandsProblem"]


@dataclass(frozen=True, eq=False)
class HandSet:
    """Several hands, as a population a glove is designed for.

    Attributes
    ----------
    hands : tuple of Hand
        The hands, each once.

    Examples
    --------
    >>> hands = HandSet.from_names(["thesis", "dong2013-x"])
    >>> hands.n, hands.names
    (2, ('thesis', 'dong2013-x'))
    """

    hands: tuple[Hand, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "hands", tuple(self.hands))
        if not self.hands:
            raise AvgloveError("hands: give at least one hand")
        names = [h.name for h in self.hands]
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise AvgloveError(f"hands: {repeated[0]!r} is named twice")

    @classmethod
    def from_names(cls, names: Sequence[str | Hand], option: str = "--hands") -> HandSet:
        """Presets by name or hand files by path (:func:`~avglove.core.hands.get_hand`)."""
        return cls(tuple(get_hand(name, option) for name in names))

    @property
    def n(self) -> int:
        """The number of hands."""
        return len(self.hands)

    @property
    def names(self) -> tuple[str, ...]:
        """The hands' names."""
        return tuple(h.name for h in self.hands)

    def as_data(self) -> list[dict[str, Any]]:
        """Each hand as data: what it is and the values it has (the thesis's: none of its own)."""
        return [
            {
                **h.describe(),
                "values": None if h.values is None else {k: float(v) for k, v in h.values.items()},
            }
            for h in self.hands
        ]

    @property
    def sha256(self) -> str:
        """The SHA-256 of the hands as data: what a checkpoint or a finished run checks it was made with."""
        return hashlib.sha256(json.dumps(self.as_data(), sort_keys=True).encode()).hexdigest()

    def problem(self, bands: Any, statistic_name: str = "mean", name: str | None = None) -> HandsProblem:
        """The NSGA-II problem of a statistic over these hands (:class:`HandsProblem`)."""
        return HandsProblem(bands, self, statistic_name, name=name)


class HandsProblem(GloveProblem):
    """``(stat T_pw, stat T_fw)`` over several hands, for NSGA-II.

    Parameters
    ----------
    bands : str or (int, int)
        The range.
    hands : HandSet
        The hands.
    statistic_name : str, default "mean"
        ``"mean"`` or a percentile ``"p<q>"`` over the hands (``"p100"``: the worst).
    space : DesignSpace, optional
        The variables (default the nine of Sec. 5.2).
    base : Parameters
        Every glove and wheel parameter that is not a variable.
    name : str, optional
        The range's name in results.

    Examples
    --------
    >>> problem = HandsProblem("high", HandSet.from_names(["thesis", "dong2007-grip"]), "p100")
    >>> X = np.vstack([problem.xl, problem.xu])
    >>> worst = problem.evaluate_designs(X)
    >>> each = problem.per_hand(X)
    >>> bool(np.all(worst == each.max(axis=1)))
    True
    """

    def __init__(
        self,
        bands: Any,
        hands: HandSet,
        statistic_name: str = "mean",
        space: DesignSpace | None = None,
        base: Parameters = GEL_GLOVE,
        name: str | None = None,
    ) -> None:
        statistic(np.zeros((1, 2)), statistic_name)  # validates the name
        super().__init__(bands, space, base, name=name)
        self.hands = hands
        self.statistic_name = statistic_name
        self._problems = [GloveProblem(bands, self.space, base, name=name, hand=h) for h in hands.hands]

    def per_hand(self, X: np.ndarray) -> np.ndarray:
        """``(T_pw, T_fw)`` of each design on each hand, shape (N, H, 2)."""
        return np.stack([p.evaluate_designs(X) for p in self._problems], axis=1)

    def evaluate_designs(self, X: np.ndarray) -> np.ndarray:
        return statistic(self.per_hand(X), self.statistic_name, axis=1)

    def fingerprint(self) -> dict[str, Any]:
        return {**super().fingerprint(), "statistic": self.statistic_name, "hands_sha256": self.hands.sha256}
