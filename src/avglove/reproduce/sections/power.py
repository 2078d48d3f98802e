"""Beyond the thesis: where the vibration power goes, and gloves optimized for it (VPA)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...core.handarm import GLOVED, UNGLOVED
from ...core.parameters import GEL_GLOVE
from ...metrics.power import (
    BALANCE_RTOL,
    DEFAULT_GROUPS,
    FLAT_BAND_RMS_M_S2,
    damper_power,
    power_conventions,
    vibration_power,
    vpa_transmissibility,
)
from ...metrics.transmissibility import weighted_transmissibility
from ...metrics.weighting import RANGES, band_centre_hz, nominal_band_centre_hz
from ...plotting import plot_power_shares
from ...report import compact
from ..context import Context, Section

BANDS = (6, 31)
"""The one-third-octave bands of the power figure and table."""
HAND = ("fingers", "palm", "arm", "glove")
"""The groups of the hand-arm system and the glove, in the figure's order."""


FIGURES = ("fig_vpa_shares",)
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def _shares(s: Section, runs: dict[str, dict[int, Any]], seed: int) -> None:
    """The power each group absorbs, per band, for the bare hand, the gel glove and each range's Set 2."""
    f = band_centre_hz(np.arange(BANDS[0], BANDS[1] + 1))
    gloves = {
        "bare hand": None,
        "gel glove": GEL_GLOVE,
        **{f"Set 2, {name} range": runs[name][seed].set_design("set2") for name in RANGES},
    }
    panels, rows = [], []
    data: dict[str, np.ndarray] = {"band_hz": f}
    for label, params in gloves.items():
        values = (GEL_GLOVE if params is None else params).as_dict()
        power = damper_power(values, f, UNGLOVED if params is None else GLOVED)
        groups = {
            name: 2 * power.of(symbols)[0]
            for name, symbols in DEFAULT_GROUPS.items()
            if power.of(symbols) is not None
        }
        total = 2 * power.input[0]
        for name, p in groups.items():
            data[f"{label}: {name} (W)"] = p
        absorbed = {g: groups[g] for g in HAND if g in groups}
        panels.append(
            {
                "band_hz": f,
                "power": absorbed,
                "title": f"{label}: {np.sum(list(absorbed.values())):.3g} W in the hand-arm"
                + (" and glove" if "glove" in absorbed else ""),
            }
        )
        rows.append(
            [
                label,
                f"{np.sum(total):.4g}",
                f"{100 * np.sum(groups['pad']) / np.sum(total):.1f}%",
                *(f"{np.sum(groups[g]):.3g}" if g in groups else "-" for g in HAND),
            ]
        )
    lo, hi = (nominal_band_centre_hz(b) for b in BANDS)
    s.record({"bands": BANDS, "f_range_hz": (lo, hi)})
    s.figure(
        "fig_vpa_shares",
        plot_power_shares(
            panels, "Where the vibration power absorbed by the hand-arm system and the glove goes, per band"
        ),
        "Share of each band's power absorbed by the fingers, the palm, the arm and the glove (the steering "
        f"column pad's, most of the input, is in the table), {lo:g}-{hi:g} Hz at {FLAT_BAND_RMS_M_S2:g} m/s^2 "
        "rms per band, for the "
        "bare hand, the gel glove and the weighted-transmissibility Set 2 of each range. Data (every group, "
        "the pad's included) in W.",
        data,
    )
    s.table(
        ["hand", "input (W)", "pad's share", "fingers (W)", "palm (W)", "arm (W)", "glove (W)"],
        rows,
        caption=f"Power over bands {BANDS[0]}-{BANDS[1]} ({lo:g}-{hi:g} Hz, flat spectrum): the input, the share "
        "the steering column "
        "pad absorbs, and the power each part of the hand-arm system and the glove absorbs.",
    )


def _vpa_fronts(s: Section, runs: dict[str, dict[int, Any]], vpa_runs: dict[str, Any], settings: Any) -> None:
    """Each range's VPA front against its T_pw, T_fw front: both Sets 2 in both pairs of objectives."""
    compare_rows = []
    for name in RANGES:
        for label, result in (("T_pw, T_fw front", runs[name][settings.seed]), ("VPA front", vpa_runs[name])):
            design = result.set_design("set2")
            w = weighted_transmissibility(design, name)
            t = vpa_transmissibility(vibration_power(design, bands=name), "flat", name)["groups"]
            compare_rows.append(
                [
                    name,
                    f"Set 2 of the {label} ({len(result.F)} points)",
                    w.T_pw,
                    w.T_fw,
                    t["palm"]["transmissibility"],
                    t["fingers"]["transmissibility"],
                ]
            )
        gel = vpa_transmissibility(vibration_power(GEL_GLOVE, bands=name), "flat", name)["groups"]
        w = weighted_transmissibility(GEL_GLOVE, name)
        compare_rows.append(
            [
                name,
                "gel glove",
                w.T_pw,
                w.T_fw,
                gel["palm"]["transmissibility"],
                gel["fingers"]["transmissibility"],
            ]
        )
    s.record({"seed": settings.seed, "neutral_ratio": 1})
    budget = s.nsga2(settings, vpa_runs.values())
    s.results["vpa"] = [
        {"range": r[0], "glove": r[1], "T_pw": r[2], "T_fw": r[3], "palm": r[4], "fingers": r[5]}
        for r in compare_rows
    ]
    s.table(
        ["range", "glove", "T_pw", "T_fw", "VPA palm", "VPA fingers"],
        compare_rows,
        caption=f"optimize --objectives vpa (seed {settings.seed}, {budget}) against the default objectives: each front's Set 2 evaluated in both "
        "pairs of "
        "objectives. VPA columns: gloved over ungloved power of the substructure over the range's bands, "
        "flat spectrum; below 1 the glove lowers the power the substructure absorbs.",
    )


NEEDS = ("optimization",)
"""The sections whose results this one reads (:func:`avglove.reproduce.reproduce` runs them first)."""


def section(context: Context) -> Section:
    """Where the power goes (bare hand, gel glove, each Set 2) and the VPA-optimized gloves.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section
    """
    s = context.section("power")
    optimization = context.results_of("optimization")
    runs, vpa_runs, settings = optimization["runs"], optimization["vpa_runs"], optimization["settings"]
    conventions = power_conventions("flat")
    s.heading("Beyond the thesis: where the vibration power goes")
    s.record({"flat_band_rms_m_s2": FLAT_BAND_RMS_M_S2, "balance_rtol": BALANCE_RTOL})
    s.text(
        "Each damper dissipates the mean power 0.5 c omega^2 |X_a - X_b|^2; the dampers are grouped into "
        + "; ".join(
            f"{name} ({', '.join(symbols)})" for name, symbols in DEFAULT_GROUPS.items() if name != "absorber"
        )
        + f". Unit: {conventions['unit']}. Spectrum: {FLAT_BAND_RMS_M_S2:g} m/s^2 rms in every one-third-octave "
        f"band ('flat'); a band then carries {conventions['band_power'].split(' in W')[0]}. The VPA-based "
        "transmissibility of a substructure is its gloved over its ungloved power over a range's bands (after "
        "Dong et al., Vibration 4(1), 2021). The input power of the base equals the dampers' sum (tested to "
        f"{compact(BALANCE_RTOL)})."
    )
    _shares(s, runs, settings.seed)
    _vpa_fronts(s, runs, vpa_runs, settings)
    return s
