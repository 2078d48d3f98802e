"""Sobol indices: bars per range and a heat map."""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import _panels

__all__ = ["plot_sobol", "plot_sobol_heatmap"]


def plot_sobol(results: dict[str, Any], title: str = "") -> Any:
    """Bars of S1 and ST with their 95% intervals, one panel per range and objective.


    Parameters
    ----------
    results : dict of str to SobolResult
        Per range name, its :class:`~avglove.studies.sensitivity.SobolResult`.
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.studies.sensitivity import SobolResult
    >>> one = {"S1": np.array([0.6, 0.3]), "S1_conf": np.array([0.05, 0.05]),
    ...        "ST": np.array([0.7, 0.35]), "ST_conf": np.array([0.05, 0.05])}
    >>> r = SobolResult(("k_6", "c_6"), {"T_pw": one}, samples=256, converged=True, history=[])
    >>> len(plot_sobol({"high": r}).axes) >= 1
    True
    """
    panels = [(name, output) for name, r in results.items() for output in r.indices]
    fig, axes = _panels(len(panels), ncols=2, size=(5.2, 3.0))
    for panel, (name, output) in zip(axes, panels):
        r = results[name]
        values = r.indices[output]
        x = np.arange(len(r.names))
        panel.bar(x - 0.2, values["S1"], 0.4, yerr=values["S1_conf"], capsize=2, label="first order S1")
        panel.bar(x + 0.2, values["ST"], 0.4, yerr=values["ST_conf"], capsize=2, label="total ST")
        panel.set_xticks(x, r.names, rotation=45, fontsize=7)
        panel.set_ylim(-0.05, 1.05)
        panel.set_ylabel("Sobol index (-)")
        panel.set_title(f"{output}, {name} range (N = {r.samples})", fontsize=9)
        panel.grid(True, axis="y", alpha=0.3)
        panel.legend(fontsize=7)
    if title:
        fig.suptitle(title)
    return fig


def plot_sobol_heatmap(results: dict[str, Any], title: str = "") -> Any:
    """A heat map of the total indices ST: variables against range and objective.

    Parameters
    ----------
    results : dict of str to SobolResult
        Per range name, its :class:`~avglove.studies.sensitivity.SobolResult`.
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.studies.sensitivity import SobolResult
    >>> one = {"S1": np.array([0.6, 0.3]), "S1_conf": np.array([0.05, 0.05]),
    ...        "ST": np.array([0.7, 0.35]), "ST_conf": np.array([0.05, 0.05])}
    >>> r = SobolResult(("k_6", "c_6"), {"T_pw": one}, samples=256, converged=True, history=[])
    >>> len(plot_sobol_heatmap({"high": r}).axes) >= 1
    True
    """
    import matplotlib.pyplot as plt

    columns = [(name, output) for name, r in results.items() for output in r.indices]
    names = list(next(iter(results.values())).names)
    ST = np.array([[results[n].indices[o]["ST"][names.index(v)] for n, o in columns] for v in names])
    fig, ax = plt.subplots(
        figsize=(1.2 * len(columns) + 2.5, 0.35 * len(names) + 1.8), constrained_layout=True
    )
    image = ax.imshow(np.clip(ST, 0, 1), vmin=0, vmax=1, cmap="viridis", aspect="auto")
    ax.set_xticks(np.arange(len(columns)), [f"{n}\n{o}" for n, o in columns], fontsize=8)
    ax.set_yticks(np.arange(len(names)), names, fontsize=8)
    for i in range(len(names)):
        for j in range(len(columns)):
            ax.text(
                j,
                i,
                f"{ST[i, j]:.2f}",
                ha="center",
                va="center",
                fontsize=7,
                color="white" if ST[i, j] < 0.5 else "black",
            )
    fig.colorbar(image, ax=ax, label="total Sobol index ST")
    ax.set_title(title or "Total Sobol indices across ranges", fontsize=10)
    return fig
