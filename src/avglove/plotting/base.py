"""Shared by every figure: saving (atomically), log axes, panels, legends and the 95% error-bar width."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["CI95_Z", "save_figure", "tidy_log_axes"]


CI95_Z = 1.96
"""Standard deviations of a two-sided 95% interval of a normal error (the measured points' error bars)."""


_YLABEL = {
    "relative": "relative transmissibility T (-)",
    "gloved": "transmissibility with glove t (-)",
    "ungloved": "transmissibility without glove t (-)",
}


def save_figure(fig: Any, path: Any, dpi: int = 120) -> Any:
    """Save a figure atomically as PNG and close it; return the path.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (closed afterwards).
    path : path
        The PNG written.
    dpi : int, default 120
        Resolution.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> import tempfile, pathlib
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> fig = transmissibility(GEL_GLOVE, np.geomspace(1.0, 100.0, 20)).plot()
    >>> save_figure(fig, pathlib.Path(tempfile.mkdtemp()) / "t.png").read_bytes()[:4]
    b'\\x89PNG'
    """
    import io

    import matplotlib.pyplot as plt

    from ..files import atomic_write_bytes

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    plt.close(fig)
    return atomic_write_bytes(path, buffer.getvalue())


def tidy_log_axes(ax: Any) -> None:
    """Label logarithmic axes with plain numbers (1, 10, 100; and 2, 5 between when under 2.5 decades).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes whose logarithmic axes are labelled (a linear axis is left as it is).

    Returns
    -------
    None

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> _ = ax.loglog([1, 100], [1, 10])
    >>> tidy_log_axes(ax)
    """
    from matplotlib.ticker import FuncFormatter

    def major(value: float, _: int) -> str:
        return f"{value:g}"

    def minor(value: float, _: int) -> str:
        mantissa = round(value / 10 ** np.floor(np.log10(value)), 6) if value > 0 else 0
        return f"{value:g}" if mantissa in (2.0, 5.0) else ""

    for axis, scale, limits in (
        (ax.xaxis, ax.get_xscale(), ax.get_xlim()),
        (ax.yaxis, ax.get_yscale(), ax.get_ylim()),
    ):
        if scale == "log":
            axis.set_major_formatter(FuncFormatter(major))
            decades = np.log10(max(limits) / min(limits)) if min(limits) > 0 else np.inf
            axis.set_minor_formatter(FuncFormatter(minor if decades < 2.5 else (lambda v, _: "")))


def _finish(panel: Any, xlabel: str, ylabel: str, title: str, legend_size: float = 7) -> None:
    """Labels, title, grid, plain log ticks and legend of one panel."""
    panel.set_xlabel(xlabel)
    panel.set_ylabel(ylabel)
    panel.set_title(title, fontsize=10)
    panel.grid(True, which="both", alpha=0.3)
    tidy_log_axes(panel)
    panel.legend(fontsize=legend_size)


def _panels(n: int, ncols: int = 3, size: tuple[float, float] = (4.2, 3.4)) -> tuple[Any, list[Any]]:
    import matplotlib.pyplot as plt

    nrows = -(-n // ncols)
    cols = min(n, ncols)
    fig, axes = plt.subplots(
        nrows, cols, figsize=(size[0] * cols, size[1] * nrows), constrained_layout=True, squeeze=False
    )
    flat = list(axes.flat)
    for extra in flat[n:]:
        extra.set_visible(False)
    return fig, flat[:n]


def _log_inset(panel: Any) -> None:
    """The panel's lines again, in an inset on a logarithmic frequency axis; the legend moved below it."""
    inset = panel.inset_axes((0.42, 0.54, 0.55, 0.43))
    for line in panel.get_lines():
        x, y = line.get_data()
        keep = np.asarray(x) > 0
        inset.plot(
            np.asarray(x)[keep], np.asarray(y)[keep], color=line.get_color(), ls=line.get_linestyle(), lw=1.0
        )
    inset.set_xscale("log")
    inset.tick_params(labelsize=6)
    inset.text(0.97, 0.88, "f (Hz), log axis", ha="right", fontsize=6.5, transform=inset.transAxes)
    inset.grid(True, which="both", alpha=0.3)
    tidy_log_axes(inset)
    panel.legend(fontsize=6.5, loc="lower right", bbox_to_anchor=(1.0, 0.04))
