import json

import numpy as np
import pytest

from avglove import GEL_GLOVE, GLOVED, UNGLOVED, AvgloveError, harmonic_response
from avglove.cli import main
from avglove.metrics.exposure import (
    ACTION_VALUE,
    LIMIT_VALUE,
    daily_exposure,
    hours_to_reach,
    predict_exposure,
    weighted_rms_signal,
    weighted_rms_spectrum,
)
from avglove.metrics.weighting import band_centre_hz, wh_weighting


def test_a_hw_of_a_spectrum_is_the_iso_sum(thesis):
    """Hand computation with ISO 5349-1 Table A.2 at bands 10, 16, 20: 0.951, 0.411, 0.160."""
    f = band_centre_hz([10, 16, 20])
    a = [1.0, 2.0, 3.0]
    hand = np.sqrt((0.951 * 1.0) ** 2 + (0.411 * 2.0) ** 2 + (0.160 * 3.0) ** 2)
    assert weighted_rms_spectrum(f, a) == pytest.approx(hand, rel=2e-3)
    exact = np.sqrt(np.sum((wh_weighting(f) * np.array(a)) ** 2))
    assert weighted_rms_spectrum(f, a) == pytest.approx(exact, rel=1e-14)


def test_daily_exposure_and_hours_by_hand():
    assert daily_exposure(4.0, 2.0) == pytest.approx(4.0 * np.sqrt(2.0 / 8.0))
    assert daily_exposure(3.0, 8.0) == 3.0
    assert hours_to_reach(5.0, ACTION_VALUE) == pytest.approx(8 * (2.5 / 5.0) ** 2) == 2.0
    assert hours_to_reach(2.5, LIMIT_VALUE) == pytest.approx(32.0)
    assert (ACTION_VALUE, LIMIT_VALUE) == (2.5, 5.0)


@pytest.mark.parametrize("f", [8.0, 40.0, 250.0])
def test_a_hw_of_a_sine_record(f):
    fs, n = 4000.0, 40000  # whole number of periods: the sine sits on an FFT bin
    t = np.arange(n) / fs
    amplitude = 3.0
    expected = wh_weighting(f) * amplitude / np.sqrt(2)
    assert weighted_rms_signal(amplitude * np.sin(2 * np.pi * f * t), fs) == pytest.approx(
        expected, rel=1e-10
    )


def test_prediction_from_the_base_and_from_the_handle():
    f, fs, n = 40.0, 4000.0, 40000
    t = np.arange(n) / fs
    a = 2.0 * np.cos(2 * np.pi * f * t)
    u = harmonic_response(UNGLOVED.assemble(GEL_GLOVE), [f])
    g = harmonic_response(GLOVED.assemble(GEL_GLOVE), [f])
    w = wh_weighting(f) * 2.0 / np.sqrt(2)
    base = predict_exposure(GEL_GLOVE, signal=a, fs_hz=fs, at="base", hours=4.0)
    assert base.handle.a_hw == pytest.approx(abs(u.dof("z_H")[0]) * w, rel=1e-10)
    assert base.palm["ungloved"].a_hw == pytest.approx(abs(u.dof("palm")[0]) * w, rel=1e-10)
    assert base.finger["gloved"].a_hw == pytest.approx(abs(g.dof("finger")[0]) * w, rel=1e-10)
    assert base.palm["gloved"].A8 == pytest.approx(base.palm["gloved"].a_hw * np.sqrt(0.5), rel=1e-14)
    handle = predict_exposure(GEL_GLOVE, signal=a, fs_hz=fs, at="handle")
    assert handle.handle.a_hw == pytest.approx(w, rel=1e-10)
    ratio = abs(g.dof("palm")[0] / u.dof("z_H")[0])
    assert handle.palm["gloved"].a_hw == pytest.approx(ratio * w, rel=1e-10)
    spectrum = predict_exposure(GEL_GLOVE, spectrum=([f], [2.0 / np.sqrt(2)]), at="handle")
    assert spectrum.palm["gloved"].a_hw == pytest.approx(handle.palm["gloved"].a_hw, rel=1e-10)


def test_prediction_errors():
    with pytest.raises(AvgloveError, match="at = 'wheel' is not allowed"):
        predict_exposure(GEL_GLOVE, spectrum=([10.0], [1.0]), at="wheel")
    with pytest.raises(AvgloveError, match="hours = 0.0 is not allowed"):
        predict_exposure(GEL_GLOVE, spectrum=([10.0], [1.0]), hours=0.0)
    with pytest.raises(AvgloveError, match="either a spectrum or a signal"):
        predict_exposure(GEL_GLOVE)
    with pytest.raises(AvgloveError, match="not uniformly spaced"):
        predict_exposure(GEL_GLOVE, signal=[1.0, 2.0, 3.0, 4.0], t_s=[0.0, 0.1, 0.25, 0.3])


def _csv(tmp_path, text, name="data.csv"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_cli_exposure_json_contract(capsys, tmp_path):
    t = np.arange(50000) / 5000.0
    rows = "\n".join(f"{float(ti)!r},{float(4 * np.sin(2 * np.pi * 31.5 * ti))!r}" for ti in t)
    path = _csv(tmp_path, "time_s,acceleration_m_s2\n" + rows)
    code = main(["exposure", "--signal", path, "--at", "base", "--hours", "6", "--json"])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    data = json.loads(out)
    assert {"handle", "palm", "finger", "action_value", "limit_value"} <= set(data)
    assert (data["action_value"], data["limit_value"]) == (2.5, 5.0)
    assert set(data["handle"]) >= {"a_hw", "A8"}
    for site in ("palm", "finger"):
        assert set(data[site]) == {"ungloved", "gloved"}
        assert data[site]["gloved"]["A8"] == pytest.approx(data[site]["gloved"]["a_hw"] * np.sqrt(6 / 8))
    spectrum = _csv(tmp_path, "frequency_hz,acceleration_rms_m_s2\n16,1.0\n31.5,2.0\n63,1.0\n", "s.csv")
    code = main(["exposure", "--spectrum", spectrum])
    out, _ = capsys.readouterr()
    assert code == 0 and "a_hw" in out and "EU 2002/44/EC" in out
    values = main(
        ["exposure", "--signal", _csv(tmp_path, "acceleration_m_s2\n1\n2\n1\n0\n", "f.csv"), "--fs", "5000"]
    )
    assert values == 0
    capsys.readouterr()


@pytest.mark.parametrize(
    "argv, content, message",
    [
        (["--spectrum"], "frequency_hz\n10\n", "missing columns ['acceleration_rms_m_s2']"),
        (["--spectrum"], "frequency_hz,acceleration_rms_m_s2,speed\n10,1,2\n", "unknown columns ['speed']"),
        (["--spectrum"], "frequency_hz,acceleration_rms_m_s2\n10,abc\n", "'abc' is not a number"),
        (["--spectrum"], "frequency_hz,acceleration_rms_m_s2\n10,nan\n", "'nan' is not finite"),
        (["--spectrum"], "", "is empty"),
        (["--signal"], "acceleration_m_s2\n1\n2\n", "no time_s column: give its sample rate with --fs"),
        (
            ["--signal"],
            "time_s,acceleration_m_s2\n0,1\n0.1,2\n0.3,1\n0.4,2\n",
            "time is not uniformly spaced",
        ),
        (["--signal"], "time_s,acceleration_m_s2\n0,1\n0.2,2\n0.1,1\n", "time is not increasing"),
        (["--signal"], "time_s,acceleration_m_s2\n0,1\n0.1,inf\n", "'inf' is not finite"),
        (["--signal"], "acceleration_m_s2,time_s\n1,0\n2\n", "line 3: 1 cells, the header has 2"),
    ],
)
def test_cli_exposure_errors(capsys, tmp_path, argv, content, message):
    code = main(["exposure", *argv, _csv(tmp_path, content)])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and message in err and err.count("\n") == 1, err


def test_cli_exposure_argument_conflicts(capsys, tmp_path):
    path = _csv(tmp_path, "time_s,acceleration_m_s2\n0,1\n0.1,2\n0.2,1\n")
    assert main(["exposure", "--signal", path, "--fs", "10"]) == 2
    assert "--fs does not apply: --signal has a time_s column" in capsys.readouterr().err
    assert main(["exposure", "--signal", str(tmp_path / "missing.csv"), "--fs", "10"]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["exposure", "--signal", path, "--spectrum", path]) == 2
    assert "not allowed with argument" in capsys.readouterr().err
