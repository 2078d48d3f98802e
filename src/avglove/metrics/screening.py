"""A model-based ISO 10819 screening estimate of the palm transmissibility.

ISO 10819 calls a glove anti-vibration when its palm transmissibility is at
most 0.90 over the medium range (25-200 Hz) and at most 0.60 over the high
range (200-1250 Hz). Two forms are computed from the model, each labelled:

``weighted`` (the thesis's form, Sec. 2.3 and Eqs. 5.1-5.3)
    ``T_M = T_pw`` over bands 14..23 and ``T_H = T_pw`` over bands 23..31:
    ratios of W_h-weighted r.m.s. palm accelerations with and without the
    glove (the ISO 10819:1996 style spectra M and H).
``band_mean`` (ISO 10819:2013)
    ``TR_M`` and ``TR_H``: the arithmetic means of the unweighted relative palm
    transmissibility ``T_p`` at the centre frequencies ``10**(n/10)`` Hz of the
    same bands (25-200 Hz and 200-1250 Hz).

This is an estimate from a lumped model of one average hand, not a
certification: the standard prescribes a measurement on test subjects.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import AvgloveError
from ..results import jsonable, scalar_or_array
from ..thesis import thesis_values
from .transmissibility import TransmissibilityResult, transmissibility
from .weighting import RANGES, band_centre_hz, band_numbers

__all__ = ["ScreeningCriterion", "ScreeningResult", "screening_estimate", "LIMITS", "SCREENING_CENTRES_HZ"]

_ISO = thesis_values()["iso_10819_screening"]
LIMITS: Mapping[str, float] = {"medium": float(_ISO["T_M_max"]), "high": float(_ISO["T_H_max"])}
"""Largest allowed palm transmissibility: medium 0.90, high 0.60 (ISO 10819)."""

SCREENING_CENTRES_HZ = band_centre_hz(np.arange(RANGES["medium"][0], RANGES["high"][1] + 1))
"""The band centres the screening reads (Hz): bands 14 to 31, the medium and high ranges together."""


@dataclass(frozen=True, eq=False)
class ScreeningCriterion:
    """One form of the screening: the medium and high values, limits and verdict.

    Attributes
    ----------
    convention : str
        ``"weighted"`` or ``"band_mean"``.
    label : str
        A one-line description of the form.
    medium, high : float or ndarray
        ``T_M`` and ``T_H`` (weighted) or ``TR_M`` and ``TR_H`` (band mean).
    medium_max, high_max : float
        The limits 0.90 and 0.60.

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> c = screening_estimate(GEL_GLOVE).weighted
    >>> c.convention, c.medium_max, c.high_max
    ('weighted', 0.9, 0.6)
    """

    convention: str
    label: str
    medium: Any
    high: Any
    medium_max: float
    high_max: float

    @property
    def passed(self) -> Any:
        """``medium <= medium_max`` and ``high <= high_max`` (bool or bool array)."""
        verdict = (np.asarray(self.medium) <= self.medium_max) & (np.asarray(self.high) <= self.high_max)
        return bool(verdict) if verdict.ndim == 0 else verdict

    def to_dict(self) -> dict[str, Any]:
        names = ("T_M", "T_H") if self.convention == "weighted" else ("TR_M", "TR_H")
        return {
            "label": self.label,
            names[0]: jsonable(self.medium),
            names[1]: jsonable(self.high),
            f"{names[0]}_max": self.medium_max,
            f"{names[1]}_max": self.high_max,
            "pass": jsonable(self.passed),
        }


@dataclass(frozen=True, eq=False)
class ScreeningResult:
    """The screening estimate in both conventions.

    The overall :attr:`verdict` follows the thesis's ``weighted`` form.

    Attributes
    ----------
    weighted : ScreeningCriterion
        The thesis's form: W_h-weighted ``T_pw`` over the medium and high ranges.
    band_mean : ScreeningCriterion
        The ISO 10819:2013 form: the arithmetic band mean of the unweighted ``T_p``.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, screening_estimate
    >>> result = screening_estimate(GEL_GLOVE)
    >>> result.verdict, round(float(result.band_mean.high), 3)
    ('fail', 0.57)
    """

    weighted: ScreeningCriterion
    band_mean: ScreeningCriterion

    @property
    def passed(self) -> Any:
        """The thesis's (weighted) verdict."""
        return self.weighted.passed

    @property
    def verdict(self) -> Any:
        """``"pass"`` or ``"fail"`` by the weighted form (an array of them for a batch)."""
        passed = np.asarray(self.passed)
        words = np.where(passed, "pass", "fail")
        return str(words) if words.ndim == 0 else words

    def to_dict(self) -> dict[str, Any]:
        return {
            "verdict": jsonable(self.verdict),
            "weighted": self.weighted.to_dict(),
            "band_mean": self.band_mean.to_dict(),
            "note": "model-based screening estimate, not an ISO 10819 certification",
        }


def screening_estimate(
    params: Mapping[str, Any] | None, *, response: TransmissibilityResult | None = None
) -> ScreeningResult:
    """Estimate the ISO 10819 screening of a glove from the model.

    Both forms read the relative palm transmissibility at the centres of bands 14 to 31, solved once.

    Parameters
    ----------
    params : Parameters or mapping, or None
        Parameter values (arrays give leading batch axes); None when ``response`` is given.
    response : TransmissibilityResult, optional
        The design's transmissibility already solved at (at least) those band centres, e.g. with a
        curve: nothing is solved again. Without it, they are solved here.

    Returns
    -------
    ScreeningResult
        Both conventions, each with its values, limits and verdict.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, screening_estimate
    >>> s = screening_estimate(GEL_GLOVE)
    >>> s.weighted.medium_max, s.weighted.high_max
    (0.9, 0.6)
    """
    lo = RANGES["medium"][0]
    centres = SCREENING_CENTRES_HZ
    if response is None and params is None:
        raise AvgloveError("screening_estimate needs the parameters or their solved response")
    solved = (response if response is not None else transmissibility(params, centres)).at(centres)
    medium, high = solved.weighted("medium"), solved.weighted("high")
    weighted = ScreeningCriterion(
        convention="weighted",
        label="thesis form: W_h-weighted relative palm transmissibility T_pw, "
        "bands 14-23 (25-200 Hz) and 23-31 (200-1250 Hz)",
        medium=medium.T_pw,
        high=high.T_pw,
        medium_max=LIMITS["medium"],
        high_max=LIMITS["high"],
    )
    bands = {name: band_numbers(name) for name in ("medium", "high")}
    palm = solved.palm.relative
    means = {name: np.mean(palm[..., b - lo], axis=-1) for name, b in bands.items()}
    band_mean = ScreeningCriterion(
        convention="band_mean",
        label="ISO 10819:2013 form: arithmetic mean of the unweighted relative palm "
        "transmissibility T_p over the bands 25-200 Hz (TR_M) and 200-1250 Hz (TR_H)",
        medium=scalar_or_array(means["medium"]),
        high=scalar_or_array(means["high"]),
        medium_max=LIMITS["medium"],
        high_max=LIMITS["high"],
    )
    return ScreeningResult(weighted=weighted, band_mean=band_mean)
