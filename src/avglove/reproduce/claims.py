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
from typing import Any

import numpy as np

from ..results import TabularResult
from ..studies.parametric import (
    DAMPING_RANGE_N_S_M,
    SPREAD,
)
from ..thesis import thesis_quotes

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
    "quote",
    "thesis_trends",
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


def quote(key: str) -> str:
    """The thesis's own words for a claim, from the shipped ``data/thesis_quotes.json``.

    Parameters
    ----------
    key : str
        The quotation's key (the figure or table the statement is about, and what it says).

    Returns
    -------
    str
        The words as printed in the thesis (its markup kept, ``m_{g4}``).

    Raises
    ------
    KeyError
        For a key the file does not hold.

    Examples
    --------
    >>> quote("fig_4_1_agreement")[:40]
    'From Fig. 4.1, we can observe that there'
    """
    quotes = thesis_quotes()["quotes"]
    if key not in quotes:
        raise KeyError(f"no thesis quotation {key!r} in data/thesis_quotes.json")
    return quotes[key]


def thesis_trends() -> list[dict[str, Any]]:
    """Sec. 4.2's trends on Figs. 4.4-4.5, as shipped data: per swept parameter, its intervals.

    Returns
    -------
    list of dict
        Each ``{"parameter", "site", "figure", "intervals"}``, the intervals ``{"direction", "lo_hz",
        "hi_hz", "quote"}`` (``direction``: ``"decreases"``, ``"increases"`` or ``"no trend"``; ``quote``: a
        key of :func:`quote`), in the thesis's order.

    Examples
    --------
    >>> first = thesis_trends()[0]
    >>> first["parameter"], first["intervals"][0]["direction"], first["intervals"][0]["lo_hz"]
    ('m_g4', 'decreases', 3)
    """
    return thesis_quotes()["trends"]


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
    ['damping to 1e5 N s/m', 'damping to 1000 N s/m', 'damping to 1e6 N s/m']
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
    Reading("damping to 1e6 N s/m", "damping", damping_max=1e6),
)
"""The readings; the report's is the first of each kind: one parameter at a time from 0.25x to 4x its Table 4.1
value, and damping from 0.01 to 1e5 N s/m (the thesis's axes); a decade more of damping is a reading too, for
the statements about where a curve settles (Fig. 4.7c's "then rises to a constant")."""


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

    def add_across(
        self,
        figure: str,
        claim: str,
        outcomes: Mapping[str, tuple[bool, str]],
        *,
        section: str = "",
        thesis_text: str = "",
    ) -> Claim:
        """Add a claim decided on several cases (hands): it holds where it holds on every one.

        ``outcomes`` is ``{case: (holds, evidence)}``; ``holds_under`` lists the cases on which it holds, and
        the evidence is each case's, the cases where it fails first.

        Examples
        --------
        >>> book = ClaimBook()
        >>> c = book.add_across("Table 5.1", "x", {"thesis": (True, "0.9 < 1"), "other": (False, "1.1 > 1")})
        >>> c.holds, c.holds_under, c.evidence
        (False, ('thesis',), 'not on other: 1.1 > 1; on thesis: 0.9 < 1')
        """
        failing = [f"{case}: {text}" for case, (ok, text) in outcomes.items() if not ok]
        holding = [f"{case}: {text}" for case, (ok, text) in outcomes.items() if ok]
        evidence = "; ".join(
            ([f"not on {'; '.join(failing)}"] if failing else [])
            + ([f"on {'; '.join(holding)}"] if holding else [])
        )
        entry = Claim(
            figure,
            claim,
            all(ok for ok, _ in outcomes.values()),
            evidence,
            section,
            thesis_text,
            tuple(case for case, (ok, _) in outcomes.items() if ok),
        )
        self.claims.append(entry)
        return entry

    def decider(self, section: str, kind: str) -> Callable[..., Claim]:
        """``add(figure, claim, thesis_text, decide)``: :meth:`decide` for the claims of one section and kind."""

        def add(
            figure: str, claim: str, thesis_text: str, decide: Callable[[Reading, int], tuple[bool, str]]
        ) -> Claim:
            return self.decide(figure, claim, section, thesis_text, kind, decide)

        return add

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


def grid_words(lo: float, hi: float, axis: str, n: int, unit: str = "Hz") -> str:
    what = "frequency" if unit == "Hz" else "damping"
    return f"{axis} {what} over {lo:g}-{hi:g} {unit}, {n:,} points"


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


def value_words(v: float | None) -> str:
    return "none (at an end of the range)" if v is None else f"{v:.4g}"


def share_words(x: float) -> str:
    return f"{x:.0%}" if x == 0 or x >= 0.01 else f"{x:.2%}"
