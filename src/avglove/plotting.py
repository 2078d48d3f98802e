"""Figures of avglove results. Every function returns the matplotlib figure.

matplotlib is imported only when a figure is drawn; scripts and tests select a
non-GUI backend (``MPLBACKEND=Agg``) as usual.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "plot_transmissibility",
    "plot_pareto_front",
    "plot_relative_comparison",
    "plot_random_transmissibility",
    "plot_measured_overlay",
    "plot_measured_errors",
    "save_figure",
]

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


def plot_pareto_front(result: Any, thesis: dict[str, Any] | None = None, ax: Any = None) -> Any:
    """Plot an optimization front with its Sets 1-3 and, optionally, the thesis's sets (Fig. 5.4).

    Parameters
    ----------
    result : OptimizationResult
        The front (``result.F``) and its chosen sets.
    thesis : dict, optional
        ``summary()["thesis_sets"]``: the thesis's sets as avglove evaluates them
        (filled) and as tabulated (hollow).
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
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
        ax.plot(F[i, 0], F[i, 1], markers[name], color="C0", ms=8, label=f"avglove {name.replace('set', 'Set ')}")
    if thesis:
        for name, entry in thesis.items():
            ev, tab = entry["avglove"], entry["tabulated"]
            ax.plot(ev["T_pw"], ev["T_fw"], markers[name], color="C3", ms=8,
                    label=f"thesis {name.replace('set', 'Set ')} (evaluated)")
            ax.plot(tab["T_pw"], tab["T_fw"], markers[name], mfc="none", color="C3", ms=11,
                    label=f"thesis {name.replace('set', 'Set ')} (tabulated)")
    bands = result.bands
    ax.set_title(f"Pareto front, {result.range_name} range (bands {bands[0]}-{bands[-1]}), cf. Fig. 5.4")
    ax.set_xlabel("relative weighted palm transmissibility T_pw (-)")
    ax.set_ylabel("relative weighted finger transmissibility T_fw (-)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncols=2)
    return fig


def plot_relative_comparison(curves: dict[str, Any], *, band_hz: tuple[float, float] | None = None,
                             title: str = "") -> Any:
    """Plot relative palm and finger transmissibility of several gloves (Figs. 5.5-5.7).

    Parameters
    ----------
    curves : dict of str to TransmissibilityResult
        One unbatched result per label, on the same frequencies.
    band_hz : (float, float), optional
        A frequency range to shade (the optimization range).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for panel, site in zip(axes, ("finger", "palm")):
        for label, result in curves.items():
            panel.semilogx(result.frequency_hz, result.site(site).relative, label=label)
        if band_hz is not None:
            panel.axvspan(*band_hz, color="0.9", zorder=0, label="optimization range")
        panel.axhline(1.0, color="0.5", lw=0.8, ls=":")
        panel.set_xlabel("frequency f (Hz)")
        panel.set_ylabel(f"relative {site} transmissibility T_{site[0]} (-)")
        panel.set_title(f"({'a' if site == 'finger' else 'b'}) {site}")
        panel.grid(True, which="both", alpha=0.3)
        panel.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return fig


def save_figure(fig: Any, path: Any, dpi: int = 120) -> Any:
    """Save a figure atomically as PNG and close it; return the path."""
    import io

    import matplotlib.pyplot as plt

    from .results import atomic_write_bytes

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    plt.close(fig)
    return atomic_write_bytes(path, buffer.getvalue())


def plot_random_transmissibility(result: Any) -> Any:
    """Fig. 3.2, model side: relative transmissibility from random excitation and analytical.

    Parameters
    ----------
    result : RandomTransmissibility

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    s = result.settings
    for panel, site, letter in zip(axes, ("palm", "finger"), "ab"):
        r = result.site(site)
        panel.semilogx(result.frequency_hz, r.estimated, color="C1", lw=2.5, alpha=0.6,
                       label=f"random excitation, H1 ({s.get('duration_s', 0):.0f} s, {s.get('n_averages', 0)} avg.)")
        panel.semilogx(result.frequency_hz, r.analytical, color="k", lw=1.0, ls="--", label="analytical")
        panel.set_xlabel("frequency f (Hz)")
        panel.set_ylabel(f"relative {site} transmissibility T_{site[0]} (-)")
        panel.set_title(f"({letter}) {site}")
        panel.grid(True, which="both", alpha=0.3)
        panel.legend(fontsize=8)
    fig.suptitle("Relative transmissibility of the gel glove, random base excitation (cf. Fig. 3.2)")
    return fig


def plot_measured_overlay(comparison: Any) -> Any:
    """Measured against model transmissibility, one panel per measured column (Fig. 3.2 style)."""
    import matplotlib.pyplot as plt

    names = list(comparison.comparisons)
    fig, axes = plt.subplots(1, len(names), figsize=(5 * len(names), 4), constrained_layout=True, squeeze=False)
    for panel, name in zip(axes[0], names):
        c = comparison.comparisons[name]
        panel.semilogx(comparison.frequency_hz, c.measured, "o", ms=3, color="C3", label="measured")
        panel.semilogx(comparison.frequency_hz, c.model, color="C0", label="model")
        panel.set_xlabel("frequency f (Hz)")
        panel.set_ylabel(f"{name.replace('_', ' ')} transmissibility (-)")
        panel.set_title(f"{name}: r.m.s. error {20 * c.rms_log10_error:.2f} dB")
        panel.grid(True, which="both", alpha=0.3)
        panel.legend(fontsize=8)
    fig.suptitle("Model against measurement (cf. Fig. 3.2)")
    return fig


def plot_measured_errors(comparison: Any) -> Any:
    """Largest relative deviation of model from measurement in each one-third-octave band."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    names = list(comparison.comparisons)
    width = 0.8 / max(len(names), 1)
    for k, name in enumerate(names):
        c = comparison.comparisons[name]
        ax.bar(c.bands + (k - (len(names) - 1) / 2) * width, 100 * c.band_max_deviation, width, label=name)
    ax.set_xlabel("one-third-octave band number n (centre 10^(n/10) Hz)")
    ax.set_ylabel("largest |measured / model - 1| in the band (%)")
    ax.set_title("Deviation of the model from the measurement, per band")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    return fig
