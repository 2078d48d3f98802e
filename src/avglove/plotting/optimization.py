"""A Pareto front with its Sets 1-3 and the thesis's sets."""

from __future__ import annotations

from typing import Any

__all__ = ["plot_pareto_front"]


def plot_pareto_front(
    result: Any, thesis: dict[str, Any] | None = None, ax: Any = None, labels: tuple[str, str] | None = None
) -> Any:
    """Plot an optimization front with its Sets 1-3 and, optionally, the thesis's sets (Fig. 5.4).

    Parameters
    ----------
    result : OptimizationResult
        The front (``result.F``) and its chosen sets.
    thesis : dict, optional
        ``summary()["thesis_sets"]``: the thesis's sets as avglove evaluates them
        (filled) and as tabulated (hollow).
    ax : matplotlib Axes, optional
    labels : (str, str), optional
        The axis labels; default ``result.objective_labels``.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from avglove.optimize import GloveProblem, OptimizationSettings, run_nsga2
    >>> result = run_nsga2(GloveProblem("high"), OptimizationSettings(pop_size=20, n_generations=5))
    >>> fig = plot_pareto_front(result)
    >>> fig.axes[0].get_xlabel()
    'relative weighted palm transmissibility T_pw (-)'
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
    else:
        fig = ax.figure
    F = result.F
    ax.plot(F[:, 0], F[:, 1], ".", ms=3, color="0.45", label=f"avglove front ({len(F)} points)")
    markers = {"set1": "s", "set2": "D", "set3": "^"}
    for name, i in result.sets.items():
        ax.plot(  # above the thesis's markers, which may sit on the same point
            F[i, 0],
            F[i, 1],
            markers[name],
            color="C0",
            mec="white",
            ms=7,
            zorder=4,
            label=f"avglove {name.replace('set', 'Set ')}",
        )
    if thesis:
        for name, entry in thesis.items():
            ev, tab = entry["avglove"], entry["tabulated"]
            ax.plot(
                ev["T_pw"],
                ev["T_fw"],
                markers[name],
                color="C3",
                ms=8,
                label=f"thesis {name.replace('set', 'Set ')} (evaluated)",
            )
            ax.plot(
                tab["T_pw"],
                tab["T_fw"],
                markers[name],
                mfc="none",
                color="C3",
                ms=11,
                label=f"thesis {name.replace('set', 'Set ')} (tabulated)",
            )
    bands = result.bands
    ax.set_title(f"Pareto front, {result.range_name} range (bands {bands[0]}-{bands[-1]}), cf. Fig. 5.4")
    xlabel, ylabel = labels if labels is not None else result.objective_labels
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncols=2)
    return fig
