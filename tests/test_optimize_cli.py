"""`avglove optimize`: the acceptance run, reproducibility, kill -9 and resume, error paths."""

import csv
import json
import math
import os

import numpy as np
import pytest

from avglove import GEL_GLOVE, weighted_transmissibility
from avglove.cli import main
from avglove.thesis import table_set

SMALL = ["--pop", "16", "--generations", "12", "--quiet"]


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def read_front(path):
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.fixture(scope="module")
def default_run(tmp_path_factory):
    """`avglove optimize --range all --seed 1 --out DIR` with every other setting at its default."""
    out = tmp_path_factory.mktemp("default")
    assert main(["optimize", "--range", "all", "--seed", "1", "--out", str(out), "--quiet"]) == 0
    return out


@pytest.mark.parametrize("range_name", ["low", "medium", "high"])
def test_default_run_matches_every_thesis_set_within_0_1_percent(default_run, range_name):
    header, rows = read_front(default_run / range_name / "pareto.csv")
    assert header == ["m_g3", "k_4", "k_5", "k_6", "k_7", "c_4", "c_5", "c_6", "c_7", "T_pw", "T_fw"]
    F = rows[:, -2:]
    for set_name in ("set1", "set2", "set3"):
        params, _ = table_set(range_name, set_name)
        w = weighted_transmissibility(GEL_GLOVE.replace(**params), range_name)
        target = np.array([w.T_pw, w.T_fw])
        excess = np.min(np.max(F / target - 1, axis=1))
        assert excess <= 1e-3, f"{range_name} {set_name}: best front point is {excess:.4%} worse"
    summary = json.loads((default_run / range_name / "summary.json").read_text())
    assert all(entry["within_0.1%"] for entry in summary["thesis_sets"].values())


@pytest.mark.parametrize("range_name", ["low", "medium", "high"])
def test_pareto_csv_is_sorted_non_dominated_and_reevaluates(default_run, range_name):
    header, rows = read_front(default_run / range_name / "pareto.csv")
    F = rows[:, -2:]
    assert np.all(np.diff(F[:, 0]) >= 0), "sorted by T_pw"
    assert np.all(np.diff(F[:, 1]) <= 0), "a sorted front has T_fw non-increasing"
    for row in rows[:: max(1, len(rows) // 7)]:
        params = GEL_GLOVE.replace(**dict(zip(header[:9], row[:9])))
        w = weighted_transmissibility(params, range_name)
        np.testing.assert_allclose([w.T_pw, w.T_fw], row[9:], rtol=1e-12)


def test_summary_json_contents(default_run):
    summary = json.loads((default_run / "high" / "summary.json").read_text())
    assert summary["seed"] == 1 and summary["range"] == "high" and summary["bands"] == list(range(23, 32))
    assert summary["settings"]["pop_size"] == 200 and summary["settings"]["n_generations"] == 500
    stopped = summary["stopped"]
    assert stopped["reason"] in ("converged", "generation limit") and 1 < stopped["generation"] <= 500
    assert summary["n_evaluations"] == 200 * stopped["generation"]
    assert summary["settings"]["stop_tolerance"] == 2e-5 and summary["settings"]["stop_window"] == 50
    assert summary["reference_point"] == [0.5, 0.5] and 0 < summary["hypervolume"] < 0.25
    assert set(summary["sets"]) == {"set1", "set2", "set3"}
    s1, s3 = summary["sets"]["set1"], summary["sets"]["set3"]
    assert s1["T_pw"] <= s3["T_pw"] and s3["T_fw"] <= s1["T_fw"]
    assert set(s1["parameters"]) == set(summary["settings"]["variables"])
    assert isinstance(summary["wall_time_s"], float) and math.isfinite(
        summary["wall_time_s"]
    )  # recorded, not bounded
    for name in ("front.png", "relative_transmissibility.png"):
        assert (default_run / "high" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not (default_run / "high" / "checkpoint.npz").exists()


@pytest.mark.parametrize("objectives", ["weighted", "vpa"])
def test_same_seed_gives_byte_identical_pareto_csv(capsys, tmp_path, objectives):
    for name in ("a", "b"):
        assert (
            run(
                capsys,
                "optimize",
                "--range",
                "medium",
                *SMALL,
                "--seed",
                7,
                "--objectives",
                objectives,
                "--out",
                tmp_path / name,
            )[0]
            == 0
        )
    assert (tmp_path / "a/medium/pareto.csv").read_bytes() == (tmp_path / "b/medium/pareto.csv").read_bytes()


@pytest.mark.parametrize("objectives", ["weighted", "vpa"])
def test_kill_9_then_resume_gives_the_uninterrupted_front(capsys, tmp_path, kill_9_when, objectives):
    args = [
        "optimize",
        "--range",
        "high",
        "--pop",
        "40",
        "--generations",
        "200",
        "--checkpoint-every",
        "5",
        "--seed",
        "3",
        "--objectives",
        objectives,
        "--quiet",
    ]
    assert run(capsys, *args, "--out", tmp_path / "whole")[0] == 0
    killed = tmp_path / "killed"
    checkpoint = killed / "high" / "checkpoint.npz"
    kill_9_when([*args, "--out", killed], checkpoint)
    assert checkpoint.exists() and not (killed / "high" / "pareto.csv").exists(), "killed before completing"
    assert run(capsys, *args, "--out", killed, "--resume")[0] == 0
    assert (killed / "high/pareto.csv").read_bytes() == (tmp_path / "whole/high/pareto.csv").read_bytes()
    assert not checkpoint.exists()


def test_resume_skips_completed_ranges_and_refuses_changed_ones(capsys, tmp_path):
    def low(generations, *extra):
        return run(capsys, "optimize", "--range", "low", "--pop", "10", "--generations", generations, "--out",
                   tmp_path, *extra)  # fmt: skip

    assert low("4")[0] == 0
    before = (tmp_path / "low/summary.json").read_bytes()
    code, out, _ = low("4", "--resume")
    assert code == 0 and "done before" in out
    assert (tmp_path / "low/summary.json").read_bytes() == before
    code, out, err = low("5", "--resume")
    # a finished range made with other settings is not replaced by --resume (issue 44): --overwrite redoes it
    assert code == 2 and "holds a finished run made with other settings" in err
    assert (tmp_path / "low/summary.json").read_bytes() == before
    code, out, _ = low("5", "--overwrite")
    assert code == 0 and "done before" not in out
    assert json.loads((tmp_path / "low/summary.json").read_text())["settings"]["n_generations"] == 5


def test_config_file_sets_variables_ranges_and_settings(capsys, tmp_path):
    config = tmp_path / "opt.toml"
    config.write_text(
        "pop = 12\ngenerations = 3\nseed = 9\n"
        "[parameters]\nk_s = 1200\n"
        "[variables]\nk_6 = [1e5, 1e6]\nc_6 = [10, 200]\n"
        "[ranges]\nwheel = [18, 26]\n"
        "[reference_points]\nwheel = [1.5, 1.5]\n"
    )
    code, out, err = run(capsys, "optimize", "--range", "wheel", "--config", config, "--out", tmp_path / "o")
    assert code == 0, err
    header, rows = read_front(tmp_path / "o/wheel/pareto.csv")
    assert header == ["k_6", "c_6", "T_pw", "T_fw"]
    summary = json.loads((tmp_path / "o/wheel/summary.json").read_text())
    assert summary["bands"] == list(range(18, 27)) and summary["reference_point"] == [1.5, 1.5]
    assert summary["seed"] == 9 and summary["n_evaluations"] == 36 and "thesis_sets" not in summary
    w = weighted_transmissibility(GEL_GLOVE.replace(k_s=1200.0, k_6=rows[0, 0], c_6=rows[0, 1]), (18, 26))
    np.testing.assert_allclose(rows[0, 2:], [w.T_pw, w.T_fw], rtol=1e-12)


def test_progress_off_a_terminal_is_plain_lines_and_quiet_silences_it(capsys, tmp_path):
    code, out, err = run(
        capsys, "optimize", "--range", "low", "--pop", "10", "--generations", "3", "--out", tmp_path
    )
    assert code == 0 and "hypervolume" in out
    assert err.splitlines()[-1].startswith("low: 3/3 generations, ") and "\r" not in err, err
    code, out, err = run(
        capsys,
        "optimize",
        "--range",
        "low",
        "--pop",
        "10",
        "--generations",
        "3",
        "--out",
        tmp_path,
        "--quiet",
        "--overwrite",
    )
    assert code == 0 and out == "" and err == ""


def test_progress_bar_draws_on_a_terminal():
    import io

    from avglove.progress import Progress

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    stream = Terminal()
    bar = Progress(10, "low", "generations", enabled=True, stream=stream)
    bar.update(5)
    bar.close()
    assert "[###############...............] 5/10 generations" in stream.getvalue()
    plain = io.StringIO()  # not a terminal: one line per stage, every interval_s, and at the end
    bar = Progress(10, "reproduce", "steps", stream=plain, interval_s=3600)
    for i, note in ((1, "modal"), (2, "modal"), (3, "sweeps"), (10, "report")):
        bar.update(i, note)
    bar.close()
    lines = plain.getvalue().splitlines()
    assert [line.split(",")[0] for line in lines] == [
        "reproduce: 1/10 steps",
        "reproduce: 3/10 steps",
        "reproduce: 10/10 steps",
    ]
    silent = io.StringIO()
    Progress(10, enabled=False, stream=silent).update(3)
    assert silent.getvalue() == ""


def _toml(tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return path


ERRORS = [
    (
        lambda p: ["--config", _toml(p, "[variables]\nk_6 = [1e6, 1e5]")],
        "variable k_6: lower bound 1000000.0 is not below upper bound 100000.0",
    ),
    (lambda p: ["--config", _toml(p, "[variables]\nk_9 = [1, 2]")], "unknown parameter 'k_9'"),
    (lambda p: ["--config", _toml(p, "[variables]\nk_6 = [1e5]")], "k_6 = [100000.0] must be two numbers"),
    (lambda p: ["--config", _toml(p, "population = 5")], "unknown keys ['population']"),
    (lambda p: ["--config", _toml(p, "pop = 5.5")], "pop = 5.5 is not an integer"),
    (lambda p: ["--config", _toml(p, "[ranges]\nlow = [6, 10]")], "range 'low' is reserved"),
    (lambda p: ["--config", _toml(p, "[ranges]\nx = [30, 20]")], "need 0 <= first <= last <= 43"),
    (lambda p: ["--config", _toml(p, "[reference_points]\nnope = [1, 1]")], "'nope' is not a range"),
    (lambda p: ["--config", p / "missing.toml"], "no such file"),
    (lambda p: ["--pop", "0"], "--pop '0' is not allowed: a whole number from 2 to 10000"),
    (lambda p: ["--pop", "-4"], "--pop '-4' is not allowed"),
    (lambda p: ["--generations", "0"], "--generations '0' is not allowed: a whole number from 1 to 100000"),
    (lambda p: ["--generations", "-1"], "--generations '-1'"),
    (lambda p: ["--seed", "-1"], "--seed '-1' is not allowed"),
    (lambda p: ["--checkpoint-every", "0"], "--checkpoint-every '0' is not allowed"),
    (lambda p: ["--range", "middle"], "--range 'middle' is not allowed: one of low, medium, high, all"),
]


@pytest.mark.parametrize("extra, message", ERRORS)
def test_bad_input_is_one_line_exit_2_and_writes_nothing(capsys, tmp_path, extra, message):
    out = tmp_path / "out"
    code, stdout, err = run(capsys, "optimize", *extra(tmp_path), "--out", out)
    assert code == 2 and stdout == ""
    assert err.count("\n") == 1 and message in err, err
    assert not out.exists()


def test_output_folder_that_cannot_be_written(capsys, tmp_path):
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    code, _, err = run(capsys, "optimize", *SMALL, "--out", blocker)
    assert code == 2 and "exists and is not a folder" in err and err.count("\n") == 1
    code, _, err = run(capsys, "optimize", *SMALL, "--out", blocker / "sub")
    assert code == 2 and f"{str(blocker)!r} is not a folder" in err and err.count("\n") == 1
    assert blocker.read_text() == "x"
    if os.geteuid() != 0:  # root writes anywhere; the two cases above hold for everyone
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        code, _, err = run(capsys, "optimize", *SMALL, "--out", locked / "o")
        assert code == 2 and "is not writable" in err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["optimize", "--pop", "many", "--out", "x"], "--pop 'many' is not a whole number"),
        (["optimize"], "the following arguments are required: --out"),
    ],
)
def test_usage_errors(capsys, argv, message):
    code = main(argv)
    _, err = capsys.readouterr()
    assert code == 2 and message in err and err.count("\n") == 1


def test_the_stop_options_and_config_keys_set_the_convergence_stop(capsys, tmp_path):
    """--stop-tolerance 0 runs every generation; a loose stop from the config file stops early; the
    table says how many generations each range took and why."""
    common = ["optimize", "--range", "high", "--pop", "10", "--generations", "40"]
    code, out, _ = run(capsys, *common, "--stop-tolerance", "0", "--out", tmp_path / "all")
    assert code == 0 and " 40 (limit)" in out, out
    summary = json.loads((tmp_path / "all/high/summary.json").read_text())
    assert summary["stopped"]["reason"] == "generation limit" and summary["n_evaluations"] == 10 * 40
    config = tmp_path / "stop.toml"
    config.write_text("stop_tolerance = 0.05\nstop_window = 2\n")
    code, out, _ = run(capsys, *common, "--config", config, "--out", tmp_path / "loose")
    summary = json.loads((tmp_path / "loose/high/summary.json").read_text())
    generation = summary["stopped"]["generation"]
    assert code == 0 and summary["stopped"]["reason"] == "converged" and generation < 40, summary["stopped"]
    assert f" {generation} (converged)" in out and summary["settings"]["stop_window"] == 2
    assert "0.05 of itself over 2 generations" in summary["stopped"]["rule"]


def test_resume_with_other_settings_over_a_finished_run_is_refused(tmp_path, capsys):
    """--resume --seed 9 over a finished --seed 1 run: refused, the finished run kept; --overwrite replaces it."""
    out = tmp_path / "run"
    small = ["optimize", "--range", "high", "--pop", "8", "--generations", "2", "--out", str(out), "--quiet"]
    assert main(small) == 0
    kept = (out / "high" / "summary.json").read_bytes()
    assert main([*small, "--resume", "--seed", "9"]) == 2
    err = capsys.readouterr().err
    assert "holds a finished run made with other settings (seed 1 -> 9)" in err and err.count("\n") == 1
    assert (out / "high" / "summary.json").read_bytes() == kept
    assert main([*small, "--resume"]) == 0  # the same settings: the finished run found again
    assert (out / "high" / "summary.json").read_bytes() == kept
    assert main([*small, "--overwrite", "--seed", "9"]) == 0
    assert (out / "high" / "summary.json").read_bytes() != kept
