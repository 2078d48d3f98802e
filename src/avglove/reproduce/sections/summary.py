"""The report's summary: what reproduces, what disagrees, what is beyond the thesis (placed after the opening)."""

from __future__ import annotations

from typing import Any

from ...metrics.weighting import RANGES, nominal_band_centre_hz
from ...report import spelled
from ..claims import READINGS, ClaimBook, depends_on_reading
from ..comparison import SOURCES
from ..context import Context, Section
from .optimization import SEEDS

NEEDS = "all"
"""It reads every section that runs before it (their comparison rows and claims among them)."""


SHOWN_AFTER = "introduction"
"""The report shows the summary right after its opening, though it is computed last."""


def section(context: Context) -> Section:
    """Generated from every other section's comparison rows and claims.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section
    """
    s = context.section("summary")
    comparison = context.comparison()
    book = context.claims()
    disagree = book.disagreements
    s.heading("Summary")
    _reproduces(s, context, comparison)
    everywhere = sum(not c.holds_under for c in book.claims)
    depends = sum(depends_on_reading(c) for c in book.claims)
    across = sum(bool(c.holds_under) and not depends_on_reading(c) for c in disagree)
    s.record(
        {
            "claims": len(book.claims),
            "hold": len(book.claims) - len(disagree),
            "disagree": len(disagree),
            "everywhere": everywhere,
            "depends": depends,
            "across": across,
        }
    )
    s.text(
        f"**What disagrees.** Of the thesis's {len(book.claims)} statements about its figures that avglove "
        f"checks, **{len(book.claims) - len(disagree)} hold** and **{len(disagree)} do not** for the model under the "
        f"report's reading; {everywhere} fail under every reading of what the thesis leaves open, the verdicts "
        f"of {depends} depend on it, and {across} hold on some of the hands of the section on other hands but not "
        "on every one (claims.csv, and the next section)."
    )
    _glove_maker(s, context)
    _hands(s, context)
    s.text(
        f"**Beyond the thesis.** The checks of its text (claims.csv); NSGA-II's convergence over "
        f"{spelled(len(SEEDS))} seeds; "
        "what each optimized glove does outside its band (tradeoffs.csv); vibration absorbers on the "
        "steering wheel (its Chapter 6), with their stability, stroke and what they add beyond their mass; "
        "where the vibration power goes, and gloves optimized for it; which glove parameters matter "
        "across the whole design space (Sobol indices); a glove model identified from a measured "
        "transmissibility and predicted on the wheel; the published hand-arm models beside the thesis's, every "
        "hand against ISO 10068, and which of the thesis's conclusions hold on every hand."
    )
    _disagreements(s, book)
    return s


def _reproduces(s: Section, context: Context, comparison: Any) -> None:
    """What reproduces: the tabulated objectives under each convention, and the status counts per source."""
    tabulated = [r for r in comparison.rows if "tabulated parameters" in r["quantity"]]
    worst = max(abs(r["rel_diff"]) for r in tabulated)
    conventions = context.results_of("optimization")["conventions"]
    ours = next(iter(conventions))
    best = max(conventions, key=conventions.get)
    counts = {source: comparison.counts(source) for source in SOURCES}
    s.record({"tabulated": len(tabulated), "worst_table": worst, **conventions})
    s.record({f"{source}: {k}": v for source, c in counts.items() for k, v in c.items()})
    s.record({f"{source} rows": sum(c.values()) for source, c in counts.items()})
    thesis, iso = counts["thesis"], counts["ISO 5349-1"]
    agree = sum(r["status"] == "agrees" for r in tabulated)
    s.record({"agree": agree})
    s.text(
        f"**What reproduces.** The {len(tabulated)} objectives of Tables 5.1-5.3, evaluated at the tabulated "
        f"parameters ({ours}, avglove's convention), agree within {worst:.3%} (largest |rel_diff|); {agree} of them "
        "to the digit the thesis prints once the rounding of its printed parameters is allowed for. Evaluated with "
        f"{best}, {conventions[best]} reproduce to the printed digit"
        + (": the thesis's numbers follow that convention more closely" if best != ours else "")
        + f". Of the {sum(thesis.values())} numbers the thesis states that avglove computes (comparison.csv): "
        + ", ".join(f"{v} {k}" for k, v in thesis.items() if v)
        + f"; of the {sum(iso.values())} values of ISO 5349-1 Table A.2 beside them: "
        + ", ".join(f"{v} {k}" for k, v in iso.items() if v)
        + "."
    )


def _glove_maker(s: Section, context: Context) -> None:
    """What a glove maker needs: the resonances outside the band, the screening, the power into the fingers."""
    rows = context.results_of("tradeoffs")["trade_offs"].rows
    parts = []
    for name in RANGES:
        lo, hi = (nominal_band_centre_hz(b) for b in RANGES[name])
        ours = next(r for r in rows if r["glove"] == f"avglove {name} Set 2")
        thesis = [r for r in rows if r["optimized_for"] == name and not r["glove"].startswith("avglove")]
        t_f = [r["max_T_f_outside"] for r in thesis]
        s.record(
            {
                f"{name}_band": (lo, hi),
                f"{name}_ours": {k: v for k, v in ours.items() if k != "glove"},
                f"{name}_thesis_T_f": t_f,
            }
        )
        parts.append(
            f"{name} range ({lo:g}-{hi:g} Hz): avglove's Set 2 reaches T_f = {ours['max_T_f_outside']:.3g} at "
            f"{ours['max_T_f_outside_at_hz']:.4g} Hz and T_p = {ours['max_T_p_outside']:.3g} at "
            f"{ours['max_T_p_outside_at_hz']:.4g} Hz outside its band; the thesis's Sets 1-3 reach T_f = "
            f"{min(t_f):.3g}-{max(t_f):.3g}"
        )
    screen = context.results_of("screening")["screen"]
    forms = {"weighted": screen.weighted, "band-mean": screen.band_mean}
    s.record({f"{k} {m}": getattr(c, m) for k, c in forms.items() for m in ("medium", "high")})
    verdicts = "; ".join(
        f"{'the thesis' if k == 'weighted' else 'the 2013 edition'}'s {k} form: "
        f"{'passes' if c.passed else 'fails'} (medium {c.medium:.3g}, high {c.high:.3g})"
        for k, c in forms.items()
    )
    rises = [r for r in context.results_of("power")["vpa"] if r["fingers"] > 1]
    s.record({f"{r['range']} {r['glove']}": (r["glove"], r["fingers"]) for r in rises})
    power = "; ".join(f"{r['range']} range, {r['glove']}: {r['fingers']:.3g}x" for r in rises) or "none"
    s.text(
        "**For a glove maker.** What each optimized glove transmits outside the band it was optimized for "
        "(tradeoffs.csv): "
        + "; ".join(parts)
        + f". The gel glove and the ISO 10819 screening estimate: {verdicts}. "
        f"Where a glove raises the vibration power into the fingers above the bare hand's (VPA fingers above 1): "
        f"{power}."
    )


def _hands(s: Section, context: Context) -> None:
    """How the thesis's hand compares with ISO 10068, and which optimization conclusions hold on every hand."""
    hands = context.results_of("hands")
    thesis = hands["iso_checks"]["thesis"]
    outside = [row for row in thesis["centres"] if not row["modulus_inside"]]
    conclusions = hands["conclusions"]
    every = [c for c in conclusions if c.holds]
    thesis_only = [c for c in conclusions if not c.holds and c.holds_under == ("thesis",)]
    some = [c for c in conclusions if not c.holds and c.holds_under != ("thesis",)]
    s.record(
        {
            "thesis_iso": {k: v for k, v in thesis.items() if k != "centres"},
            "thesis_outside": [(r["frequency_hz"], r["modulus_excess"]) for r in outside],
            "n_hands": len(hands["hands"]),
            "conclusions": len(conclusions),
            "on_every_hand": len(every),
        }
    )

    def listed(claims: list[Any]) -> str:
        return "; ".join(c.claim for c in claims) or "none"

    s.text(
        f"**Other hands.** The thesis's hand against the ISO 10068 {thesis['axis']} range: |Z| inside at "
        f"{thesis['modulus_inside']} of its {thesis['n']} centres"
        + (
            " (outside at "
            + ", ".join(f"{r['frequency_hz']:g} Hz, {r['modulus_excess']:+.0%}" for r in outside)
            + ")"
            if outside
            else ""
        )
        + f", the phase at {thesis['phase_inside']}. Of the thesis's {len(conclusions)} optimization conclusions "
        f"checked on {len(hands['hands'])} hands (the published presets and hands fitted to the ISO means), "
        f"{len(every)} hold on every hand: {listed(every)}. On the thesis's hand only: {listed(thesis_only)}. "
        f"On some hands, not all: {listed(some)} (claims.csv, holds_under, names them)."
    )


def _disagreements(s: Section, book: ClaimBook) -> None:
    """The claims that fail under every reading, and those whose verdict depends on the reading."""
    everywhere = [c for c in book.claims if not c.holds_under]
    depends = [c for c in book.claims if depends_on_reading(c)]
    across = [c for c in book.disagreements if c.holds_under and not depends_on_reading(c)]
    reports = "; ".join(r.name for r in READINGS if r is next(q for q in READINGS if q.kind == r.kind))
    s.record(
        {
            "fail_everywhere": len(everywhere),
            "depend": len(depends),
            "across": len(across),
            "readings": [r.name for r in READINGS],
        }
    )
    s.heading("Where the model and the thesis's text disagree")
    s.text(
        f"{len(everywhere)} statements fail under every reading of what the thesis leaves open; the verdicts of "
        f"{len(depends)} depend on the reading; {len(across)} hold on some hands, not on every one. The report's "
        f"reading is {reports} (claims.csv, holds_under)."
    )
    s.table(
        ["figure", "the thesis's text", "tested", "the model gives"],
        [[c.figure, f"{c.section}: {c.thesis_text}", c.claim, c.evidence] for c in everywhere],
        caption="Fails under every reading. Generated from claims.csv, with the number that decides each.",
    )
    s.table(
        [
            "figure",
            "the thesis's text",
            "tested",
            "holds here",
            "holds under",
            "the model gives (the report's reading)",
        ],
        [
            [
                c.figure,
                f"{c.section}: {c.thesis_text}",
                c.claim,
                "yes" if c.holds else "no",
                "; ".join(c.holds_under),
                c.evidence,
            ]
            for c in depends
        ],
        caption="Depends on the reading, one of: "
        + "; ".join(r.name for r in READINGS)
        + ". A spread is the "
        "factors on the Table 4.1 value a parametric sweep spans; 'pairs proportional' moves the glove parameters the "
        "thesis pairs together (Chapter 4 says it keeps them proportional); the damping study runs to the value "
        "named. The figures below show the report's reading.",
    )
    s.table(
        ["figure", "the thesis's text", "tested", "holds on", "the model gives"],
        [
            [c.figure, f"{c.section}: {c.thesis_text}", c.claim, "; ".join(c.holds_under), c.evidence]
            for c in across
        ],
        caption="Holds on some hands, not on every one (the section on other hands): the hands it holds on, and each "
        "hand's numbers, those where it fails first.",
    )
