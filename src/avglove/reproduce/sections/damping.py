"""Figs. 4.6-4.7: relative transmissibility at f_A and f_I against each damping coefficient."""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np

from ...plotting import plot_damping
from ...studies.parametric import DAMPING_RANGE_N_S_M, damping_study
from ..claims import (
    DRAWN_POINTS,
    NEGLIGIBLE,
    TREND_SHARE,
    ClaimBook,
    Reading,
    converged,
    describe,
    grid_words,
    midpoints,
    quote,
    share_words,
    value_words,
)
from ..context import Context, Section

PARAMETERS = ("c_4", "c_6", "c_7")
"""The damping coefficients of panels (a)-(c)."""


DAMPING_MIN = DAMPING_RANGE_N_S_M[0]
"""The least damping value of the damping study (N s/m)."""


FIGURES = ("fig_4_6_damping_finger", "fig_4_7_damping_palm")
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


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
    _damping_claims(s.claims)
    return s


@lru_cache(maxsize=256)
def _damping(parameter: str, site: str, top: float, n: int) -> Any:
    return damping_study(parameter, site, midpoints(DAMPING_MIN, top, n, "log"))


def _falls_share(T: np.ndarray) -> float:
    return float(np.mean(np.diff(T) < 0))


def _lowers(parameter: str, site: str) -> Callable[[Reading, int], tuple[bool, str]]:
    def decide(reading: Reading, refine: int) -> tuple[bool, str]:
        shares = []
        for key in ("T_A", "T_I"):
            value, n = converged(
                lambda k, key=key: _falls_share(
                    getattr(_damping(parameter, site, reading.damping_max, k), key)
                ),
                refine,
            )
            shares.append(value)
        return min(shares) >= TREND_SHARE, (
            f"T_{site[0]} falls over {share_words(shares[0])} (f_A) and {share_words(shares[1])} (f_I) of "
            f"{grid_words(DAMPING_MIN, reading.damping_max, 'log', n, 'N s/m')}"
        )

    return decide


def _decades(T: np.ndarray, values: np.ndarray) -> tuple[float, float]:
    """Relative change of ``T`` over the last decade of damping, and over the decade before it."""
    i = int(np.searchsorted(values, values[-1] / 10))
    j = int(np.searchsorted(values, values[-1] / 100))
    return float(abs(T[-1] / T[i] - 1)), float(abs(T[i] / T[j] - 1))


def _levels_off(T: np.ndarray, values: np.ndarray) -> tuple[bool, str]:
    """Whether ``T`` tends to a constant: its last decade changes it by at most :data:`NEGLIGIBLE`, and by no more
    than the decade before (the change dies out)."""
    last, before = _decades(T, values)
    return last <= NEGLIGIBLE and last <= before + 1e-12, (
        f"the last decade changes it {last:.2%}, the one before {before:.2%}"
    )


def _minimum_then_constant(parameter: str, site: str) -> Callable[[Reading, int], tuple[bool, str]]:
    def decide(reading: Reading, refine: int) -> tuple[bool, str]:
        d = _damping(parameter, site, reading.damping_max, DRAWN_POINTS * 2**refine)
        parts, ok = [], True
        for label, T in (("f_A", d.T_A), ("f_I", d.T_I)):
            i = int(np.argmin(T))
            interior = 0 < i < T.size - 1
            rises = float(np.mean(np.diff(T[i:]) > 0)) if interior else 0.0
            flat, words = _levels_off(T, d.values)
            settled = bool(d.values[i] <= d.values[-1] / 100)
            ok &= interior and rises >= TREND_SHARE and flat and settled
            parts.append(
                f"{label}: minimum at {value_words(float(d.values[i]) if interior else None)} N s/m, then rises "
                f"over {share_words(rises)} of the rest; {words}"
                + (
                    ""
                    if settled
                    else " (the minimum lies less than two decades below the top: no room to settle)"
                )
            )
        return bool(ok), "; ".join(parts) + f" (up to {reading.damping_max:g} N s/m)"

    return decide


def _falls_to_constant(reading: Reading, refine: int) -> tuple[bool, str]:
    d = _damping("c_7", "finger", reading.damping_max, DRAWN_POINTS * 2**refine)
    parts, ok = [], True
    for label, T in (("f_A", d.T_A), ("f_I", d.T_I)):
        rise = float(max(np.max(np.diff(T)), 0.0) / np.max(T))
        flat, words = _levels_off(T, d.values)
        ok &= bool(T[-1] < T[0]) and rise <= 1e-3 and flat
        parts.append(f"{label}: from {T[0]:.4g} to {T[-1]:.4g}, largest rise {rise:.2%} of T; {words}")
    return bool(ok), "; ".join(parts) + f" (up to {reading.damping_max:g} N s/m)"


def _f_i_below(reading: Reading, refine: int) -> tuple[bool, str]:
    n = DRAWN_POINTS * 2**refine
    gaps = {p: _damping(p, "finger", reading.damping_max, n) for p in ("c_6", "c_7")}
    gap = min(float(np.min(d.T_A - d.T_I)) for d in gaps.values())
    return (
        gap > 0,
        f"least T_f(f_A) - T_f(f_I) {gap:.3g} over c_6 and c_7 up to {reading.damping_max:g} N s/m",
    )


def _crossings(reading: Reading, refine: int) -> tuple[bool, str]:
    d = _damping("c_4", "finger", reading.damping_max, DRAWN_POINTS * 2**refine)
    sign = np.sign(d.T_A - d.T_I)
    pattern = sign[np.concatenate(([True], sign[1:] != sign[:-1]))]
    holds = len(pattern) >= 3 and pattern[0] > 0 and pattern[1] < 0 and pattern[2] > 0
    return bool(
        holds
    ), f"crossings at c_4 = {describe(d.crossings) or 'none'} N s/m (up to {reading.damping_max:g})"


def _low_c4_best(key: str) -> Callable[[Reading, int], tuple[bool, str]]:
    def decide(reading: Reading, refine: int) -> tuple[bool, str]:
        d = _damping("c_4", "palm", reading.damping_max, DRAWN_POINTS * 2**refine)
        T = getattr(d, key)
        at = float(d.values[int(np.argmin(T))])
        rises = 1 - _falls_share(T)
        holds = at <= 10 * DAMPING_MIN and rises >= TREND_SHARE
        f = d.f_A_hz if key == "T_A" else d.f_I_hz
        return holds, (
            f"T_p at {f:g} Hz is least at c_4 = {at:.3g} N s/m and rises over {share_words(rises)} of the c_4 range "
            f"({T[0]:.4g} to {T[-1]:.4g} from {d.values[0]:.3g} to {d.values[-1]:.3g} N s/m)"
        )

    return decide


def _no_palm_effect(reading: Reading, refine: int) -> tuple[bool, str]:
    d = _damping("c_6", "palm", reading.damping_max, DRAWN_POINTS * 2**refine)
    change = float(max(np.ptp(d.T_A) / np.min(d.T_A), np.ptp(d.T_I) / np.min(d.T_I)))
    return change <= NEGLIGIBLE, f"T_p varies by {change:.1%} across c_6 (negligible up to {NEGLIGIBLE:.0%})"


def _not_monotonous(reading: Reading, refine: int) -> tuple[bool, str]:
    n = DRAWN_POINTS * 2**refine
    curves = {
        (p, s): _damping(p, s, reading.damping_max, n)
        for p in ("c_4", "c_6", "c_7")
        for s in ("finger", "palm")
    }
    minima = sum(v is not None for d in curves.values() for v in d.minima.values())
    turned = [
        f"{p} at the {s}"
        for (p, s), d in curves.items()
        if (_falls_share(d.T_A) >= 0.5) != (_falls_share(d.T_I) >= 0.5)
    ]
    return minima > 0 and bool(turned), (
        f"{minima} of {2 * len(curves)} damping curves have an interior minimum; the effect turns between f_A and f_I "
        f"for {', '.join(turned) or 'none'}"
    )


def _damping_claims(book: ClaimBook) -> None:
    """Figs. 4.6-4.7: the damping study's statements, under every damping reading.

    Parameters
    ----------
    book : ClaimBook
        Where the claims go.
    """
    add = book.decider("Sec. 4.2", "damping")

    add(
        "Fig. 4.6a",
        "increasing c_4 lowers T_f at both f_A and f_I",
        quote("fig_4_6a_c_4_lowers"),
        _lowers("c_4", "finger"),
    )
    add(
        "Fig. 4.6b",
        "T_f first falls with c_6 to a minimum c_6*, then rises to a constant",
        quote("fig_4_6b_c_6_minimum"),
        _minimum_then_constant("c_6", "finger"),
    )
    add(
        "Fig. 4.6c",
        "T_f falls with c_7 and reaches a constant",
        quote("fig_4_6c_c_7_constant"),
        _falls_to_constant,
    )
    add(
        "Fig. 4.6b-c",
        "T_f at f_I stays below T_f at f_A for every c_6 and c_7",
        quote("figs_4_6b_c_f_i_below_f_a"),
        _f_i_below,
    )
    add(
        "Fig. 4.6a",
        "with rising c_4, T_f(f_A) drops below T_f(f_I) at c_4*, then rises above it again",
        quote("fig_4_6a_f_a_below_f_i"),
        _crossings,
    )
    add(
        "Fig. 4.7a",
        "only low c_4 gives better palm isolation at f_A",
        quote("fig_4_7a_low_c_4"),
        _low_c4_best("T_A"),
    )

    def not_at_f_i(reading: Reading, refine: int) -> tuple[bool, str]:
        holds, evidence = _low_c4_best("T_I")(reading, refine)
        return not holds, evidence

    add(
        "Fig. 4.7a",
        "at f_I, low c_4 is not what gives better palm isolation",
        quote("fig_4_7a_not_in_isolation"),
        not_at_f_i,
    )
    add(
        "Fig. 4.7c",
        "T_p first falls with c_7 to a minimum c_7*, then rises to a constant",
        quote("fig_4_7c_c_7_minimum"),
        _minimum_then_constant("c_7", "palm"),
    )
    add(
        "Fig. 4.7b",
        "c_6 has no significant effect on the palm",
        quote("fig_4_7b_c_6_no_effect"),
        _no_palm_effect,
    )
    add(
        "Figs. 4.6-4.7",
        "the damping curves are not monotonous, and their direction changes with the frequency",
        quote("figs_4_6_4_7_not_monotonous"),
        _not_monotonous,
    )
