"""The report's summary: what reproduces, what disagrees, what is beyond the thesis (placed after the opening)."""

from __future__ import annotations

from ..report import spelled
from ..studies.claims import READINGS, ClaimBook, depends_on_reading
from .context import Context, Section
from .optimization import SEEDS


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
    tabulated = [r for r in comparison.rows if "tabulated parameters" in r["quantity"]]
    worst_table = max(abs(r["rel_diff"]) for r in tabulated)
    counts = comparison.counts()
    s.record(counts)
    s.record(
        {
            "tabulated": len(tabulated),
            "worst_table": worst_table,
            "rows": len(comparison.rows),
            "claims": len(book.claims),
            "hold": len(book.claims) - len(disagree),
            "disagree": len(disagree),
        }
    )
    s.text(
        f"**What reproduces.** The {len(tabulated)} objectives of Tables 5.1-5.3, evaluated at the "
        f"tabulated parameters, agree within {worst_table:.3%} (largest |rel_diff|). Of the "
        f"{len(comparison.rows)} numbers the thesis states that avglove computes (comparison.csv): "
        + ", ".join(f"{v} {k}" for k, v in counts.items() if v)
        + "."
    )
    s.text(
        f"**What disagrees.** Of the thesis's {len(book.claims)} statements about its figures that avglove "
        f"checks, **{len(book.claims) - len(disagree)} hold** and **{len(disagree)} do not** for the model "
        "(claims.csv, and the next section)."
    )
    s.text(
        f"**Beyond the thesis.** The checks of its text (claims.csv); NSGA-II's convergence over "
        f"{spelled(len(SEEDS))} seeds; "
        "what each optimized glove does outside its band (tradeoffs.csv); vibration absorbers on the "
        "steering wheel (its Chapter 6), with their stability, stroke and what they add beyond their mass; "
        "where the vibration power goes, and gloves optimized for it; which glove parameters matter "
        "across the whole design space (Sobol indices); a glove model identified from a measured "
        "transmissibility and predicted on the wheel."
    )
    _disagreements(s, book)
    return s


def _disagreements(s: Section, book: ClaimBook) -> None:
    """The claims that fail under every reading, and those whose verdict depends on the reading."""
    everywhere = [c for c in book.claims if not c.holds_under]
    depends = [c for c in book.claims if depends_on_reading(c)]
    reports = "; ".join(r.name for r in READINGS if r is next(q for q in READINGS if q.kind == r.kind))
    s.record(
        {"fail_everywhere": len(everywhere), "depend": len(depends), "readings": [r.name for r in READINGS]}
    )
    s.heading("Where the model and the thesis's text disagree")
    s.text(
        f"{len(everywhere)} statements fail under every reading of what the thesis leaves open; the verdicts of "
        f"{len(depends)} depend on the reading. The report's reading is {reports} (claims.csv, holds_under)."
    )
    s.table(
        ["figure", "the thesis's text", "the model gives"],
        [[c.figure, f"{c.section}: {c.thesis_text}", c.evidence] for c in everywhere],
        caption="Fails under every reading. Generated from claims.csv, with the number that decides each.",
    )
    s.table(
        [
            "figure",
            "the thesis's text",
            "holds here",
            "holds under",
            "the model gives (the report's reading)",
        ],
        [
            [
                c.figure,
                f"{c.section}: {c.thesis_text}",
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
