import numpy as np
import pytest

from avglove import (
    RANGES,
    FrequencyError,
    band_centre_hz,
    band_numbers,
    nominal_band_centre_hz,
    wh_weighting,
)
from avglove.metrics.weighting import wh_constants, wh_filter


def test_wh_matches_iso_5349_1_table_a2(thesis):
    table = {int(n): v for n, v in thesis["iso_5349_1_table_A2_Wh"].items()}
    assert sorted(table) == list(range(8, 32))
    bands = np.array(sorted(table))
    expected = np.array([table[n] for n in bands])
    computed = wh_weighting(band_centre_hz(bands))
    np.testing.assert_allclose(computed, expected, rtol=5e-3, err_msg="W_h against ISO 5349-1 Table A.2")


def test_wh_constants_are_read_from_thesis_values():
    c = wh_constants()
    assert c["f1_hz"] == pytest.approx(10**0.8, rel=1e-15)
    assert c["f2_hz"] == pytest.approx(10**3.1, rel=1e-15)
    assert c["f3_hz"] == c["f4_hz"] == pytest.approx(100 / (2 * np.pi), rel=1e-15)
    assert c["Q1"] == c["Q2"] == pytest.approx(2**-0.5, rel=1e-15)
    assert (c["Q4"], c["K"]) == (0.64, 1.0)


def test_wh_filter_is_the_product_of_the_iso_8041_stages():
    """Independent evaluation of |H_h H_l H_t| at s = i w, including bands 6 and 7."""
    c = wh_constants()
    f = band_centre_hz(np.arange(0, 44))
    s = 2j * np.pi * f
    w1, w2, w3, w4 = (2 * np.pi * c[k] for k in ("f1_hz", "f2_hz", "f3_hz", "f4_hz"))
    high = s**2 / (s**2 + w1 * s / c["Q1"] + w1**2)
    low = w2**2 / (s**2 + w2 * s / c["Q2"] + w2**2)
    trans = c["K"] * (1 + s / w3) / (1 + s / (c["Q4"] * w4) + (s / w4) ** 2)
    np.testing.assert_allclose(wh_weighting(f), np.abs(high * low * trans), rtol=1e-12)
    b, a = wh_filter()
    assert b.shape == (4,) and a.shape == (7,)


def test_wh_is_scipy_signal_freqs_of_the_filter_to_the_last_bit():
    """The weighting evaluates the filter as scipy.signal.freqs does, without importing it."""
    from scipy import signal

    f = np.concatenate([np.geomspace(1e-3, 1e5, 2001), 10 ** (np.arange(0, 44) / 10)])
    _, h = signal.freqs(*wh_filter(), worN=2 * np.pi * f)
    np.testing.assert_array_equal(wh_weighting(f), np.abs(h))


def test_wh_shape_and_asymptotes():
    assert wh_weighting(np.ones((2, 3)) * 10).shape == (2, 3)
    assert wh_weighting(0.01) < 1e-5 and wh_weighting(1e5) < 1e-4
    assert 0.9 < wh_weighting(10.0) < 1.0


def test_band_centres_and_nominal_labels():
    assert band_centre_hz(30) == pytest.approx(1000.0, rel=1e-15)
    np.testing.assert_allclose(band_centre_hz([6, 14, 23, 31]), [3.981, 25.12, 199.5, 1259], rtol=1e-3)
    assert nominal_band_centre_hz(range(6, 15)).tolist() == [4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0]
    assert nominal_band_centre_hz([23, 31]).tolist() == [200.0, 1250.0]
    ratio = nominal_band_centre_hz(np.arange(0, 40)) / band_centre_hz(np.arange(0, 40))
    assert np.all(np.abs(ratio - 1) < 0.03)


def test_named_ranges_follow_the_band_numbers():
    assert dict(RANGES) == {"low": (6, 14), "medium": (14, 23), "high": (23, 31)}
    assert band_numbers("medium").tolist() == list(range(14, 24))
    assert band_numbers((20, 22)).tolist() == [20, 21, 22]


@pytest.mark.parametrize(
    "bands, message",
    [
        ("mid", "range = 'mid' is not a named range; allowed: low, medium, high"),
        ((14.5, 20), "two integer band numbers"),
        ((20, 14), "need 0 <= first <= last <= 43"),
        ((-1, 5), "need 0 <= first"),
        ((1, 50), "<= 43"),
        (7, "give a range name or two integer band numbers"),
    ],
)
def test_bad_band_ranges(bands, message):
    with pytest.raises(FrequencyError, match=message.replace("(", r"\(").replace(")", r"\)")):
        band_numbers(bands)
