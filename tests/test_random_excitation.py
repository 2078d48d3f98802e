import json

import numpy as np
import pytest
from scipy import signal

from avglove import GEL_GLOVE, AvgloveError
from avglove.cli import main
from avglove.excitation import band_limited_noise
from avglove.metrics.spectral import h1_estimate
from avglove.studies.random_excitation import random_transmissibility


def test_noise_has_the_requested_flat_psd_inside_the_band_only():
    e = band_limited_noise(60.0, 4000.0, psd=3.0, band_hz=(20.0, 800.0), rng=np.random.default_rng(3))
    f, G = signal.welch(e.acceleration_m_s2, fs=4000.0, nperseg=4096)
    inside = (f > 40) & (f < 780)
    assert np.mean(G[inside]) == pytest.approx(3.0, rel=0.01)
    assert np.max(G[(f > 900)]) < 1e-3 * 3.0
    assert e.acceleration_m_s2.var() == pytest.approx(3.0 * 780.0, rel=0.02)
    assert e.rms_m_s2 == pytest.approx(np.sqrt(3.0 * 780.0))


def test_noise_is_seeded():
    a = band_limited_noise(2.0, 1000.0, rng=np.random.default_rng(5), band_hz=(4, 400)).acceleration_m_s2
    b = band_limited_noise(2.0, 1000.0, rng=np.random.default_rng(5), band_hz=(4, 400)).acceleration_m_s2
    c = band_limited_noise(2.0, 1000.0, rng=np.random.default_rng(6), band_hz=(4, 400)).acceleration_m_s2
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"fs_hz": 2000.0}, "fs = 2000.0 Hz cannot resolve the band up to 1250.0 Hz"),
        ({"band_hz": (500.0, 100.0)}, r"band = \(500.0, 100.0\) Hz is not allowed"),
        ({"psd": 0.0}, "psd = 0.0 is not allowed"),
        ({"duration_s": -1.0}, "duration_s = -1.0 is not allowed"),
        ({"rng": 3}, "is not a numpy.random.Generator"),
    ],
)
def test_noise_errors(kwargs, message):
    args = {"duration_s": 1.0, "fs_hz": 5000.0, "rng": np.random.default_rng(0), **kwargs}
    with pytest.raises(AvgloveError, match=message):
        band_limited_noise(**args)


def test_h1_recovers_a_known_filter():
    x = np.random.default_rng(2).normal(size=200000)
    b, a = signal.butter(2, 100.0, fs=2000.0)
    y = signal.lfilter(b, a, x)
    e = h1_estimate(x, y, 2000.0, resolution_hz=2.0)
    _, H = signal.freqz(b, a, worN=e.frequency_hz, fs=2000.0)
    use = e.frequency_hz < 400
    np.testing.assert_allclose(np.abs(e.H[use]), np.abs(H[use]), rtol=0.01)
    assert np.min(e.coherence[use]) > 0.99


def test_h1_rejects_a_record_too_short_for_the_resolution():
    with pytest.raises(AvgloveError, match="too short for 1 Hz resolution: need at least"):
        h1_estimate(np.ones(4000), np.ones(4000), 1000.0, resolution_hz=1.0)


@pytest.fixture(scope="module")
def default_estimate():
    return random_transmissibility(GEL_GLOVE, rng=np.random.default_rng(1))


def test_default_random_estimate_within_2_percent_from_10_to_500_hz(default_estimate):
    r = default_estimate
    assert r.settings["duration_s"] == 60.0 and r.settings["fs_hz"] == 5000.0 and r.settings["psd"] == 3.0
    inside = (r.frequency_hz >= 10) & (r.frequency_hz <= 500)
    for site in ("palm", "finger"):
        s = r.site(site)
        use = inside & (s.coherence > 0.99)
        assert use.sum() > 0.95 * inside.sum(), f"{site}: coherence too low"
        error = np.max(np.abs(s.estimated[use] / s.analytical[use] - 1))
        assert error < 0.02, f"{site}: {error:.3%}"
    assert r.worst_error() < 0.02


def test_cli_simulate_random_json_and_files(capsys, tmp_path):
    code = main(
        ["simulate", "random", "--duration", "8", "--seed", "4", "--json", "--quiet", "--out", str(tmp_path)]
    )
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    data = json.loads(out)
    assert set(data) >= {"frequency_hz", "palm", "finger"}
    for site in ("palm", "finger"):
        assert list(data[site]) == ["estimated", "analytical", "coherence"]
        assert len(data[site]["estimated"]) == len(data["frequency_hz"])
    assert (tmp_path / "random_transmissibility.png").exists()
    assert (tmp_path / "random_transmissibility.csv").read_text().startswith("frequency_hz,palm_estimated")


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--fs", "2000"], "--fs 2000 is not allowed with --band up to 1250 Hz: need --fs > 2500 (Nyquist)"),
        (["--duration", "1"], "--duration 1 is too short for --resolution 1.25: need at least"),
        (["--band", "300", "100"], "--band 300 100 is not allowed: need LO < HI"),
        (["--psd", "-3"], "--psd '-3' is not allowed: a number >= 1e-09 and <= 1e+06 (m/s^2)^2/Hz"),
        (["--set", "k_9=1"], "unknown parameter 'k_9'"),
    ],
)
def test_cli_simulate_random_errors(capsys, tmp_path, argv, message):
    code = main(["simulate", "random", *argv, "--out", str(tmp_path / "o")])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and message in err and err.count("\n") == 1
    assert not (tmp_path / "o").exists()
