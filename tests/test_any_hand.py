"""Every study on any hand: --hand on the commands, the thesis's hand unchanged, another hand's numbers its own."""

from __future__ import annotations

import json

import numpy as np
import pytest

from avglove import GEL_GLOVE
from avglove.cli import main
from avglove.core.hands import hand_preset
from avglove.metrics.designs import evaluate_designs
from avglove.metrics.exposure import predict_exposure
from avglove.metrics.power import DEFAULT_GROUPS, hand_groups, vibration_power
from avglove.metrics.transmissibility import weighted_transmissibility
from avglove.optimize.problem import GloveProblem, VPAProblem
from avglove.studies.hands import HandSet, HandsProblem
from avglove.studies.samples import sample_path
from avglove.thesis import table_set

OTHER = "dong2013-x"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    "argv",
    [
        ["transmissibility", "--freq", "10", "100", "--json"],
        ["weighted", "--json"],
        ["screen", "--json"],
        ["params", "--json"],
        ["power", "--range", "medium", "--json"],
        ["exposure", "--spectrum", str(sample_path("exposure")), "--json"],
        ["compare", "--measured", str(sample_path("compare")), "--json"],
    ],
    ids=lambda argv: argv[0],
)
def test_hand_thesis_is_no_hand_at_all(argv, capsys):
    """``--hand thesis`` gives byte for byte what no ``--hand`` gives, and another hand gives other numbers."""
    plain = run(capsys, *argv)
    thesis = run(capsys, *argv, "--hand", "thesis")
    assert plain[0] == 0 and plain == thesis
    code, out, err = run(capsys, *argv, "--hand", OTHER)
    assert code == 0 and err == "", err
    data = json.loads(out)
    assert out != plain[1]
    assert OTHER in json.dumps(data)


def test_evaluate_designs_on_a_hand_is_weighted_transmissibility_on_it():
    """The batched kernel and the direct solve agree on another hand (two independent paths to T_pw, T_fw)."""
    hand = hand_preset(OTHER)
    names = list(table_set("high", "set1")[0])
    X = np.array([[table_set("high", s)[0][n] for n in names] for s in ("set1", "set2", "set3")])
    batched = evaluate_designs(X, names, "high", base=hand.values_for(GEL_GLOVE), **hand.on_wheel).F
    for row, x in zip(batched, X):
        w = weighted_transmissibility(
            hand.values_for(GEL_GLOVE.replace(**dict(zip(names, x)))), "high", **hand.on_wheel
        )
        np.testing.assert_allclose(row, [w.T_pw, w.T_fw], rtol=1e-10)


def test_the_glove_problem_on_the_thesis_hand_is_the_one_it_always_was():
    thesis = GloveProblem("medium", hand=hand_preset("thesis"))
    plain = GloveProblem("medium")
    assert thesis.hand is None and thesis.fingerprint() == plain.fingerprint()
    other = GloveProblem("medium", hand=hand_preset(OTHER))
    assert other.fingerprint()["hand"]["name"] == OTHER
    X = np.vstack([plain.xl, plain.xu])
    assert not np.allclose(other.evaluate_designs(X), plain.evaluate_designs(X))


def test_vpa_on_a_hand_uses_its_own_dampers():
    hand = hand_preset("dong2007-grip")
    problem = VPAProblem("high", hand=hand)
    assert problem._groups == (("c3",), ("c2", "c4"))
    assert hand_groups(hand_preset("thesis")) == DEFAULT_GROUPS
    power = vibration_power(
        hand.values_for(GEL_GLOVE), bands="high", groups=hand_groups(hand), **hand.on_wheel
    )
    assert set(power.groups) == {"fingers", "palm", "arm", "glove", "pad", "absorber"}
    # the input power equals what the dampers dissipate, on another hand too
    total = sum(power.gloved.of(s)[0] for s in power.groups.values() if power.gloved.of(s) is not None)
    np.testing.assert_allclose(total, power.gloved.input[0], rtol=1e-9)


def test_exposure_on_a_hand_measured_at_the_base_differs_from_the_thesis_hand():
    f, a = [31.5, 63.0, 125.0], [2.0, 2.0, 2.0]
    thesis = predict_exposure(GEL_GLOVE, spectrum=(f, a), at="base")
    hand = hand_preset(OTHER)
    other = predict_exposure(hand.values_for(GEL_GLOVE), spectrum=(f, a), at="base", **hand.on_wheel)
    assert other.palm["gloved"].a_hw != thesis.palm["gloved"].a_hw


def test_hands_problem_is_the_statistic_of_each_hand():
    hands = HandSet.from_names(["thesis", "dong2007-grip", OTHER])
    problem = HandsProblem("high", hands, "mean")
    X = np.vstack([problem.xl, problem.xu, 0.5 * (problem.xl + problem.xu)])
    each = np.stack([GloveProblem("high", hand=h).evaluate_designs(X) for h in hands.hands], axis=1)
    np.testing.assert_allclose(problem.evaluate_designs(X), each.mean(axis=1), rtol=1e-14)
    assert (
        problem.fingerprint()["hands_sha256"] == HandSet.from_names(["thesis", "dong2007-grip", OTHER]).sha256
    )


def test_robust_optimize_against_several_hands(tmp_path, capsys):
    out = tmp_path / "robust"
    argv = ["robust", "optimize", "--hands", f"thesis,{OTHER}", "--statistic", "p100", "--range", "high"]
    argv += ["--pop", "8", "--generations", "3", "--out", str(out), "--quiet", "--json"]
    code, stdout, err = run(capsys, *argv)
    assert code == 0, err
    data = json.loads(stdout)["high"]
    assert [h["name"] for h in data["hands"]] == ["thesis", OTHER]
    for row in data["comparison"]:
        worst = np.max(list(row["on_each_hand"].values()), axis=0)
        np.testing.assert_allclose([row["p100_T_pw"], row["p100_T_fw"]], worst, rtol=1e-12)
    # the robust Set 1 is no worse on the worst hand than the nominal optimum's
    by = {row["design"]: row for row in data["comparison"]}
    assert by["robust optimum set1"]["p100_T_pw"] <= by["nominal optimum set1"]["p100_T_pw"] + 1e-12
    code, stdout, _ = run(capsys, *argv[:-2], "--resume")
    assert code == 0 and "high: done before" in stdout


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--hands", "thesis,dong2099"], "--hands 'dong2099' is not a preset"),
        (["--hands", "thesis,thesis"], "'thesis' is named twice"),
        (["--hands", "thesis,"], "give hand names or files separated by commas"),
        (["--hands", "thesis", "--cv", "0.1"], "--cv does not apply with --hands"),
    ],
)
def test_robust_hands_refuses_in_one_line(extra, message, tmp_path, capsys):
    out = tmp_path / "out"
    code, _, err = run(capsys, "robust", "optimize", *extra, "--range", "high", "--out", str(out))
    assert code == 2 and len(err.strip().splitlines()) == 1 and message in err, err
    assert not out.exists()


def test_optimize_on_another_hand_resumes_and_names_it(tmp_path, capsys):
    out = tmp_path / "opt"
    argv = [
        "optimize",
        "--hand",
        OTHER,
        "--range",
        "high",
        "--pop",
        "8",
        "--generations",
        "3",
        "--out",
        str(out),
    ]
    code, stdout, err = run(capsys, *argv, "--quiet", "--json")
    assert code == 0, err
    assert json.loads(stdout)["hand"] == OTHER
    summary = json.loads((out / "high" / "summary.json").read_text())
    assert summary["fingerprint"]["hand"]["name"] == OTHER
    code, stdout, _ = run(capsys, *argv, "--resume")
    assert code == 0 and "done before" in stdout
    code, _, err = run(capsys, "optimize", "--hand", OTHER, "--set", "m_p=1", "--out", str(tmp_path / "x"))
    assert code == 2 and "does not use 'm_p'" in err


def test_tool_on_another_hand_uses_its_models_and_dampers(capsys):
    from avglove.core.tool import ToolParameters
    from avglove.excitation import RotatingUnbalance
    from avglove.studies.tool import ToolConfiguration, tool_groups, tool_response, tool_values

    hand = hand_preset("dong2007-grip")
    assert ToolConfiguration("bare", hand=hand_preset("thesis")).hand is None
    configuration = ToolConfiguration("bare", hand=hand)
    assert "z_1" in configuration.model().dof_names
    force = RotatingUnbalance(1e-4, 100.0).harmonics()
    values = tool_values(dict(hand.values_for(GEL_GLOVE)), ToolParameters(m_T=2.0, m_hd=0.2))
    response = tool_response(configuration, values, force)
    assert set(response.power_share) <= set(tool_groups(hand)) and "c2" in tool_groups(hand)["fingers"]
    assert sum(response.power_share.values()) == pytest.approx(1.0, abs=1e-9)
    code, out, err = run(capsys, "tool", "--hand", "dong2007-grip", "--json")
    assert code == 0 and json.loads(out)["hand"] == "dong2007-grip", err


def test_the_designer_evaluates_on_the_hand_asked_for():
    from avglove.serve.app import create_app, evaluate

    body = {"parameters": {"k_6": 3e5}, "n_frequencies": 10}
    thesis = evaluate(body)
    assert evaluate({**body, "hand": "thesis"}) == thesis and "hand" not in thesis
    other = evaluate({**body, "hand": OTHER})
    hand = hand_preset(OTHER)
    expected = weighted_transmissibility(hand.values_for(GEL_GLOVE.replace(k_6=3e5)), "high", **hand.on_wheel)
    assert other["hand"] == OTHER
    assert other["weighted"]["high"]["T_pw"] == pytest.approx(expected.T_pw, rel=1e-12)
    client = create_app(".", hand=hand).test_client()
    assert client.get("/api/config").get_json()["hand"]["name"] == OTHER
    reply = client.post("/api/evaluate", json=body).get_json()
    assert reply["hand"] == OTHER
    refused = client.post("/api/evaluate", json={**body, "hand": "/etc/passwd"})
    assert refused.status_code == 400 and "is not allowed" in refused.get_json()["error"]


def test_subjects_of_another_hand_are_evaluated_as_that_hand_changed():
    """Each subject's (T_pw, T_fw), from the batched population, equals its own hand's, solved directly."""
    from avglove.studies.robust import evaluate_rows, lognormal_subjects

    hand = hand_preset("dong2007-grip")
    subjects = lognormal_subjects(4, rng=np.random.default_rng(3), hand=hand)
    assert subjects.names == hand.symbols and subjects.hand is hand
    medians = lognormal_subjects(20000, rng=np.random.default_rng(4), hand=hand).values
    np.testing.assert_allclose(np.median(medians, axis=0), [hand.values[n] for n in hand.symbols], rtol=0.03)
    F = evaluate_rows(np.array([[3e5]]), ["k_6"], subjects, (23, 31))
    for i, row in enumerate(subjects.values):
        mine = hand.replace(**dict(zip(subjects.names, row)))
        w = weighted_transmissibility(mine.values_for(GEL_GLOVE.replace(k_6=3e5)), "high", **mine.on_wheel)
        np.testing.assert_allclose(F[0, i], [w.T_pw, w.T_fw], rtol=1e-10, err_msg=f"subject {i}")
    thesis = lognormal_subjects(4, rng=np.random.default_rng(3), hand=hand_preset("thesis"))
    plain = lognormal_subjects(4, rng=np.random.default_rng(3))
    assert thesis.hand is None and thesis.sha256 == plain.sha256 != subjects.sha256


def test_robust_on_another_hand_names_it_and_refuses_with_hands(tmp_path, capsys):
    code, out, err = run(capsys, "robust", "evaluate", "--hand", OTHER, "--subjects", "5", "--json")
    assert code == 0 and json.loads(out)["hand"] == OTHER, err
    code, _, err = run(
        capsys, "robust", "optimize", "--hand", OTHER, "--hands", "thesis", "--out", str(tmp_path / "x")
    )
    assert code == 2 and "--hand does not apply with --hands" in err
