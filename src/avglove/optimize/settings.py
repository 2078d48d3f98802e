"""NSGA-II's settings, and their limits, in a module that loads no numerical library.

:class:`OptimizationSettings` is re-exported by :mod:`avglove.optimize`, where the runs
that take it live; the command line reads its defaults and limits from here to state them in its help
without loading pymoo or numpy.
"""

from __future__ import annotations

import dataclasses
import numbers
from dataclasses import dataclass

from ..errors import AvgloveError

__all__ = ["OptimizationSettings", "LIMITS", "STOP_TOLERANCE_LIMITS"]

LIMITS: dict[str, tuple[int, int]] = {
    "pop_size": (2, 10_000),
    "n_generations": (1, 100_000),
    "seed": (0, 2**63 - 1),
    "checkpoint_every": (1, 100_000),
    "stop_window": (1, 100_000),
}
"""The allowed range of each whole-number :class:`OptimizationSettings` field (inclusive)."""

STOP_TOLERANCE_LIMITS = (0.0, 0.1)
"""The allowed range of :attr:`OptimizationSettings.stop_tolerance` (inclusive; 0 never stops early)."""


@dataclass(frozen=True)
class OptimizationSettings:
    """NSGA-II settings.

    Attributes
    ----------
    pop_size : int, default 200
        Population size (2 to 10,000; :data:`LIMITS`).
    n_generations : int, default 500
        The most generations, the initial population counting as the first (1 to 100,000).
    seed : int, default 1
        Seed of the run; each range draws from its own generator
        (:func:`~avglove.optimize.nsga2.range_generator`).
    checkpoint_every : int, default 10
        Generations between checkpoints (>= 1).
    stop_tolerance : float, default 2e-5
        The run stops once the archive's hypervolume has grown by less than this fraction of itself
        over the last ``stop_window`` generations (:func:`~avglove.optimize.convergence.has_converged`); 0 runs all
        ``n_generations`` (0 to 0.1).
    stop_window : int, default 50
        The generations over which the growth is measured (1 to 100,000).

    Notes
    -----
    ``benchmarks/bench_convergence.py`` measures the defaults against a run of population 500 and
    1,000 generations in every range for seeds 1-5, and against the same runs without the stop.

    Examples
    --------
    >>> OptimizationSettings(pop_size=40, n_generations=60)
    OptimizationSettings(pop_size=40, n_generations=60, seed=1, checkpoint_every=10, stop_tolerance=2e-05, stop_window=50)
    >>> OptimizationSettings(pop_size=1)
    Traceback (most recent call last):
    ...
    avglove.errors.AvgloveError: pop_size = 1 is not allowed: it must be a whole number from 2 to 10000
    """

    pop_size: int = 200
    n_generations: int = 500
    seed: int = 1
    checkpoint_every: int = 10
    stop_tolerance: float = 2e-5
    stop_window: int = 50

    def __post_init__(self) -> None:
        for name, (least, most) in LIMITS.items():
            value = getattr(self, name)
            if (
                isinstance(value, bool)
                or not isinstance(value, numbers.Integral)
                or not least <= value <= most
            ):
                raise AvgloveError(
                    f"{name} = {value!r} is not allowed: it must be a whole number from {least} to {most}"
                )
        least, most = STOP_TOLERANCE_LIMITS
        value = self.stop_tolerance
        if (
            isinstance(value, bool)
            or not isinstance(value, numbers.Real)
            or not least <= float(value) <= most  # NaN fails this too
        ):
            raise AvgloveError(
                f"stop_tolerance = {value!r} is not allowed: it must be a number from {least:g} to {most:g}"
            )

    def as_dict(self) -> dict[str, int | float]:
        return {
            f.name: float(getattr(self, f.name)) if f.name == "stop_tolerance" else int(getattr(self, f.name))
            for f in dataclasses.fields(self)
        }

    @property
    def stop_condition(self) -> str:
        """When the run has converged, in words (:func:`~avglove.optimize.convergence.has_converged`)."""
        return (
            f"the archive's hypervolume grew by less than {self.stop_tolerance:g} of itself over "
            f"{self.stop_window} generations"
        )

    @property
    def stop_rule(self) -> str:
        """The stopping rule in words, as ``summary.json`` says it."""
        if self.stop_tolerance == 0:
            return f"all {self.n_generations} generations (no convergence stop)"
        return f"{self.stop_condition}, or {self.n_generations} generations"
