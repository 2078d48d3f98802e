"""The report's summary: what reproduces, what disagrees, what is beyond the thesis (placed after the opening)."""

from __future__ import annotations

from ..report import spelled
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
    s.heading("Where the model and the thesis's text disagree")
    s.table(
        ["figure", "the thesis's text (in short)", "the model gives"],
        [[c.figure, c.claim, c.evidence] for c in disagree],
        caption="Generated from claims.csv: every statement that does not hold for the model, with the "
        "number that decides it. The figures below show the same data.",
    )
    return s
