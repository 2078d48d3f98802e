"""Sobol indices with SALib: known indices through the same code path, the thesis's design space, the CLI."""

import json
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from avglove import GEL_GLOVE
from avglove.cli import main
from avglove.errors import AvgloveError
from avglove.metrics.designs import evaluate_designs
from avglove.optimize.space import DesignSpace
from avglove.reproduce.comparison import insensitive_variables
from avglove.studies.sensitivity import Variable, glove_sensitivity, sobol_indices

ISHIGAMI_S1 = np.array(
    [0.3139, 0.4424, 0.0]
)  # a = 7, b = 0.1 (Ishigami and Homma 1990; Saltelli et al. 2008)
ISHIGAMI_ST = np.array([0.5576, 0.4424, 0.2437])


def ishigami(X, a=7.0, b=0.1):
    x1, x2, x3 = X.T
    return (np.sin(x1) + a * np.sin(x2) ** 2 + b * x3**4 * np.sin(x1))[:, None]


def test_ishigami_indices_are_recovered_within_the_reported_intervals():
    variables = [Variable(f"x{i}", "uniform", -np.pi, np.pi) for i in (1, 2, 3)]
    r = sobol_indices(ishigami, variables, rng=np.random.default_rng(3), outputs=["y"], samples=1024)
    got = r.indices["y"]
    assert r.converged and r.samples >= 1024
    for key, truth in (("S1", ISHIGAMI_S1), ("ST", ISHIGAMI_ST)):
        error = np.abs(got[key] - truth)
        assert np.all(error <= got[f"{key}_conf"] + 1e-4), (key, got[key], got[f"{key}_conf"])
    assert r.top_pairs("y", 1)[0]["pair"] == ["x1", "x3"], "the one interaction of the Ishigami function"
    assert r.top_pairs("y", 1)[0]["S2"] == pytest.approx(ISHIGAMI_ST[0] - ISHIGAMI_S1[0], abs=0.05)


def test_an_additive_model_through_log_uniform_inputs():
    # y = 3 log10(k) + log10(c), k and c log-uniform over 1 and 3 decades: log10 is uniform, variances 9/12 and 9/12
    variables = [Variable("k", "loguniform", 10.0, 100.0), Variable("c", "loguniform", 1.0, 1000.0)]
    r = sobol_indices(
        lambda X: (3 * np.log10(X[:, 0]) + np.log10(X[:, 1]))[:, None],
        variables,
        rng=np.random.default_rng(4),
        outputs=["y"],
        samples=1024,
    )
    for key in ("S1", "ST"):
        np.testing.assert_allclose(
            r.indices["y"][key], [0.5, 0.5], atol=r.indices["y"][f"{key}_conf"].max() + 1e-3
        )


@pytest.fixture(scope="module")
def thesis_space():
    return {
        name: glove_sensitivity(name, rng=np.random.default_rng(1), samples=1024, max_samples=8192)
        for name in ("low", "medium", "high")
    }


@pytest.mark.parametrize("range_name", ["low", "medium", "high"])
def test_thesis_space_indices_sum_sensibly(thesis_space, range_name):
    r = thesis_space[range_name]
    for output, values in r.indices.items():
        tol = 3 * values["ST_conf"].max()
        assert values["S1"].sum() <= 1 + tol, (output, values["S1"].sum())
        assert np.all(values["ST"] >= values["S1"] - tol), output
        assert np.all(values["ST"] >= -tol), output


@pytest.mark.parametrize("range_name", ["low", "medium", "high"])
def test_what_one_at_a_time_finds_without_influence_has_no_total_index(thesis_space, range_name):
    space = DesignSpace.thesis()
    X = np.clip([GEL_GLOVE[n] for n in space.names], space.lower, space.upper)
    change = insensitive_variables(
        X, space.names, space.lower, space.upper, lambda Y: evaluate_designs(Y, space.names, range_name).F
    )
    none = [n for n, v in change.items() if v < 1e-4]  # less than 0.01% across its bounds
    assert none or range_name == "medium", "the one-at-a-time study finds a parameter without influence"
    r = thesis_space[range_name]
    for name in none:
        for output, values in r.indices.items():
            assert values["ST"][r.names.index(name)] < 0.01, (range_name, output, name)


def test_same_seed_same_indices_and_the_hand_split():
    a = glove_sensitivity("high", rng=np.random.default_rng(9), samples=256, max_samples=512)
    b = glove_sensitivity("high", rng=np.random.default_rng(9), samples=256, max_samples=512)
    for output in a.indices:
        for key in a.indices[output]:
            np.testing.assert_array_equal(a.indices[output][key], b.indices[output][key])
    c = glove_sensitivity("high", rng=np.random.default_rng(10), samples=256, max_samples=512)
    assert not np.array_equal(a.indices["T_pw"]["ST"], c.indices["T_pw"]["ST"])
    h = glove_sensitivity(
        "high", rng=np.random.default_rng(9), samples=512, max_samples=512, include_hand=True
    )
    for g in h.groups.values():
        assert set(g["S1"]) == {"glove", "hand"}
        assert 0 < g["S1"]["glove"] <= g["ST"]["glove"] + 3 * g["ST_conf"]["glove"]
        assert g["S1"]["glove"] + g["S1"]["hand"] <= 1 + 3 * max(g["S1_conf"].values())
    with pytest.raises(AvgloveError, match="a power of 2"):
        glove_sensitivity("high", rng=np.random.default_rng(1), samples=1000)


def test_cli_sensitivity_json_files_and_settings(capsys, tmp_path):
    argv = [
        "sensitivity",
        "--range",
        "high",
        "--samples",
        "256",
        "--max-samples",
        "512",
        "--variables",
        "k_6",
        "k_7",
        "c_7",
        "--json",
        "--quiet",
        "--out",
        str(tmp_path),
    ]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == json.loads((tmp_path / "sensitivity.json").read_text())
    assert set(data) == {"high", "settings"} and set(data["high"]["T_pw"]["ST"]) == {"k_6", "k_7", "c_7"}
    assert {"S1", "ST", "S1_conf", "ST_conf", "S2"} <= set(data["high"]["T_fw"])
    assert data["settings"]["variables"] == ["k_6", "k_7", "c_7"] and data["high"]["samples"] in (256, 512)
    for name in ("sensitivity.csv", "sensitivity.png", "sensitivity_heatmap.png"):
        assert (tmp_path / name).stat().st_size > 0
    argv.remove("--json")
    argv.remove("--quiet")
    assert main([*argv, "--overwrite"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["range", "variable", "T_pw", "S1", "T_pw", "ST", "T_fw", "S1", "T_fw", "ST"]
    rows = [line.split() for line in lines[1:4]]
    total = {v: max(data["high"][o]["ST"][v] for o in ("T_pw", "T_fw")) for v in ("k_6", "k_7", "c_7")}
    assert [r[1] for r in rows] == sorted(total, key=lambda v: -total[v]), "largest total effect first"
    for row in rows:  # two decimals with their 95% half-width, never e-notation or a negative zero
        cells = row[2:]
        assert all(re.fullmatch(r"-?\d\.\d\d|\+-", c) for c in cells) and "e-" not in " ".join(cells), row
        value = data["high"]["T_pw"]["S1"][row[1]]
        assert row[2] == f"{max(value, 0.0):.2f}" or value < -0.005, (row, value)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--samples", "1000"], "--samples '1000' is not allowed: a power of 2"),
        (["--cv", "0.3"], "--cv does not apply without --include-hand"),
        (["--variables", "k_9"], "--variables 'k_9' is not allowed"),
        (["--set", "k_6=2e5"], "--set/--config k_6 does not apply: k_6 is sampled"),
        (
            ["--samples", "4096", "--max-samples", "1024"],
            "--samples 4096 is not allowed: at most --max-samples",
        ),
        (["--range", "mid"], "--range 'mid' is not allowed"),
    ],
)
def test_cli_sensitivity_errors(capsys, argv, message):
    code = main(["sensitivity", *argv])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and message in err and err.count("\n") == 1, err


def test_an_interrupted_sensitivity_run_resumes_to_the_same_indices(tmp_path, monkeypatch, capsys):
    """Ctrl-C in the middle of the second range; --resume gives sensitivity.json of an uninterrupted run."""
    import json

    from avglove.cli import main
    from avglove.studies import sensitivity as study

    argv = ["sensitivity", "--samples", "256", "--max-samples", "1024", "--tolerance", "1e-9", "--quiet"]
    assert main([*argv, "--out", str(tmp_path / "whole")]) == 0
    whole = json.loads((tmp_path / "whole" / "sensitivity.json").read_text())

    real_round, calls = study._outputs, []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) == 6:  # the second range's second round
            raise KeyboardInterrupt
        return real_round(*args, **kwargs)

    out = tmp_path / "parts"
    monkeypatch.setattr(study, "_outputs", interrupted)
    assert main([*argv, "--out", str(out)]) == 130
    assert "rerun with --resume" in capsys.readouterr().err
    saved = json.loads((out / "sensitivity.checkpoint.json").read_text())
    assert list(saved["done"]) == ["low"] and saved["current"]["range"] == "medium"
    monkeypatch.setattr(study, "_outputs", real_round)
    assert main([*argv, "--out", str(out), "--resume"]) == 0
    assert json.loads((out / "sensitivity.json").read_text()) == whole
    assert not (out / "sensitivity.checkpoint.json").exists()


def test_resume_refuses_a_checkpoint_of_other_settings(tmp_path, capsys):
    import json

    from avglove.cli import main

    out = tmp_path / "run"
    out.mkdir()
    (out / "sensitivity.checkpoint.json").write_text(
        json.dumps(
            {
                "format": "avglove-sensitivity-checkpoint",
                "fingerprint": {"seed": 2},
                "done": {},
                "current": None,
            }
        )
    )
    assert main(["sensitivity", "--range", "high", "--out", str(out), "--resume"]) == 2
    err = capsys.readouterr().err
    assert "was written with other settings" in err and err.count("\n") == 1


@pytest.mark.parametrize("d, n, seed", [(2, 64, 1), (9, 512, 12345), (5, 256, 3)])
def test_the_rounds_compute_salibs_own_design_and_indices_to_the_last_bit(d, n, seed):
    """The quick paths (the design without SALib's row loop, the estimators without its repeated resampling)
    give SALib's numbers exactly: the same N is reached and the same indices reported."""
    from SALib.analyze import sobol as analyze
    from SALib.sample import sobol as sample

    from avglove.studies.sensitivity import _first_and_total, _saltelli

    problem = {"num_vars": d, "names": [f"x{i}" for i in range(d)], "bounds": [[0.0, 1.0]] * d}
    X = sample.sample(problem, n, calc_second_order=False, scramble=True, seed=seed)
    np.testing.assert_array_equal(_saltelli(d, n, seed), X)
    y = np.sin(2 * np.pi * X[:, 0]) + 7 * np.sin(2 * np.pi * X[:, 1]) ** 2 + 0.1 * X[:, -1] ** 4
    expected = analyze.analyze(
        problem, y, calc_second_order=False, num_resamples=100, conf_level=0.95, seed=seed
    )
    found = _first_and_total(problem, y, seed, first=True)
    for key in ("S1", "S1_conf", "ST", "ST_conf"):
        np.testing.assert_array_equal(found[key], expected[key], err_msg=key)
    assert _first_and_total(problem, np.full_like(y, 2.0), seed, first=True) is None  # left to SALib


def _paths(node, prefix=()):
    """Every path into a JSON tree, the root's children first."""
    if isinstance(node, dict):
        items = list(node.items())
    elif isinstance(node, list):
        items = list(enumerate(node))
    else:
        return
    for key, child in items:
        yield (*prefix, key)
        yield from _paths(child, (*prefix, key))


@pytest.fixture(scope="module")
def interrupted_checkpoint(tmp_path_factory):
    """A real checkpoint: the first range done, the second under way (a Ctrl-C in its second round)."""
    import json

    from avglove.cli import main
    from avglove.studies import sensitivity as study

    argv = ["sensitivity", "--samples", "64", "--max-samples", "256", "--tolerance", "1e-9", "--quiet"]
    out = tmp_path_factory.mktemp("sobol") / "run"
    real_round, calls = study._outputs, []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) == 6:  # three rounds a range: the second range's second round
            raise KeyboardInterrupt
        return real_round(*args, **kwargs)

    study._outputs = interrupted
    try:
        assert main([*argv, "--out", str(out)]) == 130
    finally:
        study._outputs = real_round
    saved = json.loads((out / "sensitivity.checkpoint.json").read_text())
    assert saved["done"] and saved["current"]
    return argv, saved


JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-3, 10**6) | st.floats(allow_nan=False) | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner, max_size=3),
    max_leaves=6,
)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_a_tampered_checkpoint_is_refused_in_one_line_or_resumed(
    interrupted_checkpoint, tmp_path, data, capsys
):
    """Any part of a real checkpoint replaced by any JSON value: --resume continues it or refuses it in one
    line (exit 2), never an internal error."""
    import copy
    import json
    import uuid

    from avglove.cli import main

    argv, saved = interrupted_checkpoint
    paths = [p for p in _paths(saved) if p[0] in ("done", "current", "fingerprint")]
    path = data.draw(st.sampled_from(paths))
    tampered = copy.deepcopy(saved)
    node = tampered
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = data.draw(JSON_VALUES)
    out = tmp_path / uuid.uuid4().hex
    out.mkdir()
    (out / "sensitivity.checkpoint.json").write_text(json.dumps(tampered))
    code = main([*argv, "--out", str(out), "--resume"])
    err = capsys.readouterr().err
    assert code in (0, 2), (path, err)
    if code == 2:
        assert err.count("\n") == 1 and "Traceback" not in err, err
