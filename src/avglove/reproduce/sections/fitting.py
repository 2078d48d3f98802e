"""Beyond the thesis: a glove model identified from a measured transmissibility (``avglove fit``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...core.parameters import GEL_GLOVE
from ...metrics.transmissibility import weighted_transmissibility
from ...metrics.weighting import RANGES, band_centre_hz, nominal_band_centre_hz
from ...plotting import CI95_Z
from ...report import spelled
from ...studies.fit import CURVE_HZ, EXAMPLE_GLOVE, fit_glove, synthetic_measurement
from ..context import Context, Section

FIT_EXAMPLE = EXAMPLE_GLOVE
"""The worked example's "measured" glove (:data:`avglove.studies.fit.EXAMPLE_GLOVE`)."""
BANDS = (14, 31)
"""The one-third-octave bands of the synthetic measurement."""
NOISE = 0.03
"""Its multiplicative noise."""
SEED = 1
"""Seed of the noise and of the bootstrap."""
CONFIDENCE = 0.95
"""The level of the fit's intervals (``ci95``)."""


RUN_S = 5.1
"""Its time in a full run (s, one core, measured 2026-12-18): the sections that can start together start
longest first (:func:`avglove.reproduce.reproduce`)."""


FIGURES = ("fig_fit", "fig_fit_prediction")
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def section(context: Context) -> Section:
    """A synthetic measured glove, fitted; its parameters and predictions beside the true ones.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section
    """
    s = context.section("fitting")
    true = GEL_GLOVE.replace(**FIT_EXAMPLE)
    bands = np.arange(BANDS[0], BANDS[1] + 1)
    data = synthetic_measurement(true, band_centre_hz(bands), noise=NOISE, rng=SEED, std=True)
    bootstrap = context.settings.fit_bootstrap
    fit = fit_glove(data, bootstrap=bootstrap, rng=np.random.default_rng(SEED))
    s.record(FIT_EXAMPLE)
    s.record({"goodness_of_fit": fit.goodness.to_dict()})
    s.record(
        {
            "bands": bands.size,
            "noise": NOISE,
            "seed": SEED,
            "candidates": fit.settings["candidates"],
            "starts": fit.n_starts,
            "bootstrap": bootstrap,
            "rms_percent": fit.residual_rms_percent,
            "identified": int(fit.identifiable.sum()),
            "parameters": len(fit.names),
            "f_range_hz": (nominal_band_centre_hz(bands[0]), nominal_band_centre_hz(bands[-1])),
            "confidence": CONFIDENCE,
            "z": CI95_Z,
            "curve_hz": CURVE_HZ,
        }
    )
    s.heading("Beyond the thesis: a glove model from a measured transmissibility (avglove fit)")
    s.text(
        "A worked example on a synthetic 'measured' glove: the model's relative T_p and T_f of the gel glove with "
        + ", ".join(f"{k} = {v:g}" for k, v in FIT_EXAMPLE.items())
        + f", in the {bands.size} one-third-octave bands {nominal_band_centre_hz(bands[0]):g}-"
        f"{nominal_band_centre_hz(bands[-1]):g} Hz, times {NOISE:.0%} multiplicative noise (seed {SEED}), with std "
        f"columns. The {spelled(len(fit.names))} "
        f"glove variables of Sec. 5.2 are fitted (weighted least squares on log10 T, {fit.settings['candidates']} "
        f"Sobol candidates screened, the best {fit.n_starts} refined) with a {bootstrap}-refit residual bootstrap. "
        f"Residual RMS {fit.residual_rms_percent:.2g}%; "
        f"{int(fit.identifiable.sum())} of {len(fit.names)} parameters identified (fixed anywhere else "
        "within its bounds with the others refitted, an identified parameter raises the chi-square above "
        f"its {CONFIDENCE:.0%} threshold on both sides). Does the model explain the data? "
        + ("Yes" if fit.model_adequate else "No")
        + f": {fit.goodness.reason}."
        + ("" if fit.model_adequate else " The intervals below are conditional on a model that does not fit.")
    )
    rows = []
    for j, name in enumerate(fit.names):
        value = float(true[name])
        lo, hi = fit.ci95[j]
        rows.append(
            [
                name,
                value,
                float(fit.values[j]),
                f"{lo:.4g}-{hi:.4g}",
                "yes" if lo <= value <= hi else "no",
                "yes" if fit.identifiable[j] else "no",
                fit.reasons[j],
            ]
        )
    level = f"{CONFIDENCE:.0%}"
    s.table(
        [
            "parameter",
            "true",
            "fitted",
            f"{level} interval (bootstrap)",
            "holds the true",
            "identifiable",
            "why",
        ],
        rows,
        caption="The recovered parameters beside the true ones. A parameter the data cannot identify "
        "has a wide interval or none worth the name; its fitted value is not a measurement of it.",
    )
    _prediction_table(s, fit, true, level)
    s.figure(
        "fig_fit",
        fit.plot(),
        f"The synthetic measurement ({level}: {CI95_Z:g} std) and the fitted curves, and the residuals; the "
        "title says whether the model explains the data.",
        fit.columns(),
    )
    curves = {"frequency_hz": fit.curves["frequency_hz"]}
    for site in ("palm", "finger"):
        curves[site] = fit.curves[site]
        curves[f"{site}_low"], curves[f"{site}_high"] = fit.curves[f"{site}_ci95"]
    s.figure(
        "fig_fit_prediction",
        fit.plot_prediction(),
        f"The fitted glove over {CURVE_HZ[0]:g}-{CURVE_HZ[1]:g} Hz with its {level} band, "
        f"and its T_pw, T_fw per range with their {level} intervals.",
        curves,
    )
    return s


def _prediction_table(s: Section, fit: Any, true: Any, level: str) -> None:
    """The fitted glove's T_pw, T_fw per range with their intervals, beside the true glove's; extrapolated or not."""
    truth = {name: weighted_transmissibility(true, name) for name in RANGES}
    s.table(
        ["range", "T_pw true", "T_pw fitted", level, "T_fw true", "T_fw fitted", level, "extrapolated"],
        [
            [
                name,
                truth[name].T_pw,
                v["T_pw"],
                f"{v['T_pw_ci95'][0]:.4g}-{v['T_pw_ci95'][1]:.4g}",
                truth[name].T_fw,
                v["T_fw"],
                f"{v['T_fw_ci95'][0]:.4g}-{v['T_fw_ci95'][1]:.4g}",
                (
                    f"yes: {len(v['bands_outside_hz'])} band{'s' if len(v['bands_outside_hz']) > 1 else ''} "
                    f"outside the measured {v['measured_hz'][0]:.4g}-{v['measured_hz'][1]:.4g} Hz"
                )
                if v["extrapolated"]
                else "no",
            ]
            for name, v in fit.performance.items()
        ],
        caption=f"The prediction on the steering wheel: T_pw and T_fw per range of the fitted glove, with {level} "
        "intervals from the bootstrap's parameter sets, beside those of the true glove. A range with bands "
        "outside the measured frequencies is extrapolated: the model, not the data, speaks there.",
    )
