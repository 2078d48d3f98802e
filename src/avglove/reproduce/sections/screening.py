"""The ISO 10819 screening estimate of the gel glove, in the thesis's form and the 2013 edition's."""

from __future__ import annotations

from ...core.parameters import GEL_GLOVE
from ...metrics.screening import LIMITS, screening_estimate
from ...metrics.weighting import RANGES, nominal_band_centre_hz
from ..context import Context, Section


def _span(name: str) -> str:
    lo, hi = RANGES[name]
    return f"{nominal_band_centre_hz(lo):g}-{nominal_band_centre_hz(hi):g} Hz"


def section(context: Context) -> Section:
    """Both forms of the screening with their values, limits and verdicts.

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
    >>> section(context).facts['medium_limit'], section(context).facts['high_limit']
    (0.9, 0.6)
    """
    s = context.section("screening")
    s.heading("ISO 10819 screening estimate")
    screen = screening_estimate(GEL_GLOVE)
    s.results["screen"] = screen
    s.record({f"{name}_limit": LIMITS[name] for name in LIMITS})
    s.record({f"{name}_bands": RANGES[name] for name in LIMITS})
    s.record({f"{name}_hz": tuple(nominal_band_centre_hz(b) for b in RANGES[name]) for name in LIMITS})
    medium, high = RANGES["medium"], RANGES["high"]
    s.table(
        ["form", f"medium ({_span('medium')})", f"high ({_span('high')})", "verdict"],
        [
            [c.label, c.medium, c.high, "pass" if c.passed else "fail"]
            for c in (screen.weighted, screen.band_mean)
        ],
        caption="The gel glove of Table 4.1, a model-based estimate, not a certification. Both forms use the "
        f"limits the thesis quotes (Sec. 2.3), {LIMITS['medium']:.2f} over the medium and {LIMITS['high']:.2f} "
        f"over the high range, over bands {medium[0]}-{medium[1]} ({_span('medium')}) and "
        f"{high[0]}-{high[1]} ({_span('high')}), the ranges and limits of ISO 10819:2013. The "
        "weighted form is the thesis's (W_h-weighted ratios, Eqs. 5.1-5.3, in the style of the 1996 "
        "edition's spectra M and H); the band-mean form is the 2013 edition's unweighted band mean.",
    )
    return s
