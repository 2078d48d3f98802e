"""The thesis's statements about its figures, as data checked against the model.

Each :class:`Claim` is one statement of the thesis's text about a figure or a
table (a trend over a frequency interval, a peak that moves, a crossover, "no
effect", "fairly follows", "performs better") with ``holds`` computed from the
same arrays the figure draws and ``evidence``, the number that decides it.
``avglove reproduce`` writes them to ``claims.csv`` and generates the report's
section "Where the model and the thesis's text disagree" from the ones that do
not hold; nothing there is typed by hand.

The decision rules, stated once:

- **a trend** ("increasing p decreases T between a and b Hz") holds where T
  falls (or rises) monotonically across every swept value of p at
  :data:`TREND_SHARE` or more of the frequency points of the interval;
- **no trend** holds where fewer than :data:`NO_TREND_SHARE` of the points are
  monotone either way;
- **no significant effect** holds where the swept curves stay within
  :data:`NEGLIGIBLE` of the preset's curve; "significant differences" is the
  opposite;
- **fairly follows** holds where the ratio of the two curves stays within
  :data:`FAIR` of 1.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..results import write_csv

__all__ = ["Claim", "ClaimBook", "TREND_SHARE", "NO_TREND_SHARE", "NEGLIGIBLE", "FAIR"]

TREND_SHARE = 0.8
"""Share of an interval's frequency points that must follow a stated trend."""
NO_TREND_SHARE = 0.5
"""Below this share of monotone points an interval has 'no specific trend'."""
NEGLIGIBLE = 0.05
"""Largest relative change across a sweep that counts as 'no significant effect'."""
FAIR = 0.25
"""Largest relative deviation that counts as 'fairly follows'."""


@dataclass(frozen=True)
class Claim:
    """One statement of the thesis checked against the model.

    Attributes
    ----------
    figure : str
        The figure or table the statement is about (``"Fig. 4.4e"``).
    claim : str
        The statement, in short.
    holds : bool
        Whether it holds for the model.
    evidence : str
        The number that decides it.

    Examples
    --------
    >>> Claim("Fig. 4.1", "excellent agreement", True, "largest error 1e-9").holds
    True
    """

    figure: str
    claim: str
    holds: bool
    evidence: str


@dataclass
class ClaimBook:
    """The claims checked so far, in the thesis's order, with helpers for the usual kinds.

    Attributes
    ----------
    claims : list of Claim
        The claims added so far.

    Examples
    --------
    >>> book = ClaimBook()
    >>> _ = book.add("Fig. 4.1", "excellent agreement", True, "largest error 1e-9")
    >>> _ = book.add("Fig. 4.2", "a peak moves up", False, "it moves down")
    >>> [c.figure for c in book.disagreements]
    ['Fig. 4.2']
    """

    claims: list[Claim] = field(default_factory=list)

    def add(self, figure: str, claim: str, holds: bool, evidence: str) -> Claim:
        entry = Claim(figure, claim, bool(holds), evidence)
        self.claims.append(entry)
        return entry

    # -- trends of a parameter sweep ------------------------------------------
    @staticmethod
    def monotone_shares(T: np.ndarray, f_hz: np.ndarray, lo: float, hi: float) -> tuple[float, float, int]:
        """Shares of the points in ``[lo, hi]`` where ``T`` (values x frequencies) falls / rises with the value."""
        inside = (f_hz >= lo) & (f_hz <= hi)
        d = np.diff(T[:, inside], axis=0)
        n = int(inside.sum())
        if n == 0:
            return 0.0, 0.0, 0
        return float(np.mean(np.all(d < 0, axis=0))), float(np.mean(np.all(d > 0, axis=0))), n

    def trend(
        self,
        figure: str,
        parameter: str,
        T: np.ndarray,
        f_hz: np.ndarray,
        lo: float,
        hi: float,
        direction: str,
        quantity: str,
    ) -> Claim:
        """``direction`` is ``"decreases"``, ``"increases"`` or ``"no trend"``."""
        falls, rises, n = self.monotone_shares(T, f_hz, lo, hi)
        where = f"{lo:g}-{hi:g} Hz"
        if direction == "no trend":
            claim = f"no specific trend of {quantity} with {parameter} between {where}"
            holds = falls + rises < NO_TREND_SHARE
        else:
            claim = f"increasing {parameter} {direction} {quantity} between {where}"
            holds = (falls if direction == "decreases" else rises) >= TREND_SHARE
        evidence = f"falls at {falls:.0%}, rises at {rises:.0%} of {n} points"
        return self.add(figure, claim, holds, evidence)

    def negligible(
        self,
        figure: str,
        parameter: str,
        T: np.ndarray,
        nominal: np.ndarray,
        quantity: str,
        *,
        significant: bool = False,
    ) -> Claim:
        """No significant effect (or, with ``significant``, a significant one) of the sweep on ``T``."""
        change = float(np.max(np.abs(T / nominal - 1)))
        if significant:
            return self.add(
                figure,
                f"{parameter} changes {quantity} significantly",
                change > NEGLIGIBLE,
                f"largest change {change:.1%} (significant above {NEGLIGIBLE:.0%})",
            )
        return self.add(
            figure,
            f"{parameter} has no significant effect on {quantity}",
            change <= NEGLIGIBLE,
            f"largest change {change:.1%} (negligible up to {NEGLIGIBLE:.0%})",
        )

    # -- output -----------------------------------------------------------------
    @property
    def disagreements(self) -> list[Claim]:
        return [c for c in self.claims if not c.holds]

    def columns(self) -> dict[str, np.ndarray]:
        return {
            "figure": np.array([c.figure for c in self.claims]),
            "claim": np.array([c.claim for c in self.claims]),
            "holds": np.array(["true" if c.holds else "false" for c in self.claims]),
            "evidence": np.array([c.evidence for c in self.claims]),
        }

    def write(self, path: str | Path) -> Path:
        """``claims.csv``: ``figure,claim,holds,evidence``."""
        return write_csv(self.columns(), path)


def spread(T: np.ndarray) -> np.ndarray:
    """``max / min`` across the swept values, per frequency."""
    return np.max(T, axis=0) / np.min(T, axis=0)


def peak_hz(f_hz: np.ndarray, T: np.ndarray) -> float:
    """Frequency of the largest value of ``T`` (one curve)."""
    return float(f_hz[int(np.argmax(T))])


def _value(v: float | None) -> str:
    return "none (at an end of the range)" if v is None else f"{v:.4g}"


def describe(values: Any) -> str:
    """Numbers as the report prints them."""
    return ", ".join(f"{float(v):.4g}" for v in np.atleast_1d(values))


# -- the thesis's statements, chapter by chapter ---------------------------------------
NOMINAL = 2
"""Index of the preset's value (1x) in the sweeps of :data:`~avglove.studies.parametric.SPREAD`."""

_PALM_TRENDS = {  # Sec. 4.2 on Fig. 4.4: (parameter, panel, [(direction, lo, hi), ...])
    "m_g4": (
        "Fig. 4.4b",
        [("decreases", 3, 70), ("decreases", 337, 500), ("increases", 70, 234), ("no trend", 234, 337)],
    ),
    "m_g2": ("Fig. 4.4c", [("decreases", 3, 500)]),
    "c_7": ("Fig. 4.4d", [("decreases", 1, 500)]),
    "k_7": (
        "Fig. 4.4e",
        [
            ("decreases", 5, 40),
            ("decreases", 135, 267),
            ("increases", 40, 135),
            ("increases", 462, 500),
            ("no trend", 267, 462),
        ],
    ),
}
_FINGER_TRENDS = {  # Sec. 4.2 on Fig. 4.5
    "m_g3": (
        "Fig. 4.5b",
        [
            ("decreases", 3.8, 63.98),
            ("decreases", 345.2, 500),
            ("increases", 63, 221),
            ("no trend", 221, 345),
        ],
    ),
    "m_g1": ("Fig. 4.5c", [("decreases", 3, 29), ("decreases", 137, 500), ("increases", 29, 108)]),
    "c_6": ("Fig. 4.5d", [("decreases", 1, 235), ("increases", 482, 500), ("no trend", 235, 482)]),
    "k_6": ("Fig. 4.5e", [("decreases", 1, 164), ("no trend", 164, 500)]),
}


STATED_CROSSOVERS_HZ = {"m_g3": 63.98, "m_g4": 70.0, "m_g1": 29.0}
"""Sec. 4.2's trend boundaries that are crossings of the swept curves (not in thesis-values.json): 'between
3.8Hz to 63.98Hz ... decrease' (m_g3, Fig. 4.5b), '3Hz and 70 Hz ... decrease ... 70Hz and 234 Hz ... increase'
(m_g4, Fig. 4.4b), '3Hz to 29Hz ... decreases ... 29Hz and 108Hz ... increase' (m_g1, Fig. 4.5c)."""


def time_domain_claims(book: ClaimBook, errors: dict[str, float]) -> None:
    """Fig. 4.1: 'an excellent agreement between the numerical simulations and analytical solutions'."""
    worst = max(errors.values())
    book.add(
        "Fig. 4.1",
        "numerical and analytical responses agree excellently",
        worst < 1e-6,
        f"largest |numerical - analytical| / amplitude {worst:.2g} over {len(errors)} panels",
    )


def parametric_claims(
    book: ClaimBook, palm: dict[str, Any], finger: dict[str, Any], logs: dict[str, Any]
) -> None:
    """Figs. 4.2-4.5: the sweeps' statements, from the sweeps the figures draw."""
    f = next(iter(palm.values())).frequency_hz
    worst = max(float(np.max(np.abs(r.palm.gloved / r.palm.ungloved - 1))) for r in palm.values())
    book.add(
        "Fig. 4.2",
        "the palm transmissibility with the glove is almost that without it, whatever the glove",
        worst <= 0.10,
        f"largest |t_p glove / t_p no glove - 1| {worst:.1%} over 1-500 Hz (almost: 10%)",
    )
    for name, site, panel in (("m_g4", "palm", "Fig. 4.3a"), ("m_g3", "finger", "Fig. 4.3b")):
        r = logs[name]
        s = spread(r.site(site).gloved)
        at = {hz: float(s[int(np.argmin(np.abs(r.frequency_hz - hz)))]) for hz in (200, 500)}
        book.add(
            panel,
            f"the {site} curves for different glove masses ({name}) are almost indistinguishable",
            float(np.max(s)) <= 1.10,
            f"spread max/min {at[200]:.3g}x at 200 Hz, {at[500]:.3g}x at 500 Hz, largest {np.max(s):.3g}x",
        )
    book.negligible(
        "Fig. 4.4a",
        "m_g6 (glove mass on the handle)",
        palm["m_g6"].palm.relative,
        palm["m_g6"].palm.relative[NOMINAL],
        "T_p",
    )
    book.negligible(
        "Fig. 4.5a",
        "m_g5 (glove mass on the handle)",
        finger["m_g5"].finger.relative,
        finger["m_g5"].finger.relative[NOMINAL],
        "T_f",
    )
    for sweeps, site, names, panel in (
        (palm, "palm", ("m_g4", "m_g2", "c_7", "k_7"), "Fig. 4.4b-e"),
        (finger, "finger", ("m_g3", "m_g1", "c_6", "k_6"), "Fig. 4.5b-e"),
    ):
        changes = {
            n: float(
                np.max(np.abs(sweeps[n].site(site).relative / sweeps[n].site(site).relative[NOMINAL] - 1))
            )
            for n in names
        }
        least = min(changes, key=changes.get)
        book.add(
            panel,
            f"{', '.join(names)} (in contact with the hand) change T_{site[0]} significantly",
            changes[least] > NEGLIGIBLE,
            f"least of their largest changes: {least} {changes[least]:.1%}",
        )
    for sweeps, site, trends in ((palm, "palm", _PALM_TRENDS), (finger, "finger", _FINGER_TRENDS)):
        for name, (panel, items) in trends.items():
            T = sweeps[name].site(site).relative
            for direction, lo, hi in items:
                book.trend(panel, name, T, f, lo, hi, direction, f"T_{site[0]}")
            if name == "m_g2":
                s = spread(T)
                i30 = int(np.argmin(np.abs(f - 30)))
                near = (f >= 3) & (f <= 100)
                at = float(f[near][int(np.argmin(s[near]))])
                book.add(
                    panel,
                    "the curves for different m_g2 converge at 30 Hz",
                    s[i30] - 1 <= 0.01,
                    f"spread {s[i30] - 1:.2%} at {f[i30]:.4g} Hz (converged: 1%); least over 3-100 Hz "
                    f"{s[near].min() - 1:.2%} at {at:.4g} Hz",
                )
            if name == "c_7":
                s = spread(T)
                upper = (f >= 100) & (f <= 500)
                top = float(f[upper][int(np.argmax(s[upper]))])
                book.add(
                    panel,
                    "the difference between the c_7 curves grows with frequency",
                    s[upper][-1] >= 0.95 * s[upper].max(),
                    f"spread {s[upper][-1]:.3g}x at 500 Hz against its largest {s[upper].max():.3g}x at "
                    f"{top:.4g} Hz",
                )
            if name == "m_g1":
                low, high = peak_hz(f, T[0]), peak_hz(f, T[-1])
                book.add(
                    panel,
                    "increasing m_g1 moves the dominant resonance peak to a higher frequency",
                    high > low,
                    f"peak of T_f at {low:.4g} Hz for 0.25x m_g1, {high:.4g} Hz for 4x",
                )


def damping_claims(book: ClaimBook, studies: dict[tuple[str, str], Any]) -> None:
    """Figs. 4.6-4.7: the damping study's statements, from the curves the figures draw."""

    def falls(T: np.ndarray) -> float:
        return float(np.mean(np.diff(T) < 0))

    c4 = studies["finger", "c_4"]
    book.add(
        "Fig. 4.6a",
        "increasing c_4 lowers T_f at both f_A and f_I",
        min(falls(c4.T_A), falls(c4.T_I)) >= TREND_SHARE,
        f"T_f falls at {falls(c4.T_A):.0%} (f_A) and {falls(c4.T_I):.0%} (f_I) of the c_4 steps",
    )
    for name, site, panel in (("c_6", "finger", "Fig. 4.6b"), ("c_7", "palm", "Fig. 4.7c")):
        d = studies[site, name]
        minima = d.minima
        book.add(
            panel,
            f"T_{site[0]} first falls with {name} to a minimum {name}*, then rises to a constant",
            minima["f_A"] is not None and minima["f_I"] is not None,
            f"{name}* = {_value(minima['f_A'])} at f_A, {_value(minima['f_I'])} at f_I (N s/m)",
        )
    c7 = studies["finger", "c_7"]
    tail = float(abs(c7.T_A[-1] / c7.T_A[int(0.9 * c7.T_A.size)] - 1))
    book.add(
        "Fig. 4.6c",
        "T_f falls with c_7 and reaches a constant",
        c7.minima["f_A"] is None and tail < 0.01,
        f"interior minimum at f_A: {_value(c7.minima['f_A'])}; change over the last tenth of the range "
        f"{tail:.2%}",
    )
    below = all(np.all(studies["finger", p].T_I < studies["finger", p].T_A) for p in ("c_6", "c_7"))
    gap = min(float(np.min(studies["finger", p].T_A - studies["finger", p].T_I)) for p in ("c_6", "c_7"))
    book.add(
        "Fig. 4.6b-c",
        "T_f at f_I stays below T_f at f_A for every c_6 and c_7",
        below,
        f"least T_f(f_A) - T_f(f_I) {gap:.3g}",
    )
    crossings = c4.crossings
    book.add(
        "Fig. 4.6a",
        "with rising c_4, T_f(f_A) drops below T_f(f_I) at c_4*, then rises above it again",
        len(crossings) >= 2,
        f"crossings at c_4 = {describe(crossings) or 'none'} N s/m",
    )
    p4 = studies["palm", "c_4"]
    book.add(
        "Fig. 4.7a",
        "only low c_4 gives better palm isolation at f_A",
        p4.T_A[0] < p4.T_A[-1],
        f"T_p at f_A = {p4.f_A_hz:g} Hz goes from {p4.T_A[0]:.4g} to {p4.T_A[-1]:.4g} as c_4 rises "
        f"({p4.values[0]:g} to {p4.values[-1]:g} N s/m); at f_I = {p4.f_I_hz:g} Hz from {p4.T_I[0]:.4g} to "
        f"{p4.T_I[-1]:.4g}",
    )
    p6 = studies["palm", "c_6"]
    change = float(max(np.ptp(p6.T_A) / np.min(p6.T_A), np.ptp(p6.T_I) / np.min(p6.T_I)))
    book.add(
        "Fig. 4.7b",
        "c_6 has no significant effect on the palm",
        change <= NEGLIGIBLE,
        f"T_p varies by {change:.1%} across c_6 (negligible up to {NEGLIGIBLE:.0%})",
    )


ONE_DOF_CLAIM_RANGE_HZ = (400.0, 1250.0)
"""Where Sec. 5.1 says the palm's 1-DOF model fairly follows the 6-DOF model (Hz)."""


def one_dof_claims(
    book: ClaimBook,
    f_hz: np.ndarray,
    mdof: Any,
    one: dict[str, np.ndarray],
    f_high: np.ndarray,
    k7: np.ndarray,
    tk: np.ndarray,
    c7: np.ndarray,
    tc: np.ndarray,
) -> None:
    """Sec. 5.1, Figs. 5.2-5.3."""
    lo, hi = ONE_DOF_CLAIM_RANGE_HZ
    band = (f_hz >= lo) & (f_hz <= hi)
    for site, panel, follows in (("palm", "Fig. 5.2b", True), ("finger", "Fig. 5.2a", False)):
        ratio = one[site][band] / mdof.site(site).relative[band]
        worst = float(np.max(np.abs(ratio - 1)))
        at = float(f_hz[band][int(np.argmax(np.abs(ratio - 1)))])
        claim = (
            f"the {site}'s 1-DOF model {'fairly follows' if follows else 'does not follow'} the 6-DOF model "
            f"over {lo:g}-{hi:g} Hz"
        )
        book.add(
            panel,
            claim,
            (worst <= FAIR) == follows,
            f"largest |1-DOF / 6-DOF - 1| {worst:.3g} at {at:.4g} Hz (fairly: {FAIR:.0%})",
        )
    for name, values, T, panel in (("k_7", k7, tk, "Fig. 5.3a"), ("c_7", c7, tc, "Fig. 5.3b")):
        least = np.argmin(T, axis=0)
        smallest = int(np.argmin(values))
        share = float(np.mean(least == smallest))
        bad = f_high[least != smallest]
        book.add(
            panel,
            f"the smallest {name} transmits least over 200-1250 Hz",
            share >= TREND_SHARE,
            f"least at {share:.0%} of the frequencies"
            + (f"; a larger {name} transmits less at {bad.min():.4g}-{bad.max():.4g} Hz" if bad.size else ""),
        )


def optimization_claims(
    book: ClaimBook,
    range_name: str,
    figure: str,
    result: Any,
    gel: Any,
    set2: Any,
    band_curves: dict[str, Any],
) -> None:
    """Fig. 5.4 and Figs. 5.5-5.7: the fronts and the Set 2 gloves, per range."""
    s1, s3 = result.sets["set1"], result.sets["set3"]
    F = result.F
    book.add(
        "Fig. 5.4",
        f"{range_name} range: the least T_pw and the least T_fw are different designs (a trade-off)",
        s1 != s3 and F[s1, 1] > F[s3, 1] and F[s3, 0] > F[s1, 0],
        f"Set 1 ({F[s1, 0]:.4g}, {F[s1, 1]:.4g}), Set 3 ({F[s3, 0]:.4g}, {F[s3, 1]:.4g})",
    )
    better = set2.T_pw < gel.T_pw and set2.T_fw < gel.T_fw
    book.add(
        figure,
        f"{range_name} range: the optimized glove (Set 2) performs better than the gel glove",
        better,
        f"T_pw {set2.T_pw:.4g} vs {gel.T_pw:.4g}, T_fw {set2.T_fw:.4g} vs {gel.T_fw:.4g}",
    )
    f = band_curves["frequency_hz"]
    for site in ("finger", "palm"):
        ours, theirs = band_curves["set2"].site(site).relative, band_curves["gel"].site(site).relative
        worse = ours > theirs
        where = f[worse]
        i = int(np.argmax(ours - theirs))
        book.add(
            figure,
            f"{range_name} range: the optimized glove (Set 2) performs better than the gel glove at "
            f"every frequency of the band (T_{site[0]})",
            not np.any(worse),
            f"above at {np.mean(worse):.0%} of the band's frequencies; largest excess at {f[i]:.4g} Hz: "
            f"{ours[i]:.3g} vs {theirs[i]:.3g}"
            if where.size
            else "never above",
        )
    if range_name == "low":
        top = float(np.max(band_curves["set2"].finger.relative))
        book.add(
            figure,
            "low range: the optimized glove isolates rather than amplifies at the fingers",
            top < 1,
            f"largest T_f over the band {top:.4g}",
        )


def wh_claim(book: ClaimBook, table: dict[int, float], formula: dict[int, float]) -> None:
    """Fig. 5.8 and the notes: the W_h formula and ISO 5349-1 Table A.2 agree to three digits."""
    worst = max(abs(formula[b] / table[b] - 1) for b in table)
    book.add(
        "Fig. 5.8",
        "the W_h formula and ISO 5349-1 Table A.2 agree (to three digits)",
        worst < 5e-3,
        f"largest relative difference {worst:.2%} over bands {min(table)}-{max(table)}",
    )
