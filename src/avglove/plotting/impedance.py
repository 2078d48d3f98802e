"""Driving-point impedance against the ISO 10068 reference range."""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import _finish

__all__ = ["plot_impedance"]


def plot_impedance(results: Any, reference: Any, title: str = "", measured: Any = None) -> Any:
    """Modulus and phase of one or several hands' impedance, the reference range shaded; return the figure.

    Parameters
    ----------
    results : DrivingPoint or sequence of DrivingPoint
        Impedances of single hands (batch shape ``()``), each drawn as one line labelled by its hand.
    reference : ReferenceRange
        The range shaded (:func:`avglove.metrics.impedance.iso10068_range`), its mean dashed.
    title : str, optional
        The figure's title.
    measured : (f_hz, modulus, phase_deg), optional
        Measured points, drawn as markers.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from avglove.metrics.impedance import driving_point, iso10068_range
    >>> fig = plot_impedance(driving_point("thesis"), iso10068_range("z_h"))
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['|Z| (N s/m)', 'phase of Z (deg)']
    """
    import matplotlib.pyplot as plt

    lines = [results] if hasattr(results, "Z") else list(results)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True, constrained_layout=True)
    f = reference.frequency_hz
    label = f"ISO 10068 range, {reference.axis}"
    top.fill_between(f, reference.modulus_lower, reference.modulus_upper, color="0.85", label=label)
    top.plot(f, reference.modulus_mean, "k--", lw=1, label="ISO 10068 mean")
    bottom.fill_between(f, reference.phase_lower_deg, reference.phase_upper_deg, color="0.85", label=label)
    bottom.plot(f, reference.phase_mean_deg, "k--", lw=1, label="ISO 10068 mean")
    for result in lines:
        name = f"{result.hand.name} ({result.hand.axis})"
        top.plot(result.frequency_hz, result.modulus, marker=".", label=name)
        bottom.plot(result.frequency_hz, result.phase_deg, marker=".", label=name)
    if measured is not None:
        f_m, modulus, phase = measured
        top.plot(f_m, modulus, "ko", ms=4, mfc="none", label="measured")
        bottom.plot(f_m, phase, "ko", ms=4, mfc="none", label="measured")
    top.set_xscale("log")
    top.set_yscale("log")
    bottom.set_ylim(min(-90.0, float(np.min(reference.phase_lower_deg))), 90.0)
    _finish(top, "", "|Z| (N s/m)", title or "Driving-point impedance")
    _finish(bottom, "frequency (Hz)", "phase of Z (deg)", "")
    bottom.get_legend().remove()  # the top panel's legend names every line
    return fig
