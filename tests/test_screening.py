import numpy as np
import pytest

from avglove import (
    GEL_GLOVE,
    band_centre_hz,
    screening_estimate,
    transmissibility,
    weighted_transmissibility,
)
from avglove.thesis import table_set


def test_weighted_form_is_t_pw_over_medium_and_high():
    s = screening_estimate(GEL_GLOVE)
    assert s.weighted.medium == pytest.approx(weighted_transmissibility(GEL_GLOVE, "medium").T_pw, rel=1e-15)
    assert s.weighted.high == pytest.approx(weighted_transmissibility(GEL_GLOVE, "high").T_pw, rel=1e-15)
    assert (s.weighted.medium_max, s.weighted.high_max) == (0.9, 0.6)


def test_band_mean_form_is_mean_of_relative_palm_transmissibility():
    s = screening_estimate(GEL_GLOVE)
    medium = transmissibility(GEL_GLOVE, band_centre_hz(np.arange(14, 24))).palm.relative
    high = transmissibility(GEL_GLOVE, band_centre_hz(np.arange(23, 32))).palm.relative
    assert s.band_mean.medium == pytest.approx(np.mean(medium), rel=1e-14)
    assert s.band_mean.high == pytest.approx(np.mean(high), rel=1e-14)


def test_verdicts():
    gel = screening_estimate(GEL_GLOVE)
    assert gel.weighted.medium > 0.9 and gel.verdict == "fail" and gel.passed is False
    # The medium-range Set 1 of Table 5.2 has T_pw = 0.8404 <= 0.90; its high-range value decides.
    params, _ = table_set("medium", "set1")
    s = screening_estimate(GEL_GLOVE.replace(**params))
    assert s.weighted.medium <= 0.9
    assert s.weighted.passed == (s.weighted.high <= 0.6)
    batch = screening_estimate(GEL_GLOVE.replace(k_7=[1e5, 4.5e5], c_7=[200.0, 106.0], k_6=[1e5, 4.5e5]))
    assert batch.weighted.medium.shape == (2,)
    assert batch.verdict.shape == (2,)


def test_to_dict_is_labelled():
    d = screening_estimate(GEL_GLOVE).to_dict()
    assert d["verdict"] in ("pass", "fail")
    assert set(d["weighted"]) == {"label", "T_M", "T_H", "T_M_max", "T_H_max", "pass"}
    assert set(d["band_mean"]) == {"label", "TR_M", "TR_H", "TR_M_max", "TR_H_max", "pass"}
    assert "ISO 10819:2013" in d["band_mean"]["label"] and "W_h-weighted" in d["weighted"]["label"]
