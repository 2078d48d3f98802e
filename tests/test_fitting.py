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
from avglove.optimize.space import DesignSpace
from avglove.reproduce.sections.fitting import FIT_EXAMPLE
from avglove.results import write_csv
from avglove.studies.fit import Measurement, fit_glove, fit_space, synthetic_measurement

BANDS = band_centre_hz(np.arange(14, 32))
"""18 one-third-octave bands, 25-1250 Hz."""
FIT_TRUE = FIT_EXAMPLE
"""The report's worked example glove."""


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


def test_on_its_own_data_the_model_is_adequate_and_the_intervals_cover():
    """24 seeded data sets made by the model itself, 3% noise, true std columns, 18 bands, palm and fingers."""
    true = _interior_design()
    truth = np.array(list(true.values()))
    names = list(true)
    covered, identified, adequate = np.zeros(len(truth)), np.zeros(len(truth)), 0
    for k in range(24):
        data = synthetic_measurement(GEL_GLOVE.replace(**true), BANDS, noise=0.03, rng=k, std=True)
        fit = fit_glove(data, predict=False, rng=k)
        adequate += fit.model_adequate
        inside = (fit.ci95[:, 0] <= truth) & (truth <= fit.ci95[:, 1])
        covered += inside & fit.identifiable
        identified += fit.identifiable
    assert adequate >= 21, f"the adequacy test rejects the true model in {24 - adequate} of 24"
    often = [j for j in range(len(names)) if identified[j] >= 18]
    assert {names[j] for j in often} >= {"m_g3", "k_6", "k_7"}
    for j in often:
        assert covered[j] / identified[j] >= 0.9, f"{names[j]}: {covered[j]:.0f} of {identified[j]:.0f}"
    # c_5 moves the curves by less than the noise: never called identifiable
    assert identified[names.index("c_5")] == 0


def _measured(curves, noise=0.03, rng=0, std=True):
    """A measurement of relative curves ``{"T_p", "T_f"}`` at BANDS with multiplicative noise and std columns."""
    generator = np.random.default_rng(rng)
    noisy = {
        k: v * 10 ** (np.log10(1 + noise) * generator.standard_normal(v.size)) for k, v in curves.items()
    }
    stds = {f"{k}_std": noise * v for k, v in noisy.items()} if std else {}
    return Measurement(BANDS, **noisy, **stds)


def _model_curves(values, model=None):
    from avglove.metrics.transmissibility import transmissibility

    r = transmissibility(values, BANDS, **({"model": model} if model is not None else {}))
    return {"T_p": np.ravel(r.palm.relative), "T_f": np.ravel(r.finger.relative)}


def test_a_glove_with_a_layer_the_model_lacks_is_found_inadequate():
    """An extra mass-spring layer in the glove (100 g on 300 Hz, 5% damping, on its palm layer)."""
    from avglove.core.absorber import AbsorberParameters, with_absorber
    from avglove.core.handarm import GLOVED

    layer = AbsorberParameters.tuned(1.0, 0.1, 300.0, 0.05)
    true = GEL_GLOVE.replace(**FIT_TRUE)
    data = _measured(
        _model_curves({**true.as_dict(), **layer.as_dict()}, with_absorber(GLOVED, "tva", attach="z_tp"))
    )
    fit = fit_glove(data, predict=False)
    goodness = fit.to_dict()["goodness_of_fit"]
    assert not goodness["model_adequate"] and goodness["p_value"] < 0.01, goodness["reason"]
    assert (
        set(goodness) >= {"chi2", "dof", "p_value", "model_adequate", "reason"} and goodness["dof"] == 36 - 9
    )
    assert fit.to_dict()["intervals_conditional"]
    assert all("conditional on a model that does not fit" in r for r in fit.reasons)


def test_one_band_three_times_off_is_named_and_refitted_without():
    true = GEL_GLOVE.replace(**FIT_TRUE)
    curves = _model_curves(true)
    curves["T_p"][7] *= 3.0
    data = _measured(curves, rng=1)
    fit = fit_glove(data, predict=False)
    d = fit.to_dict()
    assert not d["goodness_of_fit"]["model_adequate"] and d["goodness_of_fit"]["p_value"] < 0.01
    named = [(o["site"], o["frequency_hz"]) for o in d["outlier_bands"]]
    assert ("palm", float(BANDS[7])) in named
    assert d["residuals"]["palm"][f"{BANDS[7]:.6g}"] == max(d["residuals"]["palm"].values(), key=abs)
    without = d["without_outlier_bands"]
    assert {"site": "palm", "frequency_hz": float(BANDS[7])} in without["excluded"]
    assert without["goodness_of_fit"]["model_adequate"], without["goodness_of_fit"]["reason"]
    j = fit.names.index("k_7")
    error = {
        "linear": abs(np.log10(fit.values[j] / FIT_TRUE["k_7"])),
        "without": abs(np.log10(without["parameters"]["k_7"]["value"] / FIT_TRUE["k_7"])),
        "soft_l1": abs(np.log10(fit_glove(data, predict=False, loss="soft_l1").values[j] / FIT_TRUE["k_7"])),
    }
    assert error["without"] < error["linear"] and error["soft_l1"] < error["linear"], error


def test_std_columns_that_understate_the_noise_tenfold_are_said_to():
    true = GEL_GLOVE.replace(**FIT_TRUE)
    data = _measured(_model_curves(true), rng=2)
    understated = Measurement(BANDS, data.T_p, data.T_f, T_p_std=data.T_p_std / 10, T_f_std=data.T_f_std / 10)
    goodness = fit_glove(understated, predict=False).goodness
    assert not goodness.model_adequate and "the stated noise is too small" in goodness.reason, goodness.reason
    assert fit_glove(data, predict=False).goodness.model_adequate


def test_a_true_value_beyond_its_bound_is_flagged_at_the_bound():
    true = GEL_GLOVE.replace(**{**FIT_TRUE, "k_7": 3e6})  # the upper bound is 1e6
    fit = fit_glove(_measured(_model_curves(true), rng=3), predict=False)
    j = fit.names.index("k_7")
    entry = fit.to_dict()["parameters"]["k_7"]
    assert entry["at_bound"] and not entry["identifiable"]
    assert "the data want a value beyond the bound" in entry["reason"]
    assert entry["ci95"][1] == pytest.approx(1e6) and entry["ci95"][0] < fit.values[j], (
        "one-sided, up to the bound"
    )


def test_the_profiles_identify_strongly_correlated_parameters_the_data_pin():
    """The worked example of the report: m_g3 and c_6 correlate above 0.95, yet fixing either anywhere else
    within its bounds raises the chi-square far above the 95% threshold."""
    true = GEL_GLOVE.replace(**FIT_TRUE)
    fit = fit_glove(synthetic_measurement(true, BANDS, noise=0.03, rng=1, std=True), predict=False)
    threshold = fit.profiles["threshold"]
    pinned = []
    for j, name in enumerate(fit.names):
        r = np.max(np.abs(np.delete(fit.correlation[j], j)))
        if r > 0.95:
            rises = fit.profiles["below"][j], fit.profiles["above"][j]
            if fit.identifiable[j]:
                assert min(rises) > threshold and "the profile shows the data still pin" in fit.reasons[j]
                pinned.append(name)
    assert len(pinned) >= 2, fit.reasons


def test_fewer_degrees_of_freedom_than_identified_parameters_are_said():
    true = GEL_GLOVE.replace(**FIT_TRUE)
    data = synthetic_measurement(true, BANDS[:10], noise=0.0, fingers=False)
    fit = fit_glove(data, predict=False)
    assert fit.goodness.dof == 1 and fit.identifiable.sum() >= 2
    assert (
        f"only 1 degree of freedom for {fit.identifiable.sum()} parameters identified"
        in fit.identifiability_note
    )


def test_a_prediction_outside_the_measured_frequencies_is_marked_extrapolated():
    true = GEL_GLOVE.replace(k_6=3e5, c_6=60.0)
    fit = fit_glove(synthetic_measurement(true, BANDS, rng=4), params=["k_6", "c_6"], starts=2)
    assert fit.performance["low"]["extrapolated"] and not fit.performance["high"]["extrapolated"]
    assert fit.performance["low"]["measured_hz"] == pytest.approx([BANDS[0], BANDS[-1]])
    assert min(fit.performance["low"]["bands_outside_hz"]) < BANDS[0]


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
    assert set(printed["performance"]["high"]) >= {"T_pw", "T_fw", "T_pw_ci95", "T_fw_ci95", "extrapolated"}
    assert set(printed) >= {"goodness_of_fit", "residuals", "outlier_bands", "intervals_conditional"}
    assert set(printed["parameters"]["k_6"]) >= {"at_bound", "profile_rise_below", "profile_rise_above"}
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
        (None, ["--params", "k_6", "--alpha", "0"], "--alpha '0' is not allowed: a number > 0 and < 1"),
        (None, ["--params", "k_6", "--alpha", "nan"], "--alpha 'nan' is not allowed"),
        (
            None,
            ["--params", "k_6", "--loss", "cauchy"],
            "--loss 'cauchy' is not allowed: one of linear, soft_l1, huber",
        ),
        (None, ["--params", "k_6", "--outlier-threshold", "0.5"], "--outlier-threshold '0.5' is not allowed"),
        (None, ["--params", "k_6", "--bootstrap-method", "bca"], "--bootstrap-method 'bca' is not allowed"),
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


def test_cli_fit_warns_in_one_line_where_the_model_does_not_explain_the_data(capsys, tmp_path):
    curves = _model_curves(GEL_GLOVE.replace(**FIT_TRUE))
    curves["T_p"][7] *= 3.0
    data = _measured(curves, rng=1)
    measured = _write(
        tmp_path / "m.csv",
        frequency_hz=data.frequency_hz,
        T_p=data.T_p,
        T_f=data.T_f,
        T_p_std=data.T_p_std,
        T_f_std=data.T_f_std,
    )
    code, out, err = _run(capsys, "--measured", measured, "--out", str(tmp_path / "out"), "--quiet")
    assert code == 0 and err.count("\n") == 1 and "warning: the model does not explain the data" in err, err
    fitted = json.loads((tmp_path / "out" / "fit.json").read_text())
    assert not fitted["goodness_of_fit"]["model_adequate"] and fitted["outlier_bands"]
