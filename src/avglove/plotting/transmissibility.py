"""Transmissibility curves: gloved, ungloved and relative, parameter sweeps, the damping study, random
excitation and panels of named curves."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.parameters import parameter_unit
from .base import _YLABEL, _finish, _log_inset, _panels, tidy_log_axes

__all__ = [
    "plot_transmissibility",
    "plot_relative_comparison",
    "plot_random_transmissibility",
    "plot_sweeps",
    "plot_damping",
    "plot_curves",
]


def plot_transmissibility(
    result: Any,
    kind: str = "relative",
    ax: Any = None,
    *,
    logx: bool = False,
    logy: bool = False,
    label: str | None = None,
) -> Any:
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
        tidy_log_axes(axis)
        if label is not None:
            axis.legend()
    return fig


def plot_relative_comparison(
    curves: dict[str, Any], *, band_hz: tuple[float, float] | None = None, title: str = ""
) -> Any:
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

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> f = np.geomspace(1.0, 1250.0, 100)
    >>> curves = {"gel": transmissibility(GEL_GLOVE, f), "stiffer": transmissibility(GEL_GLOVE.replace(k_6=1e6), f)}
    >>> [ax.get_title() for ax in plot_relative_comparison(curves, band_hz=(200.0, 1250.0)).axes]
    ['(a) finger', '(b) palm']
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for panel, site in zip(axes, ("finger", "palm")):
        for label, result in curves.items():
            panel.semilogx(result.frequency_hz, result.site(site).relative, label=label)
        if band_hz is not None:
            panel.axvspan(*band_hz, color="0.9", zorder=0, label="optimization range")
        panel.axhline(1.0, color="0.5", lw=0.8, ls=":")
        _finish(
            panel,
            "frequency f (Hz)",
            f"relative {site} transmissibility T_{site[0]} (-)",
            f"({'a' if site == 'finger' else 'b'}) {site}",
            8,
        )
    if title:
        fig.suptitle(title)
    return fig


def plot_random_transmissibility(result: Any) -> Any:
    """Fig. 3.2, model side: relative transmissibility from random excitation and analytical.

    Parameters
    ----------
    result : RandomTransmissibility

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE
    >>> from avglove.studies.random_excitation import random_transmissibility
    >>> result = random_transmissibility(GEL_GLOVE, rng=np.random.default_rng(1), duration_s=4.0)
    >>> len(plot_random_transmissibility(result).axes)
    2
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    s = result.settings
    for panel, site, letter in zip(axes, ("palm", "finger"), "ab"):
        r = result.site(site)
        panel.semilogx(
            result.frequency_hz,
            r.estimated,
            color="C1",
            lw=2.5,
            alpha=0.6,
            label=f"random excitation, H1 ({s.get('duration_s', 0):.0f} s, {s.get('n_averages', 0)} avg.)",
        )
        panel.semilogx(result.frequency_hz, r.analytical, color="k", lw=1.0, ls="--", label="analytical")
        _finish(
            panel,
            "frequency f (Hz)",
            f"relative {site} transmissibility T_{site[0]} (-)",
            f"({letter}) {site}",
            8,
        )
    fig.suptitle("Relative transmissibility of the gel glove, random base excitation (cf. Fig. 3.2)")
    return fig


def plot_sweeps(
    sweeps: list[Any],
    site: str | list[str] | tuple[str, ...],
    kind: str,
    *,
    logx: bool = False,
    logy: bool = False,
    reference: bool = False,
    title: str = "",
    log_inset: bool = False,
) -> Any:
    """One panel per :class:`SweepResult`: ``kind`` transmissibility at ``site`` for each value.

    ``site`` is one site for every panel, or one per panel. The swept values are ordered, so their curves
    take sequential colours (viridis, dark for the smallest value).

    Parameters
    ----------
    sweeps : list of SweepResult
        One sweep per panel (:func:`~avglove.studies.parametric.sweep`).
    site : str or sequence of str
        ``"palm"`` or ``"finger"``, or one per panel.
    kind : {"ungloved", "gloved", "relative"}
        Which transmissibility.
    logx, logy : bool
        Logarithmic axes.
    reference : bool
        Also draw the ungloved curve.
    title : str
        Figure title.
    log_inset : bool
        Beside linear axes, an inset of each panel's curves on a logarithmic frequency axis (where the
        linear axis squeezes them into its first few hertz), the legend below it.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from avglove.studies.parametric import sweep
    >>> fig = plot_sweeps([sweep("k_7", [1e5, 1e6], np.geomspace(1.0, 500.0, 50))], "palm", "relative")
    >>> len(fig.axes) >= 1
    True
    """
    import matplotlib

    fig, axes = _panels(len(sweeps))
    sites = [site] * len(sweeps) if isinstance(site, str) else list(site)
    for letter, panel, result, site in zip("abcdefghij", axes, sweeps, sites):
        curves = getattr(result.site(site), kind)
        unit = parameter_unit(result.names[0])
        order = np.argsort(np.argsort(result.values))
        colours = matplotlib.colormaps["viridis"](np.linspace(0.0, 0.85, max(len(result.values), 2)))
        for rank, value, row in zip(order, result.values, curves):
            panel.plot(
                result.frequency_hz,
                row,
                lw=1.2,
                color=colours[rank],
                label=f"{result.label} = {value:.4g} {unit}",
            )
        if reference:
            panel.plot(
                result.frequency_hz, result.site(site).ungloved[0], "k--", lw=1.2, label="without glove"
            )
        panel.set_xscale("log" if logx else "linear")
        panel.set_yscale("log" if logy else "linear")
        ylabel = (
            f"{site} transmissibility t (-)"
            if reference
            else _YLABEL[kind].replace("transmissibility", f"{site} transmissibility")
        )
        _finish(panel, "frequency f (Hz)", ylabel, f"({letter}) varying {result.label}", 6.5)
        if log_inset and not logx:
            _log_inset(panel)
    if title:
        fig.suptitle(title)
    return fig


def plot_damping(studies: list[Any], title: str = "") -> Any:
    """Figs. 4.6-4.7: relative transmissibility at ``f_A`` and ``f_I`` against damping, one panel each.

    Parameters
    ----------
    studies : list of DampingStudy
        One study per damping coefficient (:func:`~avglove.studies.parametric.damping_study`).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from avglove.studies.parametric import damping_study
    >>> fig = plot_damping([damping_study("c_6", "finger", np.geomspace(1.0, 1e3, 20))])
    >>> len(fig.axes) >= 1
    True
    """
    fig, axes = _panels(len(studies))
    for letter, panel, d in zip("abcdef", axes, studies):
        panel.semilogx(d.values, d.T_A, color="C3", label=f"f_A = {d.f_A_hz:g} Hz (amplification)")
        panel.semilogx(d.values, d.T_I, color="C0", label=f"f_I = {d.f_I_hz:g} Hz (isolation)")
        for key, value in d.minima.items():
            if value is not None:
                T = d.T_A if key == "f_A" else d.T_I
                panel.plot(value, T.min(), "v", color="C3" if key == "f_A" else "C0")
        for crossing in d.crossings:
            panel.axvline(crossing, color="0.5", ls=":", lw=1)
        _finish(
            panel,
            f"damping {d.parameter} (N s/m)",
            f"relative {d.site} transmissibility T_{d.site[0]} (-)",
            f"({letter}) varying {d.parameter}",
        )
    if title:
        fig.suptitle(title)
    return fig


def plot_curves(panels: list[dict[str, Any]], title: str = "") -> Any:
    """Generic line panels: each ``{"x", "lines": {label: y}, "xlabel", "ylabel", "title", "logx", "logy"}``.

    ``"colormap"`` (a matplotlib name) colours ordered lines sequentially; ``"styles"`` sets per-line styles.

    Parameters
    ----------
    panels : list of dict
        One dict per panel, as above; ``"points": {label: (x, y)}`` adds markers.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> x = np.linspace(1.0, 10.0, 5)
    >>> fig = plot_curves([{"x": x, "lines": {"x^2": x**2}, "xlabel": "x", "ylabel": "y", "title": "(a)"}])
    >>> fig.axes[0].get_title()
    '(a)'
    """
    import matplotlib

    fig, axes = _panels(len(panels), ncols=min(3, len(panels)))
    for panel, spec in zip(axes, panels):
        colours = (
            matplotlib.colormaps[spec["colormap"]](np.linspace(0.05, 0.85, len(spec["lines"])))
            if "colormap" in spec
            else [None] * len(spec["lines"])
        )
        for (label, y), colour in zip(spec["lines"].items(), colours):
            style = {
                **({"color": colour} if colour is not None else {}),
                **spec.get("styles", {}).get(label, {}),
            }
            panel.plot(spec["x"], y, label=label, **style)
        for label, (x, y) in spec.get("points", {}).items():
            panel.plot(x, y, "o", ms=4, mfc="none", label=label)
        panel.set_xscale("log" if spec.get("logx") else "linear")
        panel.set_yscale("log" if spec.get("logy") else "linear")
        _finish(panel, spec["xlabel"], spec["ylabel"], spec.get("title", ""))
    if title:
        fig.suptitle(title)
    return fig
