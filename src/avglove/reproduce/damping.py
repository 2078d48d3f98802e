"""Figs. 4.6-4.7: relative transmissibility at f_A and f_I against each damping coefficient."""

from __future__ import annotations

import numpy as np

from ..plotting import plot_damping
from ..studies import claims as thesis_claims
from ..studies.parametric import DAMPING_RANGE_N_S_M, damping_study
from .context import Context, Section

PARAMETERS = ("c_4", "c_6", "c_7")
"""The damping coefficients of panels (a)-(c)."""


def section(context: Context) -> Section:
    """Each damping coefficient swept at the finger's and the palm's f_A and f_I, with its minima and crossings.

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
    >>> s.facts['finger_f_A_hz'], s.facts['finger_f_I_hz']
    (286.6, 350.0)
    """
    s = context.section("damping")
    s.heading("Damping study (Figs. 4.6-4.7)")
    grid = np.geomspace(*DAMPING_RANGE_N_S_M, context.settings.damping_points)
    named = []
    letters = "abc"
    for site, number in (("finger", "4.6"), ("palm", "4.7")):
        studies = [damping_study(p, site, grid) for p in PARAMETERS]
        data = {"damping_N_s_m": grid}
        for d in studies:
            data[f"{d.parameter}_T_{site}_at_f_A"], data[f"{d.parameter}_T_{site}_at_f_I"] = d.T_A, d.T_I
            named.append(
                [
                    site,
                    d.parameter,
                    "-" if d.minima["f_A"] is None else d.minima["f_A"],
                    "-" if d.minima["f_I"] is None else d.minima["f_I"],
                    ", ".join(f"{c:.4g}" for c in d.crossings) or "none",
                ]
            )
        f_A, f_I = s.fact(f"{site}_f_A_hz", studies[0].f_A_hz), s.fact(f"{site}_f_I_hz", studies[0].f_I_hz)
        panels = ", ".join(f"({letters[i]}) {p}" for i, p in enumerate(PARAMETERS))
        s.figure(
            f"fig_{number.replace('.', '_')}_damping_{site}",
            plot_damping(studies, f"Relative {site} transmissibility at f_A and f_I"),
            f"Fig. {number}: relative {site} transmissibility at f_A = {f_A:g} Hz (amplification) and "
            f"f_I = {f_I:g} Hz (isolation) against {panels}; triangles mark minima, "
            "dotted lines the crossings.",
            data,
        )
    s.table(
        ["site", "damping", "minimum at f_A (N s/m)", "minimum at f_I (N s/m)", "crossings T(f_A) = T(f_I)"],
        named,
        caption="The numbers the text names: c_6* (finger minimum), c_7* (palm minimum), c_4* "
        "(where the finger's f_A curve crosses below the f_I curve, and back). '-' is no interior minimum.",
    )
    thesis_claims.damping_claims(s.claims)
    return s
