"""The thesis's statements about its figures, as data checked against the model.

Each :class:`Claim` quotes one statement of the thesis's text (``thesis_text``,
with its ``section``) and tests it at the strength its words carry:

- a trend ("an increase in k_7 causes a decrease in transmissibility between
  5 Hz and 40 Hz") holds where T falls (or rises) monotonically across every
  swept value over :data:`TREND_SHARE` or more of the interval; "no specific
  trend" holds where less than :data:`NO_TREND_SHARE` of it is monotone either
  way;
- "performs better" is judged on the band's weighted value (``T_pw``,
  ``T_fw``); the share of the band where the curve is lower is evidence, not
  the verdict; "at most frequencies" is a share above one half;
- a description of a drawn curve ("almost similar", "difficult to observe",
  "the second resonance is not evident") is judged on the curve as drawn: a
  difference or a peak is visible when it spans :data:`AS_DRAWN` of the axis;
- "no significant effect" is a change within :data:`NEGLIGIBLE`, "fairly"
  a ratio within :data:`FAIR` of 1, "close to a bound" within
  :data:`NEAR_BOUND` of the variable's span.

Every share of an interval is the integral of an indicator over the stated axis
(linear frequency for the thesis's linear Figs. 4.2, 4.4 and 4.5, log frequency
for the others, log damping for Figs. 4.6-4.7), evaluated on midpoint grids
doubled until it changes by less than :data:`GRID_TOL` of its value; the
evidence names the grid it converged on, and :attr:`Claim.recheck` decides
again on a grid twice as fine.

Where the thesis leaves a choice open (:data:`READINGS`: the parametric
sweep's spread, whether the glove parameters it pairs move together, how far
the damping study runs), each claim that depends on it is decided under every
reading: ``holds`` is the verdict of the report's reading (the first of each
kind) and ``holds_under`` names the readings under which it holds.
``avglove reproduce`` writes the claims to ``claims.csv``; nothing there is
typed by hand.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from ..core.parameters import GEL_GLOVE, TIES
from ..results import TabularResult
from .parametric import (
    DAMPING_RANGE_N_S_M,
    FINGER_SIDE,
    ONE_DOF_SWEEP_HZ,
    PALM_SIDE,
    SPREAD,
    SWEEP_HZ,
    damping_study,
    one_dof,
    sweep,
)

__all__ = [
    "Claim",
    "ClaimBook",
    "Reading",
    "READINGS",
    "COLUMNS",
    "TREND_SHARE",
    "NO_TREND_SHARE",
    "NEGLIGIBLE",
    "FAIR",
    "AS_DRAWN",
    "NEAR_BOUND",
    "GRID_TOL",
    "converged",
    "depends_on_reading",
]

TREND_SHARE = 0.8
"""Share of an interval that must follow a stated trend."""
NO_TREND_SHARE = 0.5
"""Below this share of monotone frequencies an interval has 'no specific trend'."""
NEGLIGIBLE = 0.05
"""Largest relative change across a sweep that counts as 'no significant effect'."""
FAIR = 0.25
"""Largest relative deviation that counts as 'fairly'."""
AS_DRAWN = 0.05
"""Share of a drawn axis's span from which a difference or a peak is visible."""
SLIGHT = 0.002
"""Share of a drawn axis's span below which a peak is not there at all; from it up to :data:`AS_DRAWN` a peak is
'slightly apparent'."""
NEAR_BOUND = 0.05
"""Share of a variable's span (log for stiffness and damping) within which a value is 'close to' a bound."""
GRID_TOL = 0.01
"""Relative change of a share between two grids at which it counts as converged."""
START_POINTS = 64
"""Midpoints of the first grid of a share."""
MAX_POINTS = 2**15
"""Midpoints of the finest grid a share is refined to."""
DRAWN_POINTS = 4096
"""Midpoints of the curves that descriptions of a drawn figure are judged on (twice as many to recheck)."""
COLUMNS = ("figure", "claim", "holds", "evidence", "section", "thesis_text", "holds_under")
"""The columns of ``claims.csv``."""
NOMINAL = 2
"""Index of the preset's value (1x) in every spread of :data:`READINGS`."""
PAIRS = {**TIES, **{b: a for a, b in TIES.items()}}
"""The glove parameters the thesis keeps proportional in the parametric study (Ch. 4, introduction): the
ties of Table 4.1, either way."""
PARAMETRIC_HZ = SWEEP_HZ
"""The frequency range of Figs. 4.2-4.5 (Hz)."""
DAMPING_MIN = DAMPING_RANGE_N_S_M[0]
"""The least damping value of the damping study (N s/m)."""


@dataclass(frozen=True)
class Reading:
    """One way to read what the thesis leaves open.

    Attributes
    ----------
    name : str
        As ``holds_under`` names it.
    kind : {"parametric", "damping"}
        The claims it applies to.
    spread : tuple of float
        The factors on the Table 4.1 value of a parametric sweep (the preset third).
    proportional : bool
        Whether a parameter's pair (:data:`PAIRS`) moves with it.
    damping_max : float
        The largest damping value of the damping study (N s/m).

    Examples
    --------
    >>> [r.name for r in READINGS if r.kind == "damping"]
    ['damping to 1e5 N s/m', 'damping to 1000 N s/m']
    """

    name: str
    kind: str
    spread: tuple[float, ...] = SPREAD
    proportional: bool = False
    damping_max: float = DAMPING_RANGE_N_S_M[1]


_NARROW = (0.5, 2**-0.5, 1.0, 2**0.5, 2.0)
READINGS = (
    Reading("0.25-4x, one at a time", "parametric"),
    Reading("0.5-2x, one at a time", "parametric", spread=_NARROW),
    Reading("0.25-4x, pairs proportional", "parametric", proportional=True),
    Reading("0.5-2x, pairs proportional", "parametric", spread=_NARROW, proportional=True),
    Reading("damping to 1e5 N s/m", "damping"),
    Reading("damping to 1000 N s/m", "damping", damping_max=1e3),
)
"""The readings; the report's is the first of each kind: one parameter at a time from 0.25x to 4x its Table 4.1
value, and damping from 0.01 to 1e5 N s/m."""


@dataclass(frozen=True)
class Claim:
    """One statement of the thesis checked against the model.

    Attributes
    ----------
    figure : str
        The figure or table the statement is about (``"Fig. 4.4e"``).
    claim : str
        What is tested, in short.
    holds : bool
        Whether it holds for the model, under the report's reading.
    evidence : str
        The number that decides it, and the grid it converged on.
    section : str
        The thesis's section (``"Sec. 4.2"``).
    thesis_text : str
        The thesis's own words.
    holds_under : tuple of str
        The readings under which it holds (:data:`READINGS`); ``("every reading",)`` where nothing is open
        and it holds.
    recheck : callable or None
        The verdict again, on grids twice as fine (not written to ``claims.csv``).

    Examples
    --------
    >>> Claim("Fig. 4.1", "excellent agreement", True, "largest error 1e-9").holds
    True
    """

    figure: str
    claim: str
    holds: bool
    evidence: str
    section: str = ""
    thesis_text: str = ""
    holds_under: tuple[str, ...] = ()
    recheck: Callable[[], bool] | None = field(default=None, repr=False, compare=False)


def depends_on_reading(claim: Claim) -> bool:
    """Whether a claim's verdict differs between the readings it was decided under.

    Parameters
    ----------
    claim : Claim
        A claim.

    Returns
    -------
    bool
        True where it holds under some of its readings and not others.

    Examples
    --------
    >>> depends_on_reading(Claim("Fig. 4.4e", "x", False, "", holds_under=("0.5-2x, one at a time",)))
    True
    >>> depends_on_reading(Claim("Fig. 4.1", "x", True, "", holds_under=("every reading",)))
    False
    """
    kinds = {r.kind for r in READINGS if r.name in claim.holds_under}
    return bool(kinds) and set(claim.holds_under) != {r.name for r in READINGS if r.kind in kinds}


@dataclass
class ClaimBook(TabularResult):
    """The claims checked so far, in the thesis's order.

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

    def add(
        self,
        figure: str,
        claim: str,
        holds: bool,
        evidence: str,
        *,
        section: str = "",
        thesis_text: str = "",
        recheck: Callable[[], bool] | None = None,
    ) -> Claim:
        """Add a claim that nothing open affects; ``holds_under`` is ``("every reading",)`` where it holds."""
        entry = Claim(
            figure,
            claim,
            bool(holds),
            evidence,
            section,
            thesis_text,
            ("every reading",) if holds else (),
            recheck,
        )
        self.claims.append(entry)
        return entry

    def decide(
        self,
        figure: str,
        claim: str,
        section: str,
        thesis_text: str,
        kind: str,
        decide: Callable[[Reading, int], tuple[bool, str]],
    ) -> Claim:
        """Add a claim decided under every reading of ``kind``: ``decide(reading, refine)`` gives (holds, evidence)."""
        readings = [r for r in READINGS if r.kind == kind]
        verdicts = [decide(r, 0) for r in readings]
        holds, evidence = verdicts[0]
        under = tuple(r.name for r, (ok, _) in zip(readings, verdicts) if ok)
        entry = Claim(
            figure,
            claim,
            bool(holds),
            evidence,
            section,
            thesis_text,
            under,
            lambda: bool(decide(readings[0], 1)[0]),
        )
        self.claims.append(entry)
        return entry

    @property
    def disagreements(self) -> list[Claim]:
        """The claims that do not hold under the report's reading."""
        return [c for c in self.claims if not c.holds]

    def columns(self) -> dict[str, np.ndarray]:
        """The columns of ``claims.csv`` (:data:`COLUMNS`)."""
        return {
            "figure": np.array([c.figure for c in self.claims]),
            "claim": np.array([c.claim for c in self.claims]),
            "holds": np.array(["true" if c.holds else "false" for c in self.claims]),
            "evidence": np.array([c.evidence for c in self.claims]),
            "section": np.array([c.section for c in self.claims]),
            "thesis_text": np.array([c.thesis_text for c in self.claims]),
            "holds_under": np.array(["; ".join(c.holds_under) for c in self.claims]),
        }


# -- measuring on grids -------------------------------------------------------------------
def midpoints(lo: float, hi: float, n: int, axis: str) -> np.ndarray:
    """The ``n`` cell midpoints of ``[lo, hi]`` on a ``"linear"`` or ``"log"`` axis.

    Examples
    --------
    >>> midpoints(0.0, 1.0, 4, "linear").tolist()
    [0.125, 0.375, 0.625, 0.875]
    """
    if axis == "log":
        return 10 ** midpoints(float(np.log10(lo)), float(np.log10(hi)), n, "linear")
    edges = np.linspace(lo, hi, n + 1)
    return 0.5 * (edges[:-1] + edges[1:])


def converged(measure: Callable[[int], float], refine: int = 0) -> tuple[float, int]:
    """``measure(n)`` on grids of ``n`` points, doubled until it changes by less than :data:`GRID_TOL` of its value.

    Parameters
    ----------
    measure : callable
        ``measure(n)``: the share (or other evidence) on a grid of ``n`` midpoints.
    refine : int
        Doublings more after convergence (the recheck).

    Returns
    -------
    value : float
        The converged value (of the finest grid).
    n : int
        Its grid's points.

    Examples
    --------
    >>> value, n = converged(lambda n: float(np.mean(midpoints(0.0, 1.0, n, "linear") < 0.3)))
    >>> round(value, 3), n
    (0.297, 128)
    """
    n = START_POINTS
    value = measure(n)
    while n < MAX_POINTS:
        finer = measure(2 * n)
        n *= 2
        settled = abs(finer - value) <= GRID_TOL * abs(finer)
        value = finer
        if settled:
            break
    for _ in range(refine):
        n *= 2
        value = measure(n)
    return value, n


def _axis_words(lo: float, hi: float, axis: str, n: int, unit: str = "Hz") -> str:
    what = "frequency" if unit == "Hz" else "damping"
    return f"{axis} {what} over {lo:g}-{hi:g} {unit}, {n:,} points"


@lru_cache(maxsize=1024)
def _sweep(name: str, reading: Reading, lo: float, hi: float, n: int, axis: str) -> Any:
    names = (name, PAIRS[name]) if reading.proportional and name in PAIRS else (name,)
    return sweep(names, np.array(reading.spread) * GEL_GLOVE[name], midpoints(lo, hi, n, axis))


def _curves(
    name: str, reading: Reading, site: str, kind: str, lo: float, hi: float, n: int, axis: str
) -> np.ndarray:
    """``site``'s ``kind`` transmissibility (values x n) of the sweep of ``name`` under ``reading``."""
    return getattr(_sweep(name, reading, lo, hi, n, axis).site(site), kind)


def monotone(T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where ``T`` (values x F) falls, and where it rises, across every step of the swept values.

    Examples
    --------
    >>> falls, rises = monotone(np.array([[1.0, 1.0, 2.0], [0.5, 2.0, 2.0]]))
    >>> falls.tolist(), rises.tolist()
    ([True, False, False], [False, True, False])
    """
    d = np.diff(T, axis=0)
    return np.all(d < 0, axis=0), np.all(d > 0, axis=0)


def prominences(y: np.ndarray) -> np.ndarray:
    """The prominences of the local maxima of ``y``, largest first.

    Examples
    --------
    >>> prominences(np.array([0.0, 2.0, 1.0, 1.5, 0.0])).tolist()
    [2.0, 0.5]
    """
    from scipy.signal import find_peaks

    _, props = find_peaks(y, prominence=0.0)
    return np.sort(props["prominences"])[::-1]


def describe(values: Any) -> str:
    """Numbers as the report prints them.

    Examples
    --------
    >>> describe([182.4567, 1704.2])
    '182.5, 1704'
    """
    return ", ".join(f"{float(v):.4g}" for v in np.atleast_1d(values))


def _value(v: float | None) -> str:
    return "none (at an end of the range)" if v is None else f"{v:.4g}"


def _share(x: float) -> str:
    return f"{x:.0%}" if x == 0 or x >= 0.01 else f"{x:.2%}"


# -- Chapter 4 ------------------------------------------------------------------------------------
STATED_CROSSOVERS_HZ = {"m_g3": 63.98, "m_g4": 70.0, "m_g1": 29.0}
"""Sec. 4.2's trend boundaries that are crossings of the swept curves (not in thesis-values.json): 'between
3.8Hz to 63.98Hz ... decrease' (m_g3, Fig. 4.5b), '3Hz and 70 Hz ... decrease ... 70Hz and 234 Hz ... increase'
(m_g4, Fig. 4.4b), '3Hz to 29Hz ... decreases ... 29Hz and 108Hz ... increase' (m_g1, Fig. 4.5c)."""


def time_domain_claims(book: ClaimBook, errors: dict[str, float]) -> None:
    """Fig. 4.1: the numerical and analytical responses agree.

    Parameters
    ----------
    book : ClaimBook
        Where the claim goes.
    errors : dict of str to float
        The largest ``|numerical - analytical| / amplitude`` per panel.
    """
    worst = max(errors.values())
    book.add(
        "Fig. 4.1",
        "numerical and analytical responses agree excellently",
        worst < 1e-6,
        f"largest |numerical - analytical| / amplitude {worst:.2g} over {len(errors)} panels",
        section="Sec. 4.1",
        thesis_text="From Fig. 4.1, we can observe that there is an excellent agreement between the numerical "
        "simulations and analytical solutions for the given values of system parameters.",
    )


def zone_claims(
    book: ClaimBook, boundaries: Mapping[str, Any], damping_hz: Mapping[str, Mapping[str, float]]
) -> None:
    """Sec. 4.2: each site's f_A lies in its amplification zone and its f_I in its isolation zone.

    Parameters
    ----------
    book : ClaimBook
        Where the claims go.
    boundaries : mapping of str to ZoneBoundary
        Per site, the model's boundary (:func:`~avglove.studies.modal.zone_boundaries`).
    damping_hz : mapping
        Per site, the thesis's ``{"f_A", "f_I"}`` (Hz).
    """
    for site, b in boundaries.items():
        study = damping_hz[site]
        book.add(
            "Figs. 4.6-4.7",
            f"{site}: f_A = {study['f_A']:g} Hz lies in the amplification zone and f_I = {study['f_I']:g} Hz in "
            "the isolation zone",
            study["f_A"] < b.boundary_hz < study["f_I"],
            f"zone boundary sqrt(2) f_n = {b.boundary_hz:.4g} Hz",
            section="Sec. 4.2",
            thesis_text="The amplification region of the fingers and palm corresponds to the excitation "
            "frequencies below 322Hz and 43Hz, respectively.",
        )


_TRENDS = (  # Sec. 4.2 on Figs. 4.4-4.5: (parameter, site, panel, [(direction, lo, hi, the thesis's words), ...])
    (
        "m_g4",
        "palm",
        "Fig. 4.4b",
        (
            (
                "decreases",
                3,
                70,
                "From Fig. 4.4b increasing m_{g4}, results in a decrease in transmissibility between "
                "3Hz and 70 Hz and 337Hz to 500Hz.",
            ),
            (
                "decreases",
                337,
                500,
                "From Fig. 4.4b increasing m_{g4}, results in a decrease in transmissibility "
                "between 3Hz and 70 Hz and 337Hz to 500Hz.",
            ),
            (
                "increases",
                70,
                234,
                "Between 70Hz and 234 Hz, an increase in m_{g4} causes an increase in transmissibility",
            ),
            (
                "no trend",
                234,
                337,
                "from 234Hz to 337 Hz, there is no specific trend in how transmissibility changes "
                "with an increase in m_{g4}.",
            ),
        ),
    ),
    (
        "m_g2",
        "palm",
        "Fig. 4.4c",
        (
            (
                "decreases",
                3,
                500,
                "When m_{g2}, is increased the transmissibility decreases between 3Hz and 500Hz as "
                "shown in Fig. 4.4c.",
            ),
        ),
    ),
    (
        "c_7",
        "palm",
        "Fig. 4.4d",
        (
            (
                "decreases",
                1,
                500,
                "An increase in the damping parameter of the glove at the palm side, c_7, causes "
                "transmissibility at the palm to decrease(Fig. 4.4d).",
            ),
        ),
    ),
    (
        "k_7",
        "palm",
        "Fig. 4.4e",
        (
            (
                "decreases",
                5,
                40,
                "Between 5Hz to 40Hz and 135Hz to 267Hz, an increase in the stiffness of the glove k_7 "
                "causes a decrease in transmissibility.",
            ),
            (
                "decreases",
                135,
                267,
                "Between 5Hz to 40Hz and 135Hz to 267Hz, an increase in the stiffness of the glove "
                "k_7 causes a decrease in transmissibility.",
            ),
            (
                "increases",
                40,
                135,
                "From 40Hz to 135Hz and 462Hz to 500Hz, an increase in k_7 causes transmissibility to "
                "increase.",
            ),
            (
                "increases",
                462,
                500,
                "From 40Hz to 135Hz and 462Hz to 500Hz, an increase in k_7 causes transmissibility "
                "to increase.",
            ),
            (
                "no trend",
                267,
                462,
                "Between 267Hz to 462Hz we observe no specific trend in how transmissibility changes "
                "with an increase in k_7.",
            ),
        ),
    ),
    (
        "m_g3",
        "finger",
        "Fig. 4.5b",
        (
            (
                "decreases",
                3.8,
                63.98,
                "an increase in m_{g3} causes the transmissibility between 3.8Hz to 63.98Hz and "
                "345.2Hz to 500Hz at the finger to decrease.",
            ),
            (
                "decreases",
                345.2,
                500,
                "an increase in m_{g3} causes the transmissibility between 3.8Hz to 63.98Hz and "
                "345.2Hz to 500Hz at the finger to decrease.",
            ),
            (
                "increases",
                63,
                221,
                "From 63Hz to 221Hz the transmissibility at the finger increases when m_{g3} is increased.",
            ),
            (
                "no trend",
                221,
                345,
                "Between 221Hz and 345Hz, there is no distinctive trend in how transmissibility "
                "changes with changing m_{g3}.",
            ),
        ),
    ),
    (
        "m_g1",
        "finger",
        "Fig. 4.5c",
        (
            (
                "decreases",
                3,
                29,
                "between 3Hz to 29Hz and 137Hz to 500Hz, increasing m_{g3} [m_g1, a misprint] "
                "decreases transmissibility.",
            ),
            (
                "decreases",
                137,
                500,
                "between 3Hz to 29Hz and 137Hz to 500Hz, increasing m_{g3} [m_g1, a misprint] "
                "decreases transmissibility.",
            ),
            (
                "increases",
                29,
                108,
                "While between 29Hz and 108Hz, an increase in m_{g1} leads to an increase in "
                "transmissibility.",
            ),
        ),
    ),
    (
        "c_6",
        "finger",
        "Fig. 4.5d",
        (
            (
                "decreases",
                1,
                235,
                "Between 0Hz and 235Hz, an increase in c_6 causes transmissibility at the finger to decrease",
            ),
            (
                "increases",
                482,
                500,
                "between 482Hz and 500Hz an increase in c_6 leads to an increase in transmissibility.",
            ),
            (
                "no trend",
                235,
                482,
                "Between 235Hz and 482Hz, there is no distinctive trend in how the transmissibility "
                "changes with an increase in c_6.",
            ),
        ),
    ),
    (
        "k_6",
        "finger",
        "Fig. 4.5e",
        (
            (
                "decreases",
                1,
                164,
                "when k_6 is increased a decrease in transmissibility is observed between 0Hz and "
                "164Hz as shown in Fig. 4.5e.",
            ),
            (
                "no trend",
                164,
                500,
                "Between 164Hz and 500Hz, there is no distinctive trend in how the transmissibility "
                "changes with an increase in k_6.",
            ),
        ),
    ),
)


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
        f"{verb} at every step of the sweep at {_share(x)}"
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
        f"{AS_DRAWN:.0%}; {_axis_words(*PARAMETRIC_HZ, 'linear', n)})"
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
        f"{len(curves)} curves ({_axis_words(*PARAMETRIC_HZ, 'linear', n)})"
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
            f"{_axis_words(*PARAMETRIC_HZ, 'log', n)})"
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
        f"the difference between the c_7 curves grows over {_share(value)} of "
        f"{_axis_words(*PARAMETRIC_HZ, 'linear', n)}"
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
        + f" ({_axis_words(*PARAMETRIC_HZ, 'linear', n)} at most)"
    )


def parametric_claims(book: ClaimBook) -> None:
    """Figs. 4.2-4.5: the parametric study's statements, under every parametric reading.

    Parameters
    ----------
    book : ClaimBook
        Where the claims go.
    """
    sec = "Sec. 4.2"

    def add(figure: str, claim: str, quote: str, decide: Callable[[Reading, int], tuple[bool, str]]) -> None:
        book.decide(figure, claim, sec, quote, "parametric", decide)

    add(
        "Fig. 4.2",
        "as drawn, t_p with the glove is almost that without it, whatever the glove's parameters",
        "it also seems that the transmissibility response of the palm with the glove is almost similar to the one "
        "without the glove and is independent of the glove's parameters.",
        _as_drawn_similar,
    )
    add(
        "Fig. 4.2",
        "as drawn, each curve shows its primary resonance peak and no second or third",
        "the peak value of the curve represents the instance of primary resonance. However, the frequency "
        "corresponding to the second and third resonance is not evident.",
        _fig_4_2_peaks,
    )
    add(
        "Fig. 4.3a",
        "as drawn on log axes, the palm curves for different glove masses (m_g4) cannot be told apart",
        "it is difficult to observe the impact of different masses of the glove on the transmissibility at the palm "
        "on the log scale.",
        _indistinguishable("m_g4", "palm"),
    )
    add(
        "Fig. 4.3a",
        "as drawn on log axes, the palm's first resonance peak is evident and its second slight",
        "As shown in Fig. 4.3(a), the first resonance peak is evident while the appearance of the second resonance "
        "peak is slightly apparent.",
        _fig_4_3a_peaks,
    )
    add(
        "Fig. 4.3b",
        "as drawn on log axes, the finger curves for different glove masses (m_g3) cannot be told apart",
        "As seen from Fig. 4.3(b), it is almost impossible to distinguish between the transmissibility plots for "
        "different masses of the AV glove",
        _indistinguishable("m_g3", "finger"),
    )
    add(
        "Fig. 4.3b",
        "as drawn on log axes, the fingers' resonance peaks are more apparent than the palm's",
        "even though the appearance of resonance peaks on the transmissibility plot is more apparent.",
        _fig_4_3b_peaks,
    )
    add(
        "Figs. 4.4-4.5",
        "as drawn, the relative curves show more evident resonance peaks than the absolute ones",
        "the instances of the primary and secondary resonances are more evident in relative transmissibility than "
        "in absolute transmissibility.",
        _relative_peaks,
    )
    _sweep_claims(add)


def _sweep_claims(add: Callable[..., None]) -> None:
    """Figs. 4.4-4.5: the handle's and the hand's glove parameters, their trends, and the text's remarks."""
    for name, site, panel in (("m_g6", "palm", "Fig. 4.4a"), ("m_g5", "finger", "Fig. 4.5a")):
        add(
            panel,
            f"{name} (glove mass on the handle) has no significant effect on T_{site[0]}",
            "the masses of the glove in direct contact with the handle does not influence the transmissibility "
            "significantly.",
            _negligible(name, site),
        )
    for names, site, panel in (
        (PALM_SIDE[1:], "palm", "Fig. 4.4b-e"),
        (FINGER_SIDE[1:], "finger", "Fig. 4.5b-e"),
    ):
        add(
            panel,
            f"{', '.join(names)} (in contact with the hand) change T_{site[0]} significantly",
            "However, the other glove parameters, which are in direct contact with the hand, significantly influence "
            "the performance of the glove.",
            _significant(names, site),
        )
    for name, site, panel, items in _TRENDS:
        for direction, lo, hi, quote in items:
            q = f"T_{site[0]}"
            claim = (
                f"no specific trend of {q} with {name} between {lo:g}-{hi:g} Hz"
                if direction == "no trend"
                else f"increasing {name} {direction} {q} between {lo:g}-{hi:g} Hz"
            )
            add(panel, claim, quote, _trend(name, site, direction, lo, hi))
        if name == "m_g2":
            add(
                panel,
                "the curves for different m_g2 converge at 30 Hz",
                "It is worth noting that at 30Hz the transmissibility values for the different values of m_{g2} "
                "converge at the same value.",
                _converge_30_hz,
            )
        if name == "c_7":
            add(
                panel,
                "the difference between the c_7 curves grows with frequency",
                "It can be seen that as the frequency increases, the difference in transmissibility for the "
                "different values of c_7 increase.",
                _difference_grows,
            )
        if name == "m_g1":
            add(
                panel,
                "increasing m_g1 moves the dominant resonance peak to a higher frequency",
                "When m_{g1} is increased, the dominant resonant peaks, apparent in the transmissibility curve shifts "
                "to a higher frequency",
                _peak_moves,
            )
    add(
        "Figs. 4.4-4.5",
        "each glove parameter in contact with the hand lowers T somewhere in 1-500 Hz and raises it "
        "elsewhere",
        "we can observe that the effect of different glove parameters on the relative "
        "transmissibility is not uniform over a wide frequency range, in our case 0-500 Hz.",
        _not_uniform,
    )


# -- the damping study (Figs. 4.6-4.7) ------------------------------------------------------------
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
            f"T_{site[0]} falls over {_share(shares[0])} (f_A) and {_share(shares[1])} (f_I) of "
            f"{_axis_words(DAMPING_MIN, reading.damping_max, 'log', n, 'N s/m')}"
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
                f"{label}: minimum at {_value(float(d.values[i]) if interior else None)} N s/m, then rises "
                f"over {_share(rises)} of the rest; {words}"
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
            f"T_p at {f:g} Hz is least at c_4 = {at:.3g} N s/m and rises over {_share(rises)} of the c_4 range "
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


def damping_claims(book: ClaimBook) -> None:
    """Figs. 4.6-4.7: the damping study's statements, under every damping reading.

    Parameters
    ----------
    book : ClaimBook
        Where the claims go.
    """
    sec = "Sec. 4.2"

    def add(figure: str, claim: str, quote: str, decide: Callable[[Reading, int], tuple[bool, str]]) -> None:
        book.decide(figure, claim, sec, quote, "damping", decide)

    add(
        "Fig. 4.6a",
        "increasing c_4 lowers T_f at both f_A and f_I",
        "From Figure. 4.6a, we can observe that with an increase in c_4, the relative transmissibility decreases "
        "irrespective of the excitation frequencies.",
        _lowers("c_4", "finger"),
    )
    add(
        "Fig. 4.6b",
        "T_f first falls with c_6 to a minimum c_6*, then rises to a constant",
        "the relative transmissibility first decreases with an increase in the value of c_6 and reaches a minimum "
        "value at c_6^*. ... starts increasing again and asymptotically reaches a constant value.",
        _minimum_then_constant("c_6", "finger"),
    )
    add(
        "Fig. 4.6c",
        "T_f falls with c_7 and reaches a constant",
        "with an increase in c_7, the relative transmissibility decreases and asymptotically reaches a constant "
        "value.",
        _falls_to_constant,
    )
    add(
        "Fig. 4.6b-c",
        "T_f at f_I stays below T_f at f_A for every c_6 and c_7",
        "the relative finger transmissibility corresponding to f_I always remains lower than the transmissibility "
        "corresponding to f_A irrespective of the value of c_6 and c_7.",
        _f_i_below,
    )
    add(
        "Fig. 4.6a",
        "with rising c_4, T_f(f_A) drops below T_f(f_I) at c_4*, then rises above it again",
        "As the value of c_4 increases, the relative finger transmissibility corresponding to f_A becomes lower than "
        "the transmissibility corresponding to f_I after a critical value of $c_4(c_4^*)$.",
        _crossings,
    )
    add(
        "Fig. 4.7a",
        "only low c_4 gives better palm isolation at f_A",
        "From Figure. 4.7a, we observe that only low values of c_4 provide better isolation at the palm for the "
        "excitation frequency corresponding to the amplification zone.",
        _low_c4_best("T_A"),
    )

    def not_at_f_i(reading: Reading, refine: int) -> tuple[bool, str]:
        holds, evidence = _low_c4_best("T_I")(reading, refine)
        return not holds, evidence

    add(
        "Fig. 4.7a",
        "at f_I, low c_4 is not what gives better palm isolation",
        "However, this observation is not valid for the case of excitation frequency in the isolation zone.",
        not_at_f_i,
    )
    add(
        "Fig. 4.7c",
        "T_p first falls with c_7 to a minimum c_7*, then rises to a constant",
        "with an increase in c_7 the transmissibility of the palm decreases to a minimum value at c_7^* after which "
        "it increases again and asymptotically reaches a constant value.",
        _minimum_then_constant("c_7", "palm"),
    )
    add(
        "Fig. 4.7b",
        "c_6 has no significant effect on the palm",
        "we observe that c_6 has no significant effect on the performance of AV glove for the vibration isolation "
        "of palm (Fig. 4.7b).",
        _no_palm_effect,
    )
    add(
        "Figs. 4.6-4.7",
        "the damping curves are not monotonous, and their direction changes with the frequency",
        "we observe the effect of the parameters studied on the performance of glove is not monotonous and changes "
        "from one frequency to another frequency.",
        _not_monotonous,
    )


# -- Chapter 5 ------------------------------------------------------------------------------------
ONE_DOF_CLAIM_RANGE_HZ = (400.0, 1250.0)
"""Where Sec. 5.1 says the palm's 1-DOF model fairly follows the 6-DOF model (Hz)."""


def one_dof_claims(book: ClaimBook, k_7: np.ndarray, c_7: np.ndarray) -> None:
    """Sec. 5.1, Figs. 5.2-5.3: the 1-DOF approximations against the 6-DOF model, and their sweeps.

    Parameters
    ----------
    book : ClaimBook
        Where the claims go.
    k_7, c_7 : ndarray
        The values of Fig. 5.3's sweeps (N/m, N s/m).
    """
    from ..metrics.transmissibility import transmissibility

    lo, hi = ONE_DOF_CLAIM_RANGE_HZ

    def follows(site: str, refine: int) -> tuple[float, float]:
        f = midpoints(lo, hi, DRAWN_POINTS * 2**refine, "log")
        ratio = one_dof(site, f) / transmissibility(GEL_GLOVE, f).site(site).relative
        i = int(np.argmax(np.abs(ratio - 1)))
        return float(abs(ratio[i] - 1)), float(f[i])

    for site, panel, fairly, quote in (
        (
            "palm",
            "Fig. 5.2b",
            True,
            "From Fig. 5.2b, it can be seen that the 1DOF model estimates the "
            "transmissibility at the palm fairly between 400Hz and 1250Hz.",
        ),
        (
            "finger",
            "Fig. 5.2a",
            False,
            "However, the 1DOF model estimate for the finger does not estimate the "
            "transmissibility at the palm correctly.",
        ),
    ):
        worst, at = follows(site, 0)
        book.add(
            panel,
            f"the {site}'s 1-DOF model {'fairly follows' if fairly else 'does not follow'} the 6-DOF model over "
            f"{lo:g}-{hi:g} Hz",
            (worst <= FAIR) == fairly,
            f"largest |1-DOF / 6-DOF - 1| {worst:.3g} at {at:.4g} Hz (fairly: {FAIR:.0%})",
            section="Sec. 5.1",
            thesis_text=quote,
            recheck=lambda site=site, fairly=fairly: (follows(site, 1)[0] <= FAIR) == fairly,
        )
    f_lo, f_hi = ONE_DOF_SWEEP_HZ
    for name, values, panel in (("k_7", np.asarray(k_7), "Fig. 5.3a"), ("c_7", np.asarray(c_7), "Fig. 5.3b")):
        smallest = int(np.argmin(values))

        def share(n: int, name: str = name, values: np.ndarray = values, smallest: int = smallest) -> float:
            T = one_dof("palm", midpoints(f_lo, f_hi, n, "log"), GEL_GLOVE.replace(**{name: values}))
            return float(np.mean(np.argmin(T, axis=0) == smallest))

        value, n = converged(share)
        book.add(
            panel,
            f"the smallest {name} transmits least over {f_lo:g}-{f_hi:g} Hz",
            value >= TREND_SHARE,
            f"least over {_share(value)} of {_axis_words(f_lo, f_hi, 'log', n)}",
            section="Sec. 5.1",
            thesis_text="From Fig. 5.3a and b, we obtain the smallest transmissibility when the visco-elastic "
            "properties are smallest.",
            recheck=lambda share=share: converged(share, 1)[0] >= TREND_SHARE,
        )


def _band_share(result: Any, site: str, refine: int = 0) -> tuple[float, int]:
    """Share of the range's band (log frequency) where Set 2's relative T is below the gel glove's."""
    from ..metrics.transmissibility import transmissibility
    from ..metrics.weighting import band_centre_hz

    lo, hi = (float(x) for x in band_centre_hz(result.bands[[0, -1]]))

    def share(n: int) -> float:
        f = midpoints(lo, hi, n, "log")
        ours = transmissibility(result.set_design("set2"), f).site(site).relative
        gel = transmissibility(GEL_GLOVE, f).site(site).relative
        return float(np.mean(ours < gel))

    return converged(share, refine)


def _position(result: Any, set_name: str, name: str) -> float:
    """Where a set's value of ``name`` lies in its bounds, 0 (lower) to 1 (upper), log for stiffness and damping."""
    j = result.space.names.index(name)
    lo, hi, x = (
        float(result.space.lower[j]),
        float(result.space.upper[j]),
        float(result.X[result.sets[set_name], j]),
    )
    if name[0] in "kc" and lo > 0:
        return float(np.log(x / lo) / np.log(hi / lo))
    return (x - lo) / (hi - lo)


def optimization_claims(book: ClaimBook, results: Mapping[str, Any], figures: Mapping[str, str]) -> None:
    """Sec. 5.2 and Sec. 6.1: the fronts, the sets' values at their bounds, the optimized gloves per range.

    Parameters
    ----------
    book : ClaimBook
        Where the claims go.
    results : mapping of str to OptimizationResult
        Each range's front (seed 1).
    figures : mapping of str to str
        Each range's figure of its optimized glove (``"Fig. 5.5"``).
    """

    sec = "Sec. 5.2"
    for name, result in results.items():
        s1, s3 = result.sets["set1"], result.sets["set3"]
        F = result.F
        book.add(
            "Fig. 5.4",
            f"{name} range: the least T_pw and the least T_fw are different designs (a trade-off)",
            s1 != s3 and F[s1, 1] > F[s3, 1] and F[s3, 0] > F[s1, 0],
            f"Set 1 ({F[s1, 0]:.4g}, {F[s1, 1]:.4g}), Set 3 ({F[s3, 0]:.4g}, {F[s3, 1]:.4g})",
            section=sec,
            thesis_text="From Fig. 5.4, we can observe that there is always a trade-off between two objective "
            "functions, i.e., a true minima point of T_{pw} does not coincide with the true minima of T_{fw}.",
        )
    high = results["high"]
    positions = {n: _position(high, "set1", n) for n in ("c_7", "k_7")}
    book.add(
        "Table 5.3",
        "high range: the c_7 and k_7 of the least T_pw (Set 1) sit close to their lower bounds",
        all(p <= NEAR_BOUND for p in positions.values()),
        "positions in their (log) bounds: "
        + ", ".join(f"{n} {p:.1%}" for n, p in positions.items())
        + f" (close: within {NEAR_BOUND:.0%})",
        section=sec,
        thesis_text="From Tables 5.3 we observe that the c_7 and k_7 which minimize palm transmissibility in the ... "
        "high frequency range settle close to the lower bounds",
    )
    for name, table, end in (("low", "Table 5.1", "upper"), ("high", "Table 5.3", "lower")):
        result = results[name]
        pos = {(s, n): _position(result, s, n) for s in ("set1", "set2", "set3") for n in ("k_6", "k_7")}
        ok = all((p >= 1 - NEAR_BOUND) if end == "upper" else (p <= NEAR_BOUND) for p in pos.values())
        book.add(
            table,
            f"{name} range: k_6 and k_7 of Sets 1-3 settle at their {end} bounds",
            ok,
            "positions in their log bounds: "
            + ", ".join(f"Set {s[-1]} {n} {p:.0%}" for (s, n), p in pos.items()),
            section=sec,
            thesis_text="optimum values of k_6 and k_7 settle down to their high and lower bounds for the low and high "
            "frequency ranges respectively.",
        )
    low = results["low"]
    j = low.space.names.index("k_4")
    rank = np.argsort(np.argsort(low.X[:, j]))
    corr = [float(np.corrcoef(rank, np.argsort(np.argsort(low.F[:, i])))[0, 1]) for i in (0, 1)]
    book.add(
        "Table 5.1",
        "low range: along the front, a lower k_4 goes with a lower T_pw and a higher T_fw",
        corr[0] > 0 and corr[1] < 0,
        f"rank correlation of k_4 with T_pw {corr[0]:+.2f} and with T_fw {corr[1]:+.2f} over {len(low.F)} front points",
        section=sec,
        thesis_text="reducing the stiffness of the glove material at the backside of the hand, k_4, will result in a "
        "glove that provides better palm transmissibility, but worse finger transmissibility.",
    )
    _glove_claims(book, results, figures)


def _glove_claims(book: ClaimBook, results: Mapping[str, Any], figures: Mapping[str, str]) -> None:
    """Figs. 5.5-5.7 and Sec. 6.1: each range's optimized glove against the gel glove."""
    from ..metrics.transmissibility import transmissibility, weighted_transmissibility
    from ..metrics.weighting import band_centre_hz

    sec = "Sec. 5.2"
    for name, result in results.items():
        gel = weighted_transmissibility(GEL_GLOVE, name)
        set2 = weighted_transmissibility(result.set_design("set2"), name)
        shares = {site: _band_share(result, site) for site in ("palm", "finger")}
        where = ", ".join(f"T_{s[0]} lower over {_share(v)}" for s, (v, _) in shares.items())
        grid = f"log frequency over the band, {max(n for _, n in shares.values()):,} points at most"
        weighted = f"T_pw {set2.T_pw:.4g} vs {gel.T_pw:.4g}, T_fw {set2.T_fw:.4g} vs {gel.T_fw:.4g}"
        if name == "low":
            book.add(
                figures[name],
                "low range: the optimized glove (Set 2) attenuates more at the fingers than the gel glove",
                set2.T_fw < gel.T_fw,
                f"{weighted}; {where} ({grid})",
                section=sec,
                thesis_text="From Fig. 5.5 we can observe that the anti-vibration glove, with optimum glove "
                "parameters, is more effective at attenuating vibrations in the low frequency region at the fingers",
            )
            lo, hi = (float(x) for x in band_centre_hz(result.bands[[0, -1]]))
            top = float(
                np.max(
                    transmissibility(
                        result.set_design("set2"), midpoints(lo, hi, DRAWN_POINTS, "log")
                    ).finger.relative
                )
            )
            book.add(
                figures[name],
                "low range: the optimized glove isolates rather than amplifies at the fingers",
                top < 1,
                f"largest T_f over the band {top:.4g}",
                section=sec,
                thesis_text="The optimized anti-vibration glove isolates rather than amplifies vibration to the finger "
                "unlike most typical anti-vibration gloves",
            )
        else:
            book.add(
                figures[name],
                f"{name} range: the optimized glove (Set 2) performs better than the gel glove",
                set2.T_pw < gel.T_pw and set2.T_fw < gel.T_fw,
                f"{weighted}; {where} ({grid})",
                section=sec,
                thesis_text="In both the medium and high frequency ranges as seen in Fig. 5.6, the optimal AV glove "
                "performs better than the glove described in Table 4.1.",
            )
    for name, result in results.items():
        shares = {site: _band_share(result, site) for site in ("palm", "finger")}
        book.add(
            figures[name],
            f"{name} range: the optimized glove (Set 2) transmits less than the gel glove at most frequencies of the "
            "band, at the palm and at the fingers",
            all(v > 0.5 for v, _ in shares.values()),
            ", ".join(f"T_{s[0]} lower over {_share(v)}" for s, (v, _) in shares.items())
            + f" of the band (log frequency, {max(n for _, n in shares.values()):,} points at most)",
            section="Sec. 6.1",
            thesis_text="We also observed that for these optimum parameters the transmissibility at most frequencies "
            "were minimum as compared to the parameters of a gel-filled AV glove.",
            recheck=lambda result=result: all(_band_share(result, s, 1)[0] > 0.5 for s in ("palm", "finger")),
        )
