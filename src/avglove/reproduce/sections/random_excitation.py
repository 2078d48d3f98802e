"""Fig. 3.2, model side: the relative transmissibility estimated from a random base excitation."""

from __future__ import annotations

import numpy as np

from ...core.parameters import GEL_GLOVE
from ...studies.random_excitation import random_transmissibility
from ..context import Context, Section

SEED = 1
"""Seed of the random record."""
ERROR_BAND_HZ = (10.0, 500.0)
"""Where the estimate is compared with the analytical curve (Hz)."""
MIN_COHERENCE = 0.99
"""Least coherence of a compared frequency."""


FIGURES = ("fig_3_2_random_excitation",)
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def section(context: Context) -> Section:
    """A band-limited Gaussian record through both models, H1 against the analytical curve.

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
    >>> s.facts['duration_s'], s.facts['worst_error'] < 0.05
    (10.0, True)
    """
    s = context.section("random_excitation")
    s.heading("Model validation with random excitation (Fig. 3.2, model side)")
    rng = np.random.default_rng(SEED)
    random = random_transmissibility(GEL_GLOVE, rng=rng, duration_s=context.settings.random_duration_s)
    t = random.settings
    s.record(t)
    s.record({"seed": SEED})
    lo, hi = ERROR_BAND_HZ
    s.record({"error_band_hz": ERROR_BAND_HZ, "min_coherence": MIN_COHERENCE})
    worst = s.fact("worst_error", random.worst_error(lo, hi, MIN_COHERENCE))
    s.text(
        f"Band-limited Gaussian base acceleration, flat PSD {t['psd']} (m/s^2)^2/Hz over {t['band_hz'][0]:g}-"
        f"{t['band_hz'][1]:g} Hz, {t['duration_s']:g} s at {t['fs_hz']:g} Hz (seed {SEED}), both models simulated "
        f"by exact discretization; H1 with {t['n_averages']} Welch averages. Largest deviation from the analytical "
        f"relative transmissibility, {lo:g}-{hi:g} Hz where coherence > {MIN_COHERENCE:g}: **{worst:.2%}**. The measured "
        "curves of Fig. 3.2 are not in the thesis: `avglove compare --measured FILE` overlays your own data."
    )
    s.figure(
        "fig_3_2_random_excitation",
        random.plot(),
        "Fig. 3.2 (model side): relative transmissibility of the gel glove at (a) the palm and (b) the "
        "fingers, estimated from random excitation and analytical.",
        random.columns(),
    )
    return s
