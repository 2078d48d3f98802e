"""Model against measurement: overlays, errors, a fitted glove and its prediction."""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import CI95_Z, _finish, _panels

__all__ = ["plot_measured_overlay", "plot_measured_errors", "plot_fit", "plot_prediction"]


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


def plot_fit(fit: Any, title: str = "") -> Any:
    """A glove fit: each measured curve (with its std where given) and the fitted one, and the residuals (%).

    Parameters
    ----------
    fit : GloveFit
        The result of :func:`~avglove.studies.fit.fit_glove`.
    title : str, optional
        The figure's title (a default is given).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE
    >>> from avglove.metrics.weighting import band_centre_hz
    >>> from avglove.studies.fit import fit_glove, synthetic_measurement
    >>> data = synthetic_measurement(GEL_GLOVE.replace(k_6=3e5), band_centre_hz(np.arange(14, 32)), rng=2)
    >>> fit = fit_glove(data, params=["k_6", "c_6"], starts=2, predict=False)
    >>> len(plot_fit(fit).axes)
    3
    """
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
    measured points, and T_pw, T_fw per range with their 95% intervals.

    Parameters
    ----------
    fit : GloveFit
        The result of :func:`~avglove.studies.fit.fit_glove` with its prediction.
    title : str, optional
        The figure's title (a default is given).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE
    >>> from avglove.metrics.weighting import band_centre_hz
    >>> from avglove.studies.fit import fit_glove, synthetic_measurement
    >>> data = synthetic_measurement(GEL_GLOVE.replace(k_6=3e5), band_centre_hz(np.arange(14, 32)), rng=2)
    >>> fit = fit_glove(data, params=["k_6", "c_6"], starts=2)
    >>> len(plot_prediction(fit).axes)
    3
    """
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
