"""Figs. 4.2-4.5: each glove parameter swept one at a time, and the trend boundaries of Sec. 4.2."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.parameters import GEL_GLOVE
from ..plotting import plot_sweeps
from ..report import compact
from ..studies import claims as thesis_claims
from ..studies.parametric import FINGER_SIDE, PALM_SIDE, SPREAD, SWEEP_HZ, sweep
from .context import Context, Section

LOG_MASSES = ("m_g4", "m_g3")
"""The glove masses of Fig. 4.3 (palm, fingers)."""
BOUNDARY_XTOL_HZ = 1e-6
"""The absolute tolerance (Hz) to which Brent's method finds a trend boundary."""
STEP = 1.01
"""The factor up and down on the preset value whose difference is the sensitivity dT/dp."""


def _spread(name: str) -> np.ndarray:
    return np.array(SPREAD) * GEL_GLOVE[name]


def _sweep_data(results: list[Any], site: str, kinds: tuple[str, ...]) -> dict[str, np.ndarray]:
    data: dict[str, np.ndarray] = {"frequency_hz": results[0].frequency_hz}
    for r in results:
        for kind in kinds:
            for value, row in zip(r.values, getattr(r.site(site), kind)):
                data[f"{site}_{kind}_{r.label}={value:.6g}"] = row
    return data


def trend_boundary(name: str, site: str, near_hz: float) -> float:
    """Where raising ``name`` at the preset turns from lowering to raising the relative ``site`` T, near ``near_hz``.

    The zero of the sensitivity ``T(1.01 p) - T(p / 1.01)`` (the preset's trend boundary), bracketed on a grid
    over 0.7-1.3 ``near_hz`` and refined to 1e-6 Hz by Brent's method; NaN where there is none.

    Parameters
    ----------
    name : str
        A glove parameter of Table 4.1.
    site : {"palm", "finger"}
        Whose relative transmissibility.
    near_hz : float
        The thesis's boundary (Hz), the centre of the search.

    Returns
    -------
    float
        The boundary (Hz), or NaN.

    Examples
    --------
    >>> round(trend_boundary("m_g4", "palm", 70.0), 1)
    70.8
    """
    from scipy.optimize import brentq

    pair = GEL_GLOVE[name] * np.array([1 / STEP, STEP])

    def sensitivity(f_hz: Any) -> np.ndarray:
        T = sweep(name, pair, np.atleast_1d(f_hz)).site(site).relative
        return T[1] - T[0]

    grid = np.linspace(0.7 * near_hz, 1.3 * near_hz, 241)
    g = sensitivity(grid)
    idx = np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0)
    if idx.size == 0:
        return float("nan")
    i = int(idx[np.argmin(np.abs(grid[idx] - near_hz))])
    return float(brentq(lambda f: float(sensitivity(f)[0]), grid[i], grid[i + 1], xtol=BOUNDARY_XTOL_HZ))


def _figures(s: Section, palm: list[Any], finger: list[Any], logs: list[Any]) -> None:
    s.figure(
        "fig_4_2_palm_linear",
        plot_sweeps(
            palm,
            "palm",
            "gloved",
            reference=True,
            title="Palm transmissibility with and without glove",
            log_inset=True,
        ),
        "Fig. 4.2: palm transmissibility t_p with and without the glove for each palm-side glove "
        "parameter, linear axes as the thesis draws them; each inset shows the same curves on a logarithmic "
        "frequency axis.",
        _sweep_data(palm, "palm", ("ungloved", "gloved")),
    )
    fig43 = plot_sweeps(
        logs,
        ("palm", "finger"),
        "gloved",
        logx=True,
        logy=True,
        reference=True,
        title="Transmissibility with different glove masses, logarithmic axes",
    )
    data43 = {
        **_sweep_data(logs[:1], "palm", ("ungloved", "gloved")),
        **{
            k: v
            for k, v in _sweep_data(logs[1:], "finger", ("ungloved", "gloved")).items()
            if k != "frequency_hz"
        },
    }
    s.figure(
        "fig_4_3_log_axes",
        fig43,
        "Fig. 4.3: (a) palm and (b) finger transmissibility with and without the glove for different "
        f"glove masses ({LOG_MASSES[0]} at the palm, {LOG_MASSES[1]} at the fingers), logarithmic axes.",
        data43,
    )
    letters = "abcde"
    for number, site, results in (("4.4", "palm", palm), ("4.5", "finger", finger)):
        panels = ", ".join(f"({letters[i]}) {r.label}" for i, r in enumerate(results))
        s.figure(
            f"fig_{number.replace('.', '_')}_{site}_relative",
            plot_sweeps(results, site, "relative", title=f"Relative {site} transmissibility"),
            f"Fig. {number}: relative {site} transmissibility T_{site[0]} for {panels}.",
            _sweep_data(results, site, ("relative",)),
        )


RUN_S = 6.8
"""Its time in a full run (s, one core, measured 2026-12-18): the sections that can start together start
longest first (:func:`avglove.reproduce.reproduce`)."""


def section(context: Context) -> Section:
    """The sweeps of every glove parameter at the palm and the fingers, their claims and trend boundaries.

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
    >>> [round(row['avglove'], 1) for row in s.comparison.rows]
    [63.9, 70.8, 29.5]
    """
    s = context.section("parametric")
    n_f = context.settings.n_frequencies
    s.heading("Parametric study (Figs. 4.2-4.5)")
    s.record({"spread": SPREAD, "f_range_hz": SWEEP_HZ})
    s.text(
        f"Each glove parameter at {', '.join(f'{x:g}' for x in SPREAD)} times its Table 4.1 value, one at a "
        f"time, every other parameter at the preset; {SWEEP_HZ[0]:g}-{SWEEP_HZ[1]:g} Hz."
    )
    # linear axes, but log-spaced points too, so that the 4 Hz resonance is drawn from enough of them
    f_lin = np.union1d(np.linspace(*SWEEP_HZ, n_f), np.geomspace(*SWEEP_HZ, n_f))
    f_log = np.geomspace(*SWEEP_HZ, n_f)
    palm = [sweep(name, _spread(name), f_lin) for name in PALM_SIDE]
    finger = [sweep(name, _spread(name), f_lin) for name in FINGER_SIDE]
    logs = [sweep(name, _spread(name), f_log) for name in LOG_MASSES]
    _figures(s, palm, finger, logs)
    thesis_claims.parametric_claims(s.claims)
    for name, stated in thesis_claims.STATED_CROSSOVERS_HZ.items():
        site = "palm" if name in PALM_SIDE else "finger"
        s.comparison.add(
            "Sec. 4.2 trend boundaries",
            f"trend boundary of {name} (T_{site[0]} turns from falling to "
            f"rising with {name} at the preset) (Hz)",
            stated,
            trend_boundary(name, site, stated),
            model_tolerance=BOUNDARY_XTOL_HZ / stated,
            note=f"the zero of dT/dp at the preset (Table 4.1), found to {compact(BOUNDARY_XTOL_HZ)} Hz",
        )
    return s
