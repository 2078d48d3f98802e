"""Figs. 4.2-4.5: each glove parameter swept one at a time, and the trend boundaries of Sec. 4.2."""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np

from ...core.parameters import GEL_GLOVE, TIES
from ...plotting import plot_sweeps
from ...report import compact
from ...studies.parametric import FINGER_SIDE, PALM_SIDE, SPREAD, SWEEP_HZ, sweep
from ..claims import (
    AS_DRAWN,
    DRAWN_POINTS,
    GRID_TOL,
    NEGLIGIBLE,
    NO_TREND_SHARE,
    SLIGHT,
    TREND_SHARE,
    ClaimBook,
    Reading,
    converged,
    describe,
    grid_words,
    midpoints,
    monotone,
    prominences,
    quote,
    share_words,
    thesis_trends,
)
from ..context import Context, Section

LOG_MASSES = ("m_g4", "m_g3")
"""The glove masses of Fig. 4.3 (palm, fingers)."""
BOUNDARY_XTOL_HZ = 1e-6
"""The absolute tolerance (Hz) to which Brent's method finds a trend boundary."""
STEP = 1.01
"""The factor up and down on the preset value whose difference is the sensitivity dT/dp."""


STATED_CROSSOVERS_HZ = {"m_g3": 63.98, "m_g4": 70.0, "m_g1": 29.0}
"""Sec. 4.2's trend boundaries that are crossings of the swept curves (not in thesis-values.json): 'between
3.8Hz to 63.98Hz ... decrease' (m_g3, Fig. 4.5b), '3Hz and 70 Hz ... decrease ... 70Hz and 234 Hz ... increase'
(m_g4, Fig. 4.4b), '3Hz to 29Hz ... decreases ... 29Hz and 108Hz ... increase' (m_g1, Fig. 4.5c)."""
NOMINAL = 2
"""Index of the preset's value (1x) in every spread of :data:`READINGS`."""
PAIRS = {**TIES, **{b: a for a, b in TIES.items()}}
"""The glove parameters the thesis keeps proportional in the parametric study (Ch. 4, introduction): the
ties of Table 4.1, either way."""
PARAMETRIC_HZ = SWEEP_HZ
"""The frequency range of Figs. 4.2-4.5 (Hz)."""


FIGURES = ("fig_4_2_palm_linear", "fig_4_3_log_axes", "fig_4_4_palm_relative", "fig_4_5_finger_relative")
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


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
    _parametric_claims(s.claims)
    for name, stated in STATED_CROSSOVERS_HZ.items():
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


@lru_cache(maxsize=1024)
def _sweep(name: str, reading: Reading, lo: float, hi: float, n: int, axis: str) -> Any:
    names = (name, PAIRS[name]) if reading.proportional and name in PAIRS else (name,)
    return sweep(names, np.array(reading.spread) * GEL_GLOVE[name], midpoints(lo, hi, n, axis))


def _curves(
    name: str, reading: Reading, site: str, kind: str, lo: float, hi: float, n: int, axis: str
) -> np.ndarray:
    """``site``'s ``kind`` transmissibility (values x n) of the sweep of ``name`` under ``reading``."""
    return getattr(_sweep(name, reading, lo, hi, n, axis).site(site), kind)


def _trends() -> list[tuple[str, str, str, list[tuple[str, float, float, str]]]]:
    """Sec. 4.2's trends (:func:`~avglove.reproduce.claims.thesis_trends`) as ``(parameter, site, panel,
    [(direction, lo, hi, the thesis's words), ...])``."""
    return [
        (
            t["parameter"],
            t["site"],
            t["figure"],
            [(i["direction"], i["lo_hz"], i["hi_hz"], quote(i["quote"])) for i in t["intervals"]],
        )
        for t in thesis_trends()
    ]


def _trend(
    name: str, site: str, direction: str, lo: float, hi: float
) -> Callable[[Reading, int], tuple[bool, str]]:
    def decide(reading: Reading, refine: int) -> tuple[bool, str]:
        def shares(n: int) -> tuple[float, float]:
            falls, rises = monotone(_curves(name, reading, site, "relative", lo, hi, n, "linear"))
            return float(np.mean(falls)), float(np.mean(rises))

        key = {"decreases": 0, "increases": 1}
        if direction == "no trend":
            value, n = converged(lambda n: sum(shares(n)), refine)
            holds = value < NO_TREND_SHARE
        else:
            value, n = converged(lambda n: shares(n)[key[direction]], refine)
            holds = value >= TREND_SHARE
        falls, rises = shares(n)
        return holds, _trend_words(falls, rises, lo, hi, n)

    return decide


def _trend_words(falls: float, rises: float, lo: float, hi: float, n: int) -> str:
    """A trend's evidence in words: at what share of the frequencies T moves one way at every step.

    Examples
    --------
    >>> _trend_words(0.0, 0.0, 337, 500, 128)
    'at none of 128 frequencies in 337-500 Hz does T fall, or rise, at every step of the sweep: the curves cross'
    >>> _trend_words(0.69, 0.0, 5, 40, 256)
    'T falls at every step of the sweep at 69% of 256 frequencies in 5-40 Hz; at the rest the curves cross'
    """
    where = f"{n:,} frequencies in {lo:g}-{hi:g} Hz"
    if falls == 0 and rises == 0:
        return f"at none of {where} does T fall, or rise, at every step of the sweep: the curves cross"
    moves = [
        f"{verb} at every step of the sweep at {share_words(x)}"
        for verb, x in (("falls", falls), ("rises", rises))
        if x
    ]
    text = "T " + " and ".join(moves) + f" of {where}"
    return text + ("; at the rest the curves cross" if falls + rises < 1 else "")


def _as_drawn_similar(reading: Reading, refine: int) -> tuple[bool, str]:
    """Fig. 4.2: t_p with the glove against without, every palm-side sweep, on linear axes."""
    n = DRAWN_POINTS * 2**refine
    curves = [_curves(name, reading, "palm", "gloved", *PARAMETRIC_HZ, n, "linear") for name in PALM_SIDE]
    bare = _curves(PALM_SIDE[0], reading, "palm", "ungloved", *PARAMETRIC_HZ, n, "linear")[0]
    span = max(float(np.max(bare)), max(float(np.max(c)) for c in curves))
    worst = max(float(np.max(np.abs(c - bare))) for c in curves)
    return worst / span <= AS_DRAWN, (
        f"largest |t_p glove - t_p no glove| {worst:.3g}, {worst / span:.1%} of the drawn axis (visible from "
        f"{AS_DRAWN:.0%}; {grid_words(*PARAMETRIC_HZ, 'linear', n)})"
    )


def _visible_peaks(y: np.ndarray, span: float) -> int:
    return int(np.sum(prominences(y) >= AS_DRAWN * span))


def _fig_4_2_peaks(reading: Reading, refine: int) -> tuple[bool, str]:
    """Fig. 4.2: one evident peak (the primary resonance) on each drawn curve, no second or third."""
    n = DRAWN_POINTS * 2**refine
    curves = [
        _curves(name, reading, "palm", "gloved", *PARAMETRIC_HZ, n, "linear")[i]
        for name in PALM_SIDE
        for i in range(len(reading.spread))
    ]
    curves.append(_curves(PALM_SIDE[0], reading, "palm", "ungloved", *PARAMETRIC_HZ, n, "linear")[0])
    span = max(float(np.max(c)) for c in curves)
    counts = [_visible_peaks(c, span) for c in curves]
    return all(c == 1 for c in counts), (
        f"visible peaks per curve (prominence from {AS_DRAWN:.0%} of the axis): {min(counts)} to {max(counts)} over "
        f"{len(curves)} curves ({grid_words(*PARAMETRIC_HZ, 'linear', n)})"
    )


def _log_separation(name: str, site: str, reading: Reading, n: int) -> tuple[float, float]:
    """On log-log axes: the largest separation of the glove-mass curves and the drawn span, in decades."""
    gloved = np.log10(_curves(name, reading, site, "gloved", *PARAMETRIC_HZ, n, "log"))
    bare = np.log10(_curves(name, reading, site, "ungloved", *PARAMETRIC_HZ, n, "log"))
    span = float(max(gloved.max(), bare.max()) - min(gloved.min(), bare.min()))
    return float(np.max(gloved.max(axis=0) - gloved.min(axis=0))), span


def _indistinguishable(name: str, site: str) -> Callable[[Reading, int], tuple[bool, str]]:
    def decide(reading: Reading, refine: int) -> tuple[bool, str]:
        n = DRAWN_POINTS * 2**refine
        separation, span = _log_separation(name, site, reading, n)
        return separation / span <= AS_DRAWN, (
            f"the {name} curves lie up to {separation:.3g} decades ({10**separation:.3g}x) apart: "
            f"{separation / span:.1%} of the drawn axis of {span:.3g} decades (visible from {AS_DRAWN:.0%}; "
            f"{grid_words(*PARAMETRIC_HZ, 'log', n)})"
        )

    return decide


def _log_peaks(name: str, site: str, reading: Reading, n: int) -> np.ndarray:
    """Prominences, as shares of the drawn log axis, of the gloved curve at the preset (Fig. 4.3)."""
    gloved = np.log10(_curves(name, reading, site, "gloved", *PARAMETRIC_HZ, n, "log"))
    _, span = _log_separation(name, site, reading, n)
    return prominences(gloved[NOMINAL]) / span


def _fig_4_3a_peaks(reading: Reading, refine: int) -> tuple[bool, str]:
    p = _log_peaks("m_g4", "palm", reading, DRAWN_POINTS * 2**refine)
    second = float(p[1]) if p.size > 1 else 0.0
    holds = p.size > 0 and p[0] >= AS_DRAWN and SLIGHT <= second < AS_DRAWN
    return bool(holds), (
        f"prominences {describe(p[:3] * 100)}% of the drawn log axis (evident from {AS_DRAWN:.0%}, slight from "
        f"{SLIGHT:.1%})"
    )


def _fig_4_3b_peaks(reading: Reading, refine: int) -> tuple[bool, str]:
    n = DRAWN_POINTS * 2**refine
    total = {}
    for site, name in (("palm", "m_g4"), ("finger", "m_g3")):
        p = _log_peaks(name, site, reading, n)
        total[site] = float(np.sum(p[p >= SLIGHT]))
    return total["finger"] > total["palm"], (
        f"summed prominence of the peaks: fingers {total['finger']:.1%}, palm {total['palm']:.1%} of each drawn log "
        f"axis (peaks from {SLIGHT:.1%})"
    )


def _relative_peaks(reading: Reading, refine: int) -> tuple[bool, str]:
    """Figs. 4.4-4.5: more evident peaks in the relative than in the absolute curves, at the preset."""
    n = DRAWN_POINTS * 2**refine
    counts = {}
    for site, name in (("palm", "m_g4"), ("finger", "m_g3")):
        for kind in ("relative", "gloved"):
            y = _curves(name, reading, site, kind, *PARAMETRIC_HZ, n, "linear")[NOMINAL]
            counts[site, kind] = _visible_peaks(y, float(np.max(y)))
    holds = all(
        counts[s, "relative"] >= 2 and counts[s, "relative"] > counts[s, "gloved"] for s in ("palm", "finger")
    )
    return holds, "evident peaks, relative against absolute: " + ", ".join(
        f"{s} {counts[s, 'relative']} vs {counts[s, 'gloved']}" for s in ("palm", "finger")
    ) + f" (prominence from {AS_DRAWN:.0%} of each drawn axis)"


def _largest_change(name: str, site: str, reading: Reading, n: int) -> float:
    T = _curves(name, reading, site, "relative", *PARAMETRIC_HZ, n, "linear")
    return float(np.max(np.abs(T / T[NOMINAL] - 1)))


def _negligible(name: str, site: str) -> Callable[[Reading, int], tuple[bool, str]]:
    def decide(reading: Reading, refine: int) -> tuple[bool, str]:
        change = _largest_change(name, site, reading, DRAWN_POINTS * 2**refine)
        return change <= NEGLIGIBLE, f"largest change {change:.1%} (negligible up to {NEGLIGIBLE:.0%})"

    return decide


def _significant(names: tuple[str, ...], site: str) -> Callable[[Reading, int], tuple[bool, str]]:
    def decide(reading: Reading, refine: int) -> tuple[bool, str]:
        changes = {n: _largest_change(n, site, reading, DRAWN_POINTS * 2**refine) for n in names}
        least = min(changes, key=changes.get)
        return changes[least] > NEGLIGIBLE, f"least of their largest changes: {least} {changes[least]:.1%}"

    return decide


def _converge_30_hz(reading: Reading, refine: int) -> tuple[bool, str]:
    T = _curves("m_g2", reading, "palm", "relative", 29.95, 30.05, 1, "linear")[:, 0]
    spread = float(T.max() / T.min() - 1)
    return spread <= 0.01, f"the m_g2 curves lie {spread:.2%} apart at 30 Hz (converged: 1%)"


def _difference_grows(reading: Reading, refine: int) -> tuple[bool, str]:
    def share(n: int) -> float:
        T = _curves("c_7", reading, "palm", "relative", *PARAMETRIC_HZ, n, "linear")
        return float(np.mean(np.diff(T.max(axis=0) - T.min(axis=0)) > 0))

    value, n = converged(share, refine)
    return value >= TREND_SHARE, (
        f"the difference between the c_7 curves grows over {share_words(value)} of "
        f"{grid_words(*PARAMETRIC_HZ, 'linear', n)}"
    )


def _peak_moves(reading: Reading, refine: int) -> tuple[bool, str]:
    n = DRAWN_POINTS * 2**refine
    f = midpoints(*PARAMETRIC_HZ, n, "linear")
    T = _curves("m_g1", reading, "finger", "relative", *PARAMETRIC_HZ, n, "linear")
    low, high = float(f[np.argmax(T[0])]), float(f[np.argmax(T[-1])])
    return high > low, (
        f"peak of T_f at {low:.4g} Hz for {reading.spread[0]:g}x m_g1, {high:.4g} Hz for {reading.spread[-1]:g}x"
    )


def _not_uniform(reading: Reading, refine: int) -> tuple[bool, str]:
    both = {}
    n = 0
    for site, names in (("palm", PALM_SIDE[1:]), ("finger", FINGER_SIDE[1:])):
        for name in names:

            def least(k: int, name: str = name, site: str = site) -> float:
                falls, rises = monotone(_curves(name, reading, site, "relative", *PARAMETRIC_HZ, k, "linear"))
                return min(float(np.mean(falls)), float(np.mean(rises)))

            both[name], points = converged(least, refine)
            n = max(n, points)
    uniform = [name for name, share in both.items() if share < GRID_TOL]
    return not uniform, (
        "raising the parameter lowers T over part of the range and raises it over another for "
        f"{len(both) - len(uniform)} of {len(both)}"
        + (f"; one direction only (under {GRID_TOL:.0%} the other): {', '.join(uniform)}" if uniform else "")
        + f" ({grid_words(*PARAMETRIC_HZ, 'linear', n)} at most)"
    )


def _parametric_claims(book: ClaimBook) -> None:
    """Figs. 4.2-4.5: the parametric study's statements, under every parametric reading.

    Parameters
    ----------
    book : ClaimBook
        Where the claims go.
    """
    add = book.decider("Sec. 4.2", "parametric")

    add(
        "Fig. 4.2",
        "as drawn, t_p with the glove is almost that without it, whatever the glove's parameters",
        quote("fig_4_2_similar"),
        _as_drawn_similar,
    )
    add(
        "Fig. 4.2",
        "as drawn, each curve shows its primary resonance peak and no second or third",
        quote("fig_4_2_peaks"),
        _fig_4_2_peaks,
    )
    add(
        "Fig. 4.3a",
        "as drawn on log axes, the palm curves for different glove masses (m_g4) cannot be told apart",
        quote("fig_4_3a_masses"),
        _indistinguishable("m_g4", "palm"),
    )
    add(
        "Fig. 4.3a",
        "as drawn on log axes, the palm's first resonance peak is evident and its second slight",
        quote("fig_4_3a_peaks"),
        _fig_4_3a_peaks,
    )
    add(
        "Fig. 4.3b",
        "as drawn on log axes, the finger curves for different glove masses (m_g3) cannot be told apart",
        quote("fig_4_3b_masses"),
        _indistinguishable("m_g3", "finger"),
    )
    add(
        "Fig. 4.3b",
        "as drawn on log axes, the fingers' resonance peaks are more apparent than the palm's",
        quote("fig_4_3b_peaks"),
        _fig_4_3b_peaks,
    )
    add(
        "Figs. 4.4-4.5",
        "as drawn, the relative curves show more evident resonance peaks than the absolute ones",
        quote("figs_4_4_4_5_relative_peaks"),
        _relative_peaks,
    )
    _sweep_claims(add)


def _sweep_claims(add: Callable[..., None]) -> None:
    """Figs. 4.4-4.5: the handle's and the hand's glove parameters, their trends, and the text's remarks."""
    for name, site, panel in (("m_g6", "palm", "Fig. 4.4a"), ("m_g5", "finger", "Fig. 4.5a")):
        add(
            panel,
            f"{name} (glove mass on the handle) has no significant effect on T_{site[0]}",
            quote("figs_4_4a_4_5a_handle_masses"),
            _negligible(name, site),
        )
    for names, site, panel in (
        (PALM_SIDE[1:], "palm", "Fig. 4.4b-e"),
        (FINGER_SIDE[1:], "finger", "Fig. 4.5b-e"),
    ):
        add(
            panel,
            f"{', '.join(names)} (in contact with the hand) change T_{site[0]} significantly",
            quote("figs_4_4_4_5_hand_side_significant"),
            _significant(names, site),
        )
    for name, site, panel, items in _trends():
        for direction, lo, hi, words in items:
            q = f"T_{site[0]}"
            claim = (
                f"no specific trend of {q} with {name} between {lo:g}-{hi:g} Hz"
                if direction == "no trend"
                else f"increasing {name} {direction} {q} between {lo:g}-{hi:g} Hz"
            )
            add(panel, claim, words, _trend(name, site, direction, lo, hi))
        if name == "m_g2":
            add(
                panel,
                "the curves for different m_g2 converge at 30 Hz",
                quote("fig_4_4c_m_g2_converge_30_hz"),
                _converge_30_hz,
            )
        if name == "c_7":
            add(
                panel,
                "the difference between the c_7 curves grows with frequency",
                quote("fig_4_4d_c_7_difference_grows"),
                _difference_grows,
            )
        if name == "m_g1":
            add(
                panel,
                "increasing m_g1 moves the dominant resonance peak to a higher frequency",
                quote("fig_4_5c_m_g1_peak_moves"),
                _peak_moves,
            )
    add(
        "Figs. 4.4-4.5",
        "each glove parameter in contact with the hand lowers T somewhere in 1-500 Hz and raises it "
        "elsewhere",
        quote("figs_4_4_4_5_not_uniform"),
        _not_uniform,
    )
