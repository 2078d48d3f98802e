"""Figures of avglove results. Every function returns the matplotlib figure.

matplotlib is imported only when a figure is drawn; scripts and tests select a
non-GUI backend (``MPLBACKEND=Agg``) as usual.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .core.parameters import parameter_unit

__all__ = [
    "plot_transmissibility",
    "plot_pareto_front",
    "plot_relative_comparison",
    "plot_random_transmissibility",
    "plot_measured_overlay",
    "plot_measured_errors",
    "plot_time_histories",
    "plot_sweeps",
    "plot_damping",
    "plot_curves",
    "plot_absorber",
    "plot_attractors",
    "save_figure",
    "CI95_Z",
]

CI95_Z = 1.96
"""Standard deviations of a two-sided 95% interval of a normal error (the measured points' error bars)."""

_YLABEL = {
    "relative": "relative transmissibility T (-)",
    "gloved": "transmissibility with glove t (-)",
    "ungloved": "transmissibility without glove t (-)",
}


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

    from .files import atomic_write_bytes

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


def plot_measured_overlay(comparison: Any) -> Any:
    """Measured against model transmissibility, one panel per measured column (Fig. 3.2 style).

    Parameters
    ----------
    comparison : MeasuredComparison
        Measured columns against the model (:func:`~avglove.studies.measured.compare_measured`).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> from avglove.studies.measured import compare_measured
    >>> f = np.geomspace(25.0, 500.0, 30)
    >>> measured = {"palm_relative": 1.05 * transmissibility(GEL_GLOVE, f).palm.relative}
    >>> fig = plot_measured_overlay(compare_measured(GEL_GLOVE, f, measured))
    >>> len(fig.axes)
    1
    """
    import matplotlib.pyplot as plt

    names = list(comparison.comparisons)
    fig, axes = plt.subplots(
        1, len(names), figsize=(5 * len(names), 4), constrained_layout=True, squeeze=False
    )
    for panel, name in zip(axes[0], names):
        c = comparison.comparisons[name]
        panel.semilogx(comparison.frequency_hz, c.measured, "o", ms=3, color="C3", label="measured")
        panel.semilogx(comparison.frequency_hz, c.model, color="C0", label="model")
        _finish(
            panel,
            "frequency f (Hz)",
            f"{name.replace('_', ' ')} transmissibility (-)",
            f"{name}: r.m.s. error {20 * c.rms_log10_error:.2f} dB",
            8,
        )
    fig.suptitle("Model against measurement (cf. Fig. 3.2)")
    return fig


def plot_measured_errors(comparison: Any) -> Any:
    """Largest relative deviation of model from measurement in each one-third-octave band.

    Parameters
    ----------
    comparison : MeasuredComparison
        Measured columns against the model (:func:`~avglove.studies.measured.compare_measured`).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> from avglove.studies.measured import compare_measured
    >>> f = np.geomspace(25.0, 500.0, 30)
    >>> measured = {"palm_relative": 1.05 * transmissibility(GEL_GLOVE, f).palm.relative}
    >>> fig = plot_measured_errors(compare_measured(GEL_GLOVE, f, measured))
    >>> len(fig.axes)
    1
    """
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


def tidy_log_axes(ax: Any) -> None:
    """Label logarithmic axes with plain numbers (1, 10, 100; and 2, 5 between when under 2.5 decades)."""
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


def plot_time_histories(checks: dict[str, Any], title: str = "") -> Any:
    """Numerical against analytical time histories, one panel per ``(label: (check, dof))`` entry.

    Parameters
    ----------
    checks : dict of str to (TimeDomainCheck, str)
        Per panel label, a check (:func:`~avglove.solvers.time.time_domain_check`) and the DOF drawn.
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
    >>> from avglove import GEL_GLOVE, GLOVED, time_domain_check
    >>> check = time_domain_check(GLOVED.assemble(GEL_GLOVE), 40.0, n_periods=1)
    >>> len(plot_time_histories({"(a) palm": (check, "z_p")}).axes) >= 1
    True
    """
    fig, axes = _panels(len(checks), ncols=2, size=(5.0, 3.2))
    for panel, (label, (check, dof)) in zip(axes, checks.items()):
        numerical, analytical = check.dof(dof)
        panel.plot(check.t_s, analytical, color="C0", lw=2.5, alpha=0.5, label="analytical (Eq. 3.15/3.16)")
        panel.plot(
            check.t_s, numerical, "k--", lw=1.0, label=f"numerical ({check.method}, tol {check.rtol:g})"
        )
        panel.set_xlabel("time t (s)")
        panel.set_ylabel(f"{dof} (m)")
        panel.set_title(f"{label}: max error {check.relative_error(dof):.1e} of amplitude", fontsize=9)
        panel.grid(True, alpha=0.3)
        panel.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=2, frameon=False)
    if title:
        fig.suptitle(title)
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


def plot_absorber(curves: dict[str, Any], responses: dict[float, Any] | None = None, title: str = "") -> Any:
    """Relative palm and finger transmissibility with and without an absorber and, for a nonlinear
    absorber, the balanced absorber amplitude against frequency at each excitation level.

    ``responses`` maps each base amplitude ``Z_0`` (m) to a
    :class:`~avglove.solvers.nonlinear.BalancedResponse` (or an
    :class:`~avglove.solvers.nonlinear.HBBranch`): stable points solid,
    unstable ones dashed, folds marked.

    Parameters
    ----------
    curves : dict of str to TransmissibilityResult
        Unbatched results on the same frequencies, by label.
    responses : dict of float to BalancedResponse, optional
        The nonlinear absorber's balanced response per base amplitude ``Z_0`` (m): a third panel.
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
    >>> from avglove import GEL_GLOVE, GLOVED, transmissibility
    >>> from avglove.core.absorber import AbsorberParameters, with_absorber
    >>> f = np.geomspace(1.0, 100.0, 50)
    >>> values = {**GEL_GLOVE.as_dict(), **AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.1).as_dict()}
    >>> fig = plot_absorber({"glove": transmissibility(GEL_GLOVE, f),
    ...                      "glove + absorber": transmissibility(values, f, model=with_absorber(GLOVED))})
    >>> len(fig.axes)
    2
    """
    import matplotlib.pyplot as plt

    n = 3 if responses else 2
    fig, axes = plt.subplots(1, n, figsize=(5 * n, 4), constrained_layout=True)
    for panel, site, letter in zip(axes, ("palm", "finger"), "ab"):
        for label, result in curves.items():
            panel.semilogx(result.frequency_hz, result.site(site).relative, label=label)
        panel.axhline(1.0, color="0.5", lw=0.8, ls=":")
        _finish(
            panel,
            "frequency f (Hz)",
            f"relative {site} transmissibility T_{site[0]} (-)",
            f"({letter}) {site}",
        )
    if responses:
        panel = axes[2]
        for k, (level, response) in enumerate(responses.items()):
            colour = f"C{k}"
            for j, branch in enumerate(getattr(response, "branches", (response,))):
                f, a = branch.frequency_hz, branch.amplitude("z_a") / level
                stable = branch.stable if branch.stable is not None else np.ones(f.size, dtype=bool)
                panel.plot(
                    f,
                    np.where(stable, a, np.nan),
                    color=colour,
                    label=f"Z_0 = {level:g} m" if j == 0 else None,
                )
                # an unstable run is drawn with its stable neighbours, so that the curve stays joined
                joined = ~stable | np.r_[False, ~stable[:-1]] | np.r_[~stable[1:], False]
                panel.plot(f, np.where(joined, a, np.nan), color=colour, ls="--", lw=1.0)
                if len(branch.folds):
                    panel.plot(f[branch.folds], a[branch.folds], "kx")
        _finish(
            panel,
            "frequency f (Hz)",
            "absorber amplitude |z_a| / Z_0 (-)",
            "(c) nonlinear absorber (dashed: unstable; x: folds)",
        )
    fig.suptitle(title or "Vibration absorber on the steering wheel")
    return fig


_ATTRACTOR_STYLE = {
    "balanced, reached": {"marker": "o", "color": "C0"},
    "balanced, reached by none": {"marker": "o", "color": "C0", "mfc": "none"},
    "1/k subharmonic": {"marker": "^", "color": "C3"},
    "period-1, broken symmetry": {"marker": "s", "color": "C2"},
    "period-1, on no followed branch": {"marker": "D", "color": "C1"},
    "not periodic": {"marker": "x", "color": "C2"},
}


def plot_attractors(levels: dict[str, Any], title: str = "") -> Any:
    """Every band's stable responses at one level: each attractor's palm and finger value per band.

    Per band centre, each attractor of a
    :class:`~avglove.metrics.balanced.LevelTransmissibility` is a marker at its
    transmissibility relative to the bare hand at that band: circles for
    stable balanced solutions (filled where a start of the basin check
    reached them, open where none did), triangles for subharmonics, crosses
    for responses that did not repeat; a vertical bar joins a band's
    smallest and largest, the spread that history decides.

    Parameters
    ----------
    levels : dict of str to LevelTransmissibility
        One panel pair per entry (e.g. a range at a level), by label.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure: a row of (palm, finger) panels per entry.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> from avglove.core.absorber import AbsorberParameters, with_absorber
    >>> from avglove.metrics.balanced import level_transmissibility
    >>> a = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.05, k_nl=1e8)
    >>> level = level_transmissibility({**GEL_GLOVE.as_dict(), **a.as_dict()}, (12, 13), 0.005,
    ...                                with_absorber(GLOVED, "nltva"), starts=2)
    >>> len(plot_attractors({"bands 12-13, 5 mm": level}).axes)
    2
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(
        len(levels), 2, figsize=(10, 3.6 * len(levels)), constrained_layout=True, squeeze=False
    )
    for row, (label, level) in zip(axes, levels.items()):
        for panel, site in zip(row, ("palm", "finger")):
            for i, f in enumerate(level.frequency_hz):
                bare = float(level.bare[site][i])
                values = [a.value[site] / bare for a in level.attractors[i]]
                panel.plot([f, f], [min(values), max(values)], color="0.6", lw=1.0)
                for a, v in zip(level.attractors[i], values):
                    panel.plot([f], [v], ls="none", ms=6, **_ATTRACTOR_STYLE[a.description])
            panel.set_xscale("log")
            panel.axhline(1.0, color="0.5", lw=0.8, ls=":")
            kinds = {a.description for band in level.attractors for a in band}
            handles = [
                plt.Line2D([], [], ls="none", label=k, **style)
                for k, style in _ATTRACTOR_STYLE.items()
                if k in kinds
            ]
            panel.legend(handles=handles, fontsize=7)
            panel.set_xlabel("band centre f (Hz)")
            panel.set_ylabel(f"band {site} value relative to the bare hand (-)")
            panel.set_title(f"{label}: {site}")
            panel.grid(True, which="both", alpha=0.3)
            tidy_log_axes(panel)
    fig.suptitle(title or "Every stable response of each band")
    return fig


def plot_power_shares(panels: list[dict[str, Any]], title: str = "") -> Any:
    """Stacked bars of where the power goes, per band: each panel ``{"band_hz", "power": {group: W}, "title"}``.

    Each bar is one band, split into the groups' shares (%) of the power
    absorbed in that band; the panel's title should give the total.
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


def plot_sobol(results: dict[str, Any], title: str = "") -> Any:
    """Bars of S1 and ST with their 95% intervals, one panel per range and objective.

    ``results`` maps a range name to a :class:`~avglove.studies.sensitivity.SobolResult`.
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
    """A heat map of the total indices ST: variables against range and objective."""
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


def plot_fit(fit: Any, title: str = "") -> Any:
    """A glove fit: each measured curve (with its std where given) and the fitted one, and the residuals (%)."""
    m = fit.measurement
    f = m.frequency_hz
    curves = m.curves
    fig, axes = _panels(len(curves) + 1, ncols=len(curves) + 1, size=(4.4, 3.6))
    columns = fit.columns()
    for panel, curve in zip(axes, curves):
        measured = getattr(m, curve)
        std = getattr(m, f"{curve}_std")
        panel.errorbar(
            f,
            measured,
            yerr=None if std is None else CI95_Z * std,
            fmt="o",
            ms=3.5,
            capsize=2,
            label="measured" + ("" if std is None else f" (95%: {CI95_Z:g} std)"),
        )
        panel.semilogx(f, columns[f"{curve}_fitted"], "-", label="fitted")
        panel.axhline(1.0, color="0.5", lw=0.8, ls=":")
        site = "palm" if curve == "T_p" else "finger"
        _finish(
            panel,
            "frequency f (Hz)",
            f"relative {site} transmissibility {curve} (-)",
            f"{site}: measured and fitted",
        )
    panel = axes[len(curves)]
    outliers = (
        {(o["site"], o["frequency_hz"]) for o in fit.outlier_bands()} if fit.goodness is not None else set()
    )
    for curve in curves:
        residual = 100 * (10 ** columns[f"{curve}_residual_log10"] - 1)
        panel.semilogx(f, residual, "o-", ms=3, label=curve)
        site = "palm" if curve == "T_p" else "finger"
        marked = [k for k, fk in enumerate(f) if (site, float(fk)) in outliers]
        if marked:
            panel.plot(f[marked], residual[marked], "o", ms=9, mfc="none", mec="C3", label=f"{curve} outlier")
    panel.axhline(0.0, color="0.3", lw=0.8)
    _finish(
        panel,
        "frequency f (Hz)",
        "fitted / measured - 1 (%)",
        f"residuals (RMS {fit.residual_rms_percent:.2g}%)",
    )
    verdict = ""
    if fit.goodness is not None:
        g = fit.goodness
        verdict = (
            f"\nmodel adequate (p = {g.p_value:.3g})"
            if g.model_adequate
            else f"\nthe model does NOT explain the data (p = {g.p_value:.3g} < {g.alpha:g}): intervals are conditional"
        )
    fig.suptitle((title or "Glove model fitted to the measured transmissibility") + verdict)
    return fig


def plot_prediction(fit: Any, title: str = "") -> Any:
    """The fitted glove on the steering wheel: relative T_p, T_f over 1-1250 Hz with their 95% band and the
    measured points, and T_pw, T_fw per range with their 95% intervals."""
    fig, axes = _panels(3, ncols=3, size=(4.4, 3.6))
    c = fit.curves
    for panel, site, curve in zip(axes, ("palm", "finger"), ("T_p", "T_f")):
        lo, hi = c[f"{site}_ci95"]
        panel.fill_between(c["frequency_hz"], lo, hi, alpha=0.3, label="95% band")
        panel.semilogx(c["frequency_hz"], c[site], label="fitted glove")
        if curve in fit.measurement.curves:
            panel.plot(
                fit.measurement.frequency_hz, getattr(fit.measurement, curve), "o", ms=3, label="measured"
            )
        panel.axhline(1.0, color="0.5", lw=0.8, ls=":")
        _finish(
            panel, "frequency f (Hz)", f"relative {site} transmissibility {curve} (-)", f"{site}, 1-1250 Hz"
        )
    panel = axes[2]
    names = list(fit.performance)
    x = np.arange(len(names))
    for k, key in enumerate(("T_pw", "T_fw")):
        value = np.array([fit.performance[n][key] for n in names])
        ci = np.array([fit.performance[n][f"{key}_ci95"] for n in names])
        # an interval of parameter sets need not hold the best fit's value: the bars stop at it
        panel.errorbar(
            x + (k - 0.5) * 0.2,
            value,
            yerr=np.clip([value - ci[:, 0], ci[:, 1] - value], 0, None),
            fmt="o",
            capsize=3,
            label=key,
        )
    panel.set_xticks(x, names)
    panel.axhline(1.0, color="0.5", lw=0.8, ls=":")
    panel.set_ylabel("relative weighted transmissibility (-)")
    panel.set_title("per range, with 95% intervals", fontsize=10)
    panel.grid(True, alpha=0.3)
    panel.legend(fontsize=7)
    fig.suptitle(title or "The fitted glove on the steering wheel")
    return fig


def plot_model(model: Any, title: str = "") -> Any:
    """A diagram of a model drawn from its data: every DOF a box (name and masses), every link a line
    labelled with its symbols, the ground and the moving base as their own nodes.

    The DOFs are placed in rows by their link distance from the base (the base at the bottom), so a
    base-excited chain reads upwards from the excitation.

    Examples
    --------
    >>> from avglove import GLOVED
    >>> fig = plot_model(GLOVED)
    >>> len(fig.axes)
    1
    """
    import dataclasses

    import matplotlib.pyplot as plt

    from .core.model import BASE, GROUND

    names = [d.name for d in model.dofs]
    masses = {d.name: " + ".join(d.mass) for d in model.dofs}
    ends = [(link.a, link.b) for link in model.links]
    level = {BASE: 0}
    frontier = [BASE]
    while frontier:
        nxt = []
        for node in frontier:
            for a, b in ends:
                for here, there in ((a, b), (b, a)):
                    if here == node and there not in level and there != GROUND:
                        level[there] = level[node] + 1
                        nxt.append(there)
        frontier = nxt
    top = max(level.values(), default=0)
    for n in names:
        level.setdefault(n, top + 1)
    top = max(level.values())
    level[GROUND] = top + 1
    rows: dict[int, list[str]] = {}
    for node in [BASE, *names, GROUND]:
        if node in level and (node in names or any(node in e for e in ends)):
            rows.setdefault(level[node], []).append(node)
    place: dict[str, tuple[float, float]] = {}
    for y in sorted(rows):
        row = rows[y]
        if y > 0:  # order a row by where its neighbours below sit (fewer crossings)

            def below(node: str, y: int = y) -> float:
                xs = [
                    place[o][0]
                    for a, b in ends
                    for here, o in ((a, b), (b, a))
                    if here == node and o in place and place[o][1] < y
                ]
                return float(np.mean(xs)) if xs else 0.5

            row = sorted(row, key=below)
        for i, node in enumerate(row):
            place[node] = ((i + 1) / (len(row) + 1), y)
    width, height = 7.5, 1.2 + 1.1 * (top + 2)
    span = top + 2.2  # the y range drawn
    fig, ax = plt.subplots(figsize=(width, height), constrained_layout=True)
    pairs: dict[frozenset[str], list[int]] = {}
    for i, (a, b) in enumerate(ends):
        pairs.setdefault(frozenset((a, b)), []).append(i)
    for link, (a, b) in zip(model.links, ends):
        (xa, ya), (xb, yb) = place[a], place[b]
        group = pairs[frozenset((a, b))]
        # links between the same two ends side by side: offsets across the line, in inches
        shift = (group.index(model.links.index(link)) - (len(group) - 1) / 2) * 0.16
        px, py = (xb - xa) * width, (yb - ya) * height / span
        length = float(np.hypot(px, py)) or 1.0
        dx, dy = -py / length * shift / width, px / length * shift * span / height
        kind = type(link).__name__
        style = {"SpringDamper": "-", "Inerter": "--", "CubicSpring": ":"}.get(kind, "-")
        ax.plot([xa + dx, xb + dx], [ya + dy, yb + dy], style, color="0.35", lw=1.4, zorder=1)
        # every coefficient field of the link (k and c, an inertance, a cubic stiffness), its ends left out
        symbols = ", ".join(
            " + ".join(getattr(link, f.name))
            for f in dataclasses.fields(link)
            if f.name not in ("a", "b") and getattr(link, f.name)
        )
        t = 0.5 if len(group) == 1 else 0.35 + 0.3 * group.index(model.links.index(link)) / (len(group) - 1)
        ax.text(
            xa + dx + t * (xb - xa),
            ya + dy + t * (yb - ya),
            symbols,
            fontsize=7.5,
            ha="center",
            va="center",
            zorder=3,
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.9},
        )
    for node, (x, y) in place.items():
        if node in names:
            text, face = f"{node}\n{masses[node]}", "#dbe8f5"
        else:
            text, face = ("moving base z(t)" if node == BASE else "ground"), "#eeeeee"
        ax.text(
            x,
            y,
            text,
            ha="center",
            va="center",
            fontsize=8,
            zorder=4,
            bbox={"boxstyle": "round,pad=0.35", "fc": face, "ec": "0.3"},
        )
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.6, top + 1.6)
    ax.axis("off")
    ax.set_title(
        title
        or f"{model.name} model: {len(names)} DOF, {len(model.links)} links "
        "(solid: spring-damper, dashed: inerter, dotted: cubic spring)",
        fontsize=9,
    )
    return fig
