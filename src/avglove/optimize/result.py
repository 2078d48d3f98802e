"""The result of one NSGA-II run over one band range (the front, its sets, hypervolume and settings), and
its comparison with the thesis's Sets 1-3 (Tables 5.1-5.3)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._version import __version__
from ..core.parameters import Parameters
from ..metrics.designs import evaluate_designs
from ..metrics.objectives import OBJECTIVES, objective_labels
from ..metrics.transmissibility import transmissibility, weighted_transmissibility
from ..metrics.weighting import RANGES, band_centre_hz
from ..results import TabularResult
from ..thesis import table_set
from .settings import OptimizationSettings
from .space import DesignSpace

__all__ = ["OptimizationResult", "compare_with_thesis"]


SHADE_DECADES = 0.05
"""How far the shaded band of :meth:`OptimizationResult.plot_set2` reaches beyond the range (decades)."""


@dataclass(frozen=True, eq=False)
class OptimizationResult(TabularResult):
    """A finished NSGA-II run over one band range.

    Attributes
    ----------
    range_name : str
        The range's name.
    bands : ndarray of int
        The band numbers.
    space : DesignSpace
        Variables and bounds.
    X, F : ndarray, shapes (n, k) and (n, 2)
        The non-dominated designs and their ``(T_pw, T_fw)``, sorted by ``T_pw``.
    sets : dict
        ``{"set1"|"set2"|"set3": row index}`` (see :func:`choose_sets`).
    hypervolume : float
        pymoo's hypervolume of ``F`` from ``reference_point``.
    reference_point : tuple of float
    settings : OptimizationSettings
    n_evaluations : int
    wall_time_s : float
        Seconds spent in the run, summed over resumed parts.
    base : Parameters
        The fixed parameters.
    hypervolume_history : ndarray or None
        With ``track_hypervolume``, the archive's hypervolume after each
        generation (NaN for generations before a resume).
    objectives : (str, str)
        The names of ``F``'s columns (default ``("T_pw", "T_fw")``).
    generations : int or None
        The generations run (the initial population counting as the first); ``None`` where not known.
    stop_reason : str or None
        ``"converged"`` (:func:`has_converged`) or ``"generation limit"``; ``None`` where not known.

    Examples
    --------
    >>> from avglove.optimize import GloveProblem, OptimizationSettings, run_nsga2
    >>> result = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=20, n_generations=5))
    >>> result.range_name, result.F.shape[1], sorted(result.sets)
    ('high', 2, ['set1', 'set2', 'set3'])
    """

    range_name: str
    bands: np.ndarray
    space: DesignSpace
    X: np.ndarray
    F: np.ndarray
    sets: dict[str, int]
    hypervolume: float
    reference_point: tuple[float, float]
    settings: OptimizationSettings
    n_evaluations: int
    wall_time_s: float
    base: Parameters
    hypervolume_history: np.ndarray | None = None
    objectives: tuple[str, str] = OBJECTIVES
    generations: int | None = None
    stop_reason: str | None = None

    @classmethod
    def from_front(
        cls,
        problem: Any,
        settings: OptimizationSettings,
        X: np.ndarray,
        F: np.ndarray,
        *,
        range_name: str,
        reference_point: tuple[float, float],
        n_evaluations: int,
        wall_time_s: float,
        **found: Any,
    ) -> OptimizationResult:
        """The result of a front ``(X, F)`` of ``problem``: its Sets 1-3 and hypervolume computed here.

        What a run (:func:`~avglove.optimize.nsga2.run_nsga2`) and a run read back from its folder
        (:func:`~avglove.optimize.runs.load_result`) both build.

        Parameters
        ----------
        problem : GloveProblem
            The problem (its bands, design space, fixed parameters and objectives).
        settings : OptimizationSettings
            NSGA-II's settings.
        X, F : ndarray, shapes (n, k) and (n, 2)
            The non-dominated designs and their objectives.
        range_name : str
            The range's name.
        reference_point : (float, float)
            The hypervolume reference.
        n_evaluations : int
            Designs evaluated.
        wall_time_s : float
            Seconds spent.
        **found
            ``hypervolume_history``, ``generations``, ``stop_reason`` where known.

        Returns
        -------
        OptimizationResult

        Examples
        --------
        >>> import numpy as np
        >>> from avglove.optimize import GloveProblem, OptimizationSettings
        >>> problem = GloveProblem("high")
        >>> X = np.vstack([problem.xl, problem.xu])
        >>> r = OptimizationResult.from_front(problem, OptimizationSettings(), X, problem.evaluate(X),
        ...                                   range_name="high", reference_point=(0.5, 0.5), n_evaluations=2,
        ...                                   wall_time_s=0.0)
        >>> sorted(r.sets), r.hypervolume >= 0
        (['set1', 'set2', 'set3'], True)
        """
        from pymoo.indicators.hv import HV

        from .sets import choose_sets

        reference = tuple(float(r) for r in reference_point)
        return cls(
            range_name=range_name,
            bands=problem.bands,
            space=problem.space,
            X=X,
            F=F,
            sets=choose_sets(F),
            hypervolume=float(HV(ref_point=np.asarray(reference, dtype=float))(F)),
            reference_point=reference,
            settings=settings,
            n_evaluations=int(n_evaluations),
            wall_time_s=float(wall_time_s),
            base=problem.base,
            objectives=tuple(problem.objectives),
            **found,
        )

    @property
    def objective_labels(self) -> tuple[str, ...]:
        """The axis label of each objective (:data:`avglove.metrics.objectives.OBJECTIVE_LABELS`)."""
        return objective_labels(self.objectives)

    def columns(self) -> dict[str, np.ndarray]:
        """``m_g3, ..., c_7`` and the two objectives (``T_pw, T_fw``): one row per front point."""
        out = {name: self.X[:, j] for j, name in enumerate(self.space.names)}
        out.update({name: self.F[:, j] for j, name in enumerate(self.objectives)})
        return out

    def set_parameters(self, name: str) -> dict[str, float]:
        """The variables of Set 1, 2 or 3 as ``{symbol: value}``."""
        row = self.X[self.sets[name]]
        return {n: float(v) for n, v in zip(self.space.names, row)}

    def set_design(self, name: str) -> Parameters:
        """The full parameter set of Set 1, 2 or 3."""
        return self.base.replace(**self.set_parameters(name))

    def plot(self, thesis_sets: dict[str, Any] | None = None) -> Any:
        """The front with its Sets 1-3 and, optionally, the thesis's (Fig. 5.4;
        :func:`~avglove.plotting.plot_pareto_front`).

        Parameters
        ----------
        thesis_sets : dict, optional
            :func:`compare_with_thesis` of this result, to draw the thesis's sets beside.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plotting import plot_pareto_front

        return plot_pareto_front(self, thesis_sets)

    def plot_set2(
        self,
        f_hz: np.ndarray,
        *,
        title: str,
        label: str = "optimized glove (Set 2)",
        shade_decades: float = SHADE_DECADES,
    ) -> tuple[Any, dict[str, Any]]:
        """Set 2's relative transmissibility beside the fixed parameters' glove over ``f_hz``, the range shaded
        (Figs. 5.5-5.7): what the glove does outside the band it was optimized for is in view.

        Parameters
        ----------
        f_hz : array_like
            Frequencies (Hz).
        title : str
            The figure's title.
        label : str
            Set 2's curve in the legend.
        shade_decades : float
            How far the shaded band reaches beyond the range's first and last band centres (decades).

        Returns
        -------
        figure : matplotlib.figure.Figure
        curves : dict of str to TransmissibilityResult
            ``{"gel-filled glove (Table 4.1)": ..., label: ...}``, as drawn.
        """
        from ..plotting import plot_relative_comparison

        lo, hi = band_centre_hz(self.bands[[0, -1]]) * 10 ** np.array([-shade_decades, shade_decades])
        curves = {
            "gel-filled glove (Table 4.1)": transmissibility(self.base, f_hz),
            label: transmissibility(self.set_design("set2"), f_hz),
        }
        return plot_relative_comparison(curves, band_hz=(lo, hi), title=title), curves

    def summary(self) -> dict[str, Any]:
        """The content of ``summary.json``."""
        sets = {
            name: {
                "parameters": self.set_parameters(name),
                self.objectives[0]: float(self.F[i, 0]),
                self.objectives[1]: float(self.F[i, 1]),
            }
            for name, i in self.sets.items()
        }
        if (
            self.objectives != OBJECTIVES and not self.space.extra
        ):  # what the default objectives say of these sets
            X = np.array([self.X[i] for i in self.sets.values()])
            weighted = evaluate_designs(
                X, self.space.names, (int(self.bands[0]), int(self.bands[-1])), base=self.base
            ).F
            for k, name in enumerate(self.sets):
                sets[name].update({"T_pw": float(weighted[k, 0]), "T_fw": float(weighted[k, 1])})
        out: dict[str, Any] = {
            "range": self.range_name,
            "bands": [int(b) for b in self.bands],
            "sets": sets,
            "objectives": list(self.objectives),
            "set2_rule": f"nearest the ideal point after normalising {' and '.join(self.objectives)} to [0, 1] "
            "over the front",
            "hypervolume": self.hypervolume,
            "reference_point": list(self.reference_point),
            "n_front": int(len(self.F)),
            "seed": int(self.settings.seed),
            "settings": {
                **self.settings.as_dict(),
                "algorithm": "pymoo NSGA2",
                "variables": self.space.as_dict(),
            },
            "n_evaluations": int(self.n_evaluations),
            "stopped": {
                "reason": self.stop_reason,
                "generation": self.generations,
                "rule": self.settings.stop_rule,
            },
            "wall_time_s": self.wall_time_s,
            "avglove_version": __version__,
        }
        if self.range_name in RANGES and self.objectives == OBJECTIVES:
            out["thesis_sets"] = compare_with_thesis(self)
        return out


def compare_with_thesis(result: OptimizationResult) -> dict[str, Any]:
    """Compare a front with the thesis's Sets 1-3 of its range (Tables 5.1-5.3).

    Each set's objectives are evaluated by avglove at the set's tabulated
    parameters (the tabulated objectives carry the rounding of the printed
    parameters). ``excess`` is, over the front, the least of the larger
    relative excess ``max((F - F_set) / F_set)``: a front point no worse than
    the set by more than 0.1% in both objectives has ``excess <= 0.001``.

    Parameters
    ----------
    result : OptimizationResult
        A front of one of the thesis's ranges.

    Returns
    -------
    dict
        Per set: its ``parameters``, the ``tabulated`` and the ``avglove`` objectives, ``excess``, the
        ``best_front_point`` that gives it, and ``within_0.1%``.

    Examples
    --------
    >>> from avglove.optimize import GloveProblem, OptimizationSettings, run_nsga2
    >>> result = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=20, n_generations=5))
    >>> entry = compare_with_thesis(result)["set1"]
    >>> sorted(entry)
    ['avglove', 'best_front_point', 'excess', 'parameters', 'tabulated', 'within_0.1%']
    """
    out: dict[str, Any] = {}
    for name in ("set1", "set2", "set3"):
        params, tabulated = table_set(result.range_name, name)
        design = result.base.replace(**params)
        w = weighted_transmissibility(design, result.range_name)
        evaluated = np.array([w.T_pw, w.T_fw])
        excess = np.max((result.F - evaluated) / evaluated, axis=1)
        best = int(np.argmin(excess))
        out[name] = {
            "parameters": params,
            "tabulated": tabulated,
            "avglove": {"T_pw": float(evaluated[0]), "T_fw": float(evaluated[1])},
            "best_front_point": {"T_pw": float(result.F[best, 0]), "T_fw": float(result.F[best, 1])},
            "excess": float(excess[best]),
            "within_0.1%": bool(excess[best] <= 1e-3),
        }
    return out
