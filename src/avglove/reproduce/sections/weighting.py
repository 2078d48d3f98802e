"""Fig. 5.8: the hand-arm frequency weighting W_h, the filter formula against ISO 5349-1 Table A.2."""

from __future__ import annotations

import numpy as np

from ...metrics.weighting import band_centre_hz, nominal_band_centre_hz, wh_weighting
from ...plotting import plot_curves
from ..context import Context, Section

F_RANGE_HZ = (1.0, 5000.0)
"""The frequency range of Fig. 5.8 (Hz)."""
EXACT = 1e-12
"""The model tolerance of W_h: the filter in closed form, to rounding."""


FIGURES = ("fig_5_8_wh",)
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def section(context: Context) -> Section:
    """W_h from the ISO 8041 filter, drawn with Table A.2 and compared band by band.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section

    Examples
    --------
    >>> import tempfile
    >>> from avglove.reproduce.context import Context, Settings
    >>> context = Context(tempfile.mkdtemp(), Settings.quick_run())
    >>> s = section(context)
    >>> len(s.comparison.rows), s.comparison.rows[0]['source']
    (24, 'ISO 5349-1')
    """
    s = context.section("weighting")
    s.heading("Frequency weighting W_h (Fig. 5.8)")
    table_a2 = {int(k): v for k, v in context.values["iso_5349_1_table_A2_Wh"].items()}
    f_w = np.geomspace(*F_RANGE_HZ, context.settings.n_frequencies)
    bands = np.array(sorted(table_a2))
    s.figure(
        "fig_5_8_wh",
        plot_curves(
            [
                {
                    "x": f_w,
                    "lines": {"ISO 8041 filter formula": wh_weighting(f_w)},
                    "points": {"ISO 5349-1 Table A.2": (band_centre_hz(bands), [table_a2[b] for b in bands])},
                    "logx": True,
                    "logy": True,
                    "xlabel": "frequency f (Hz)",
                    "ylabel": "weighting factor W_h (-)",
                    "title": "hand-arm frequency weighting",
                }
            ]
        ),
        "Fig. 5.8: hand-arm frequency weighting W_h as defined in ISO 5349-1:2001, formula and Table A.2.",
        {"frequency_hz": f_w, "W_h": wh_weighting(f_w)},
    )
    for b in bands:
        s.comparison.add(
            "Fig. 5.8 frequency weighting",
            f"W_h band {b} ({band_centre_hz(b):.4g} Hz)",
            table_a2[b],
            float(wh_weighting(band_centre_hz(b))),
            model_tolerance=EXACT,
            alternatives={"the filter at the nominal centre": float(wh_weighting(nominal_band_centre_hz(b)))},
            source="ISO 5349-1",
            note="Table A.2; the ISO 8041 filter at the exact centre 10^(n/10) Hz",
        )
    return s
