"""Where the vibration power goes: each damper's or substructure's share."""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import _panels

__all__ = ["plot_power_shares"]


def plot_power_shares(panels: list[dict[str, Any]], title: str = "") -> Any:
    """Stacked bars of where the power goes, per band: each panel ``{"band_hz", "power": {group: W}, "title"}``.

    Each bar is one band, split into the groups' shares (%) of the power
    absorbed in that band; the panel's title should give the total.

    Parameters
    ----------
    panels : list of dict
        Per panel: ``"band_hz"`` (the band centres), ``"power"`` (``{group: W per band}``) and an
        optional ``"title"``.
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = plot_power_shares([{"band_hz": [10.0, 12.5], "power": {"palm": [1.0, 2.0], "fingers": [3.0, 2.0]}}])
    >>> len(fig.axes)
    1
    """
    fig, axes = _panels(len(panels), ncols=min(3, len(panels)), size=(4.6, 3.4))
    groups = list(dict.fromkeys(g for spec in panels for g in spec["power"]))
    colours = {g: f"C{i}" for i, g in enumerate(groups)}
    for panel, spec in zip(axes, panels):
        f = np.asarray(spec["band_hz"], dtype=float)
        total = np.sum([np.asarray(p) for p in spec["power"].values()], axis=0)
        x = np.arange(f.size)
        bottom = np.zeros(f.size)
        for group, power in spec["power"].items():
            share = 100 * np.asarray(power) / total
            panel.bar(x, share, bottom=bottom, width=0.85, color=colours[group], label=group)
            bottom += share
        ticks = x[:: max(1, f.size // 6)]
        panel.set_xticks(ticks, [f"{v:.3g}" for v in f[ticks]])
        panel.set_ylim(0, 100)
        panel.set_xlabel("one-third-octave band centre (Hz)")
        panel.set_ylabel("share of the absorbed power (%)")
        panel.set_title(spec.get("title", ""), fontsize=9)
        panel.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=4, frameon=False)
    if title:
        fig.suptitle(title)
    return fig
