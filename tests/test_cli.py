import json
import shutil
import subprocess
import sys

import pytest

from avglove.cli import main
from avglove.thesis import table_set

SETS = [(r, s) for r in ("low", "medium", "high") for s in ("set1", "set2", "set3")]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def run_exit(capsys, *argv):
    """Run a command that argparse itself rejects: main returns its exit code, it does not raise."""
    return run(capsys, *argv)


@pytest.mark.parametrize("range_name, set_name", SETS)
def test_weighted_json_reproduces_tables_5_1_to_5_3(capsys, range_name, set_name):
    params, objectives = table_set(range_name, set_name)
    code, out, err = run(
        capsys,
        "weighted",
        "--range",
        range_name,
        "--set",
        *(f"{k}={v!r}" for k, v in params.items()),
        "--json",
    )
    assert code == 0 and err == ""
    data = json.loads(out)
    assert list(data) == [range_name]
    assert data[range_name]["bands"] == list(
        range(*{"low": (6, 15), "medium": (14, 24), "high": (23, 32)}[range_name])
    )
    for name in ("T_pw", "T_fw"):
        assert data[range_name][name] == pytest.approx(objectives[name], rel=5e-3), (
            range_name,
            set_name,
            name,
        )


def test_weighted_all_ranges_and_table(capsys):
    code, out, _ = run(capsys, "weighted", "--json")
    assert code == 0 and list(json.loads(out)) == ["low", "medium", "high"]
    code, out, _ = run(capsys, "weighted", "--range", "high")
    assert code == 0 and "T_pw" in out and "23-31" in out


def test_transmissibility_json_shape(capsys):
    code, out, _ = run(capsys, "transmissibility", "--freq", "10", "100", "--set", "k_6=1e6", "--json")
    data = json.loads(out)
    assert code == 0 and data["frequency_hz"] == [10.0, 100.0]
    for site in ("palm", "finger"):
        assert list(data[site]) == ["ungloved", "gloved", "relative"]
        assert data[site]["relative"][0] == pytest.approx(data[site]["gloved"][0] / data[site]["ungloved"][0])
    code, out, _ = run(capsys, "transmissibility", "--freq", "10")
    assert code == 0 and "finger T" in out


def test_screen(capsys):
    code, out, _ = run(capsys, "screen", "--json")
    data = json.loads(out)
    assert code == 0 and data["verdict"] == "fail"
    assert {"weighted", "band_mean"} <= set(data)
    code, out, _ = run(capsys, "screen")
    assert code == 0 and "verdict" in out and "ISO 10819:2013" in out


def test_config_file_then_set(capsys, tmp_path):
    config = tmp_path / "glove.toml"
    config.write_text("[parameters]\nk_6 = 1e6\nc_6 = 62\n")
    _, out_file, _ = run(capsys, "weighted", "--range", "low", "--config", str(config), "--json")
    _, out_set, _ = run(capsys, "weighted", "--range", "low", "--set", "k_6=1e6", "c_6=62", "--json")
    assert json.loads(out_file) == json.loads(out_set)
    flat = tmp_path / "flat.toml"
    flat.write_text("k_6 = 1000000\n")
    _, out_flat, _ = run(
        capsys, "weighted", "--range", "low", "--config", str(flat), "--set", "c_6=62", "--json"
    )
    assert json.loads(out_flat) == json.loads(out_set)


def _bad_toml(tmp_path, text, name="bad.toml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


ERRORS = [
    (["weighted", "--set", "k_44=1"], "unknown parameter 'k_44'"),
    (["screen", "--set", "k_4=abc"], "'abc' is not a number"),
    (["screen", "--set", "k_4"], "--set 'k_4' is not NAME=VALUE"),
    (["screen", "--set", "k_4=1", "k_4=2"], "--set names 'k_4' twice"),
    (
        ["weighted", "--set", "k_4=-5"],
        "--set k_4=-5: k_4 = -5.0 is outside its physical range: a stiffness must be >= 0 and <= 1e+15 N/m",
    ),
    (
        ["weighted", "--set", "m_g3=0"],
        "--set m_g3=0: m_g3 = 0.0 is outside its physical range: a mass must be > 0 and <= 10000 kg",
    ),
    (["weighted", "--set", "c_6=nan"], "c_6 = nan is not finite"),
    (["transmissibility", "--freq", "-3"], "--freq '-3' is not allowed: a number >= 0 and <= 100000 Hz"),
    (["transmissibility", "--freq", "inf"], "--freq 'inf' is not allowed"),
]


@pytest.mark.parametrize("argv, message", ERRORS)
def test_errors_are_one_line_and_exit_2(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and message in err, err
    assert "Traceback" not in err


ARGPARSE_ERRORS = [
    (["weighted", "--range", "mid"], "--range 'mid' is not allowed: one of low, medium, high, all"),
    (["transmissibility"], "the following arguments are required: --freq"),
    (["transmissibility", "--freq", "ten"], "--freq 'ten' is not a number"),
    ([], "the following arguments are required: COMMAND"),
    (["optimise"], "COMMAND 'optimise' is not allowed: one of transmissibility"),
    (["screen", "--bogus"], "unrecognized arguments: --bogus"),
]


@pytest.mark.parametrize("argv, message", ARGPARSE_ERRORS)
def test_usage_errors_are_one_line_and_exit_2(capsys, argv, message):
    code, out, err = run_exit(capsys, *argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and message in err, err


@pytest.mark.parametrize(
    "content, message",
    [
        (None, "no such file"),
        ("k_6 = = 1", "is not valid TOML"),
        ("k_66 = 1.0", "unknown parameter 'k_66'"),
        ('k_6 = "stiff"', "k_6 = 'stiff' is not a number"),
        ("k_6 = true", "k_6 = True is not a number"),
        ("[parameters]\nk_6 = 1.0\n[other]\nx = 1", "unknown keys ['other'] beside [parameters]"),
        ("k_6 = -1.0", "k_6 = -1.0 is outside its physical range"),
    ],
)
def test_bad_config_files(capsys, tmp_path, content, message):
    path = tmp_path / "glove.toml"
    if content is not None:
        path.write_text(content)
    code, out, err = run(capsys, "weighted", "--config", str(path))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and message in err, err


def test_config_that_is_a_directory(capsys, tmp_path):
    code, out, err = run(capsys, "screen", "--config", str(tmp_path))
    assert code == 2 and out == "" and "is a directory" in err and err.count("\n") == 1


def test_console_script_and_module_entry_points():
    exe = shutil.which("avglove")
    commands = [[sys.executable, "-m", "avglove"]] + ([[exe]] if exe else [])
    for command in commands:
        ok = subprocess.run(
            command + ["weighted", "--range", "low", "--json"], capture_output=True, text=True
        )
        assert ok.returncode == 0 and "T_pw" in json.loads(ok.stdout)["low"]
        bad = subprocess.run(command + ["screen", "--set", "k_4=-1"], capture_output=True, text=True)
        assert bad.returncode == 2 and bad.stdout == ""
        assert bad.stderr.count("\n") == 1 and "Traceback" not in bad.stderr
