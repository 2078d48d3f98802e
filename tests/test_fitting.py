"""Fitting a glove model to measured transmissibility: exact recovery, coverage of the intervals,
identifiability, the prediction, the command and its bad inputs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from avglove.cli import main
from avglove.core.parameters import GEL_GLOVE
from avglove.errors import AvgloveError
from avglove.metrics.screening import screening_estimate
from avglove.metrics.transmissibility import weighted_transmissibility
from avglove.metrics.weighting import band_centre_hz
from avglove.results import write_csv
from avglove.studies.fitting import Measurement, fit_glove, fit_space, synthetic_measurement
from avglove.studies.optimization import DesignSpace

BANDS = band_centre_hz(np.arange(14, 32))
"""18 one-third-octave bands, 25-1250 Hz."""


def _interior_design(seed: int = 5):
    """A design inside the Sec. 5.2 bounds, log-uniformly drawn."""
    space = DesignSpace.thesis()
    u = np.random.default_rng(seed).random(len(space.names))
    values = np.exp(np.log(space.lower) + u * (np.log(space.upper) - np.log(space.lower)))
    return dict(zip(space.names, values))


def test_exact_data_are_recovered():
    true = _interior_design()
    data = synthetic_measurement(GEL_GLOVE.replace(**true), BANDS, noise=0.0)
    fit = fit_glove(data, predict=False)
    assert fit.identifiable.sum() >= 5
    for name, value, ok in zip(fit.names, fit.values, fit.identifiable):
        if ok:
            assert value == pytest.approx(true[name], rel=1e-4), name
    columns = fit.columns()
    for curve in ("T_p", "T_f"):
        np.testing.assert_allclose(
            columns[f"{curve}_fitted"], columns[f"{curve}_measured"], rtol=1e-6, err_msg=curve
        )
    assert fit.residual_rms_log10 < 1e-8


def test_the_95_percent_intervals_cover_the_truth():
    """50 seeded data sets, 3% multiplicative noise, 18 bands, palm and fingers."""
    true = _interior_design()
    truth = np.array(list(true.values()))
    covered = np.zeros(len(truth))
    identified = np.zeros(len(truth))
    for k in range(50):
        data = synthetic_measurement(GEL_GLOVE.replace(**true), BANDS, noise=0.03, rng=k)
        fit = fit_glove(data, predict=False, rng=k)
        inside = (fit.ci95[:, 0] <= truth) & (truth <= fit.ci95[:, 1])
        covered += inside & fit.identifiable
        identified += fit.identifiable
    names = list(true)
    for j, name in enumerate(names):
        if identified[j]:
            assert covered[j] / identified[j] >= 0.9, f"{name}: {covered[j]:.0f} of {identified[j]:.0f}"
    assert {names[j] for j in np.flatnonzero(identified >= 40)} >= {"m_g3", "k_6", "k_7", "c_6", "c_7"}
    # c_5 moves the curves by less than the noise: never called identifiable
    assert identified[names.index("c_5")] == 0


def test_a_parameter_without_influence_is_not_identifiable():
    true = GEL_GLOVE.replace(k_6=3e5, c_6=60.0, k_7=5e5, c_7=40.0)
    data = synthetic_measurement(true, BANDS, noise=0.0, fingers=False)
    fit = fit_glove(data, params=["k_6", "c_6", "k_7", "c_7", "m_g5"], predict=False)
    flags = dict(zip(fit.names, fit.identifiable))
    assert not flags["m_g5"] and all(flags[n] for n in ("k_6", "c_6", "k_7", "c_7")), fit.reasons
    assert "the data cannot see it" in fit.reasons[fit.names.index("m_g5")]
    assert fit.settings["bounds"]["m_g5"] == pytest.approx([GEL_GLOVE.m_g5 / 3, GEL_GLOVE.m_g5 * 3])


def test_the_prediction_is_that_of_the_fitted_glove_with_intervals_around_it():
    true = GEL_GLOVE.replace(k_6=3e5, c_6=60.0, k_7=5e5, c_7=40.0)
    data = synthetic_measurement(true, BANDS, noise=0.03, rng=2, std=True)
    fit = fit_glove(data, params=["k_6", "c_6", "k_7", "c_7"], bootstrap=40, rng=3)
    glove = fit.parameters()
    for name, entry in fit.performance.items():
        w = weighted_transmissibility(glove, name)
        assert entry["T_pw"] == pytest.approx(w.T_pw, rel=1e-12) and entry["T_fw"] == pytest.approx(
            w.T_fw, rel=1e-12
        )
        assert entry["T_pw_ci95"][0] <= entry["T_pw"] <= entry["T_pw_ci95"][1], name
    screen = screening_estimate(glove)
    assert fit.screening["band_mean"]["high"] == pytest.approx(screen.band_mean.high, rel=1e-12)
    assert fit.screening["weighted"]["medium"] == pytest.approx(screen.weighted.medium, rel=1e-12)
    for j in range(len(fit.names)):
        assert fit.ci95[j, 0] <= fit.values[j] <= fit.ci95[j, 1]
    truth = weighted_transmissibility(true, "high").T_pw
    lo, hi = fit.performance["high"]["T_pw_ci95"]
    assert lo <= truth <= hi
    lo, hi = fit.curves["palm_ci95"]
    assert np.all(lo <= fit.curves["palm"] + 1e-12) and np.all(fit.curves["palm"] <= hi + 1e-12)


def test_the_same_seed_gives_the_same_fit():
    data = synthetic_measurement(GEL_GLOVE.replace(k_6=3e5, c_6=60.0), BANDS, noise=0.03, rng=4)
    a, b, c = (fit_glove(data, params=["k_6", "c_6", "k_7"], bootstrap=10, rng=seed) for seed in (7, 7, 8))
    np.testing.assert_array_equal(a.values, b.values)
    np.testing.assert_array_equal(a.ci95, b.ci95)
    assert a.performance == b.performance
    assert not np.array_equal(a.ci95, c.ci95)


def test_the_weights_change_the_fit():
    true = GEL_GLOVE.replace(k_6=3e5, c_6=60.0)
    plain = synthetic_measurement(true, BANDS, noise=0.03, rng=6)
    weights = np.where(BANDS > 300, 0.003, 0.3) * plain.T_p
    weighted = Measurement(plain.frequency_hz, plain.T_p, T_p_std=weights)
    a = fit_glove(Measurement(plain.frequency_hz, plain.T_p), params=["k_6", "c_6"], predict=False)
    b = fit_glove(weighted, params=["k_6", "c_6"], predict=False)
    assert not np.allclose(a.values, b.values, rtol=1e-6)
    assert "from the std columns" in b.settings["residual"]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"frequency_hz": [10, 10], "T_p": [1, 1]}, "frequency_hz must increase; row 2 (10) follows 10"),
        ({"frequency_hz": [0, 10], "T_p": [1, 1]}, "frequency_hz 0 (row 1) is not allowed"),
        (
            {"frequency_hz": [10, 20], "T_p": [1, 0]},
            "T_p 0 (row 2) is not allowed: it must be finite and > 0",
        ),
        ({"frequency_hz": [10, 20], "T_p": [1, np.nan]}, "T_p nan (row 2) is not allowed"),
        (
            {"frequency_hz": [10, 20], "T_p": [1, 1], "T_p_std": [0.1, -0.1]},
            "T_p_std -0.1 (row 2) is not allowed",
        ),
        (
            {"frequency_hz": [10, 20], "T_p": [1, 1], "T_f": [1, 1], "T_p_std": [0.1, 0.1]},
            "give a std column for every curve or none",
        ),
    ],
)
def test_bad_measurements_are_refused(kwargs, message):
    with pytest.raises(AvgloveError, match=message.replace("(", r"\(").replace(")", r"\)")):
        Measurement(**kwargs)


def test_bad_spaces_are_refused():
    with pytest.raises(AvgloveError, match="unknown parameter"):
        fit_space(["k_66"])
    with pytest.raises(AvgloveError, match="lower bound 5.0 is not below upper bound 1.0"):
        fit_space(["k_6"], {"k_6": (5.0, 1.0)})
    with pytest.raises(AvgloveError, match="bounds for c_6 do not apply: c_6 is not fitted"):
        fit_space(["k_6"], {"c_6": (1.0, 2.0)})
    data = synthetic_measurement(GEL_GLOVE, BANDS[:4], noise=0.0, fingers=False)
    with pytest.raises(AvgloveError, match="4 measured values for 9 fitted parameters"):
        fit_glove(data)


def _write(path, **columns):
    write_csv({k: np.asarray(v, dtype=float) for k, v in columns.items()}, path)
    return str(path)


def _run(capsys, *argv):
    code = main(["fit", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_fit_writes_its_files_and_json(capsys, tmp_path):
    data = synthetic_measurement(GEL_GLOVE.replace(k_6=3e5, c_6=60.0), BANDS, noise=0.03, rng=1)
    measured = _write(tmp_path / "m.csv", frequency_hz=data.frequency_hz, T_p=data.T_p, T_f=data.T_f)
    out = tmp_path / "out"
    code, stdout, err = _run(
        capsys,
        "--measured",
        measured,
        "--params",
        "k_6",
        "c_6",
        "k_7",
        "--bounds",
        "k_6=1e5,8e5",
        "--bootstrap",
        "5",
        "--out",
        str(out),
        "--json",
    )
    assert code == 0, err
    printed = json.loads(stdout)
    assert printed == json.loads((out / "fit.json").read_text())
    assert {p.name for p in out.iterdir()} == {"fit.json", "fit.csv", "fit.png", "prediction.png"}
    assert set(printed["parameters"]) == {"k_6", "c_6", "k_7"}
    assert set(printed["parameters"]["k_6"]) >= {"value", "stderr", "ci95", "identifiable"}
    assert printed["correlation"]["k_6"]["k_6"] == 1.0 and printed["n_points"] == 36
    assert set(printed["performance"]) == {"low", "medium", "high"}
    assert set(printed["performance"]["high"]) == {"T_pw", "T_fw", "T_pw_ci95", "T_fw_ci95"}
    assert set(printed["screening"]) == {"weighted", "band_mean"} and "residual_rms_log10" in printed
    assert printed["settings"]["bounds"]["k_6"] == [1e5, 8e5]
    header = (out / "fit.csv").read_text().splitlines()[0].split(",")
    assert header == [
        "frequency_hz",
        "T_p_measured",
        "T_p_fitted",
        "T_p_residual_log10",
        "T_f_measured",
        "T_f_fitted",
        "T_f_residual_log10",
    ]
    code, stdout, err = _run(capsys, "--measured", measured, "--params", "k_6", "--out", str(out))
    assert code == 2 and "already holds a previous run (fit.json)" in err


@pytest.mark.parametrize(
    "columns, argv, message",
    [
        ({"frequency_hz": [25, 50], "T_p": [1.0, 0.9]}, [], "2 measured values for 9 fitted parameters"),
        (
            {"frequency_hz": [50, 25, 100], "T_p": [1.0, 0.9, 0.8]},
            ["--params", "k_6"],
            "frequency_hz must increase",
        ),
        (
            {"frequency_hz": [-5, 25, 100], "T_p": [1.0, 0.9, 0.8]},
            ["--params", "k_6"],
            "frequency_hz -5 (row 1)",
        ),
        (
            {"frequency_hz": [25, 50, 100], "T_p": [1.0, 0.0, 0.8]},
            ["--params", "k_6"],
            "T_p 0 (row 2) is not allowed",
        ),
        (
            {"frequency_hz": [25, 50, 100], "T_p": [1.0, 0.9, 0.8], "T_p_std": [0.1, 0.0, 0.1]},
            ["--params", "k_6"],
            "T_p_std 0 (row 2) is not allowed",
        ),
        (None, ["--params", "k_66"], "--params k_66: unknown parameter"),
        (
            None,
            ["--params", "k_6", "--bounds", "k_6=5e5,1e5"],
            "--bounds 'k_6=5e5,1e5' is not allowed: lower bound",
        ),
        (None, ["--params", "k_6", "--bounds", "k_6=-1,1e5"], "--bounds 'k_6=-1,1e5' is not allowed"),
        (
            None,
            ["--params", "k_6", "--bounds", "k_6=1e5"],
            "--bounds 'k_6=1e5' is not allowed: give NAME=LO,HI",
        ),
        (
            None,
            ["--params", "k_6", "--bounds", "c_6=1,2"],
            "--bounds 'c_6=1,2' is not allowed: bounds for c_6 do not",
        ),
        (None, ["--params", "k_6", "--set", "k_6=2e5"], "--set/--config k_6 does not apply: k_6 is fitted"),
        (None, ["--params", "k_6", "--starts", "0"], "--starts '0' is not allowed"),
    ],
)
def test_cli_fit_refuses_bad_input_in_one_line_and_writes_nothing(capsys, tmp_path, columns, argv, message):
    if columns is None:
        columns = {"frequency_hz": BANDS[:6], "T_p": np.linspace(1.0, 0.5, 6)}
    measured = _write(tmp_path / "m.csv", **columns)
    code, out, err = _run(capsys, "--measured", measured, *argv, "--out", str(tmp_path / "out"))
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err, err
    assert not (tmp_path / "out").exists()


def test_cli_fit_refuses_a_non_finite_value_in_the_file(capsys, tmp_path):
    path = tmp_path / "m.csv"
    path.write_text("frequency_hz,T_p\n25,1.0\n50,inf\n100,0.8\n")
    code, out, err = _run(capsys, "--measured", str(path), "--params", "k_6", "--out", str(tmp_path / "out"))
    assert code == 2 and "line 3, column T_p: 'inf' is not finite" in err and not (tmp_path / "out").exists()
