"""Figures of avglove results. Every function returns the matplotlib figure.

matplotlib is imported only when a figure is drawn; scripts and tests select a
non-GUI backend (``MPLBACKEND=Agg``) as usual.
"""

from __future__ import annotations

from typing import Any

__all__ = ["plot_transmissibility"]

_YLABEL = {
    "relative": "relative transmissibility T (-)",
    "gloved": "transmissibility with glove t (-)",
    "ungloved": "transmissibility without glove t (-)",
}


def plot_transmissibility(result: Any, kind: str = "relative", ax: Any = None, *, logx: bool = False,
                          logy: bool = False, label: str | None = None) -> Any:
    """Plot palm and finger transmissibility of one kind against frequency.

    Parameters
    ----------
    result : TransmissibilityResult
        An unbatched or batched result; a batch draws one line per design.
    kind : {"relative", "gloved", "ungloved"}
        Which transmissibility to draw.
    ax : sequence of two matplotlib Axes, optional
        Axes for the palm and the finger; a new figure with two panels if omitted.
    logx, logy : bool
        Logarithmic axes.
    label : str, optional
        Legend label of the line(s).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> fig = transmissibility(GEL_GLOVE, range(1, 501)).plot()
    >>> len(fig.axes)
    2
    """
    if kind not in _YLABEL:
        raise ValueError(f"kind = {kind!r} is not allowed; allowed: {', '.join(_YLABEL)}")
    import matplotlib.pyplot as plt

    if ax is None:
        fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    else:
        axes = list(ax)
        fig = axes[0].figure
    f = result.frequency_hz
    for axis, site in zip(axes, ("palm", "finger")):
        values = getattr(result.site(site), kind).reshape(-1, f.size)
        for row in values:
            axis.plot(f, row, label=label)
        axis.set_xlabel("frequency f (Hz)")
        axis.set_ylabel(_YLABEL[kind])
        axis.set_title(site)
        axis.set_xscale("log" if logx else "linear")
        axis.set_yscale("log" if logy else "linear")
        axis.grid(True, which="both", alpha=0.3)
        if label is not None:
            axis.legend()
    return fig
