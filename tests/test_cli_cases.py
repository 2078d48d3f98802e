"""The command-line contract, case by case: each mistake a user made, each now one line and exit 2."""

from __future__ import annotations

import io
import json
import os
import socket
import threading
import time
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

from avglove.cli import COMMANDS, build_parser, main
from avglove.cli._common import Command

SMALL = ["--pop", "4", "--generations", "2", "--quiet"]


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main([str(a) for a in argv])
    return code, out.getvalue(), err.getvalue()


def one_line_error(result, *fragments):
    code, out, err = result
    assert code == 2 and out == "", (code, out, err)
    assert err.count("\n") == 1 and "Traceback" not in err and "Warning" not in err, err
    for fragment in fragments:
        assert fragment in err, err
    return err


OUT_COMMANDS = [
    ["reproduce", "--quick"],
    ["optimize", *SMALL],
    ["simulate", "random", "--duration", "5"],
    ["compare", "--measured", "MEASURED"],
    ["absorber"],
    ["robust", "evaluate", "--subjects", "2", "--in-process"],
    ["robust", "optimize", "--subjects", "2", "--in-process", *SMALL],
]


@pytest.mark.parametrize("argv", OUT_COMMANDS, ids=lambda a: " ".join(a[:2]))
@pytest.mark.parametrize("out", ["/proc/nope", "/proc/nope/deeper", "x" * 300])
def test_out_that_cannot_be_made_is_one_line(tmp_path, argv, out):
    measured = tmp_path / "m.csv"
    measured.write_text("frequency_hz,palm_relative\n16,1.0\n31.5,0.9\n")
    argv = [str(measured) if a == "MEASURED" else a for a in argv]
    target = tmp_path / out if out.startswith("x") else out
    one_line_error(run(*argv, "--out", target), "--out", "cannot be written")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.csv"]


@pytest.mark.parametrize(
    "argv, fragments",
    [
        (
            ["--tuning-hz", "1e200"],
            ["--tuning-hz '1e200' is not allowed: a number >= 1.99054 and <= 2517.85 Hz"],
        ),
        (["--tuning-hz", "-5"], ["--tuning-hz '-5' is not allowed"]),
        (["--tuning-hz", "0"], ["--tuning-hz '0' is not allowed"]),
        (["--mass-ratio", "1e10"], ["--mass-ratio '1e10' is not allowed: a number >= 0.001 and <= 1"]),
        (["--mass-ratio", "-0.1"], ["--mass-ratio '-0.1' is not allowed"]),
        (["--k-nl", "1e6"], ["--k-nl does not apply to --variant tva"]),
        (["--k-nl", "0"], ["--k-nl does not apply to --variant tva"]),
        (["--inertance-ratio", "0.1"], ["--inertance-ratio does not apply to --variant tva"]),
        (
            ["--variant", "nltva", "--levels", "0"],
            ["--levels '0' is not allowed: a number >= 1e-06 and <= 0.05 m"],
        ),
        (["--variant", "nltva", "--levels", "-0.01"], ["--levels '-0.01' is not allowed"]),
        (["--variant", "nltva", "--levels", "nan"], ["--levels 'nan' is not allowed"]),
        (
            ["--variant", "nltva", "--f-range", "4", "1e9"],
            ["--f-range '1e9' is not allowed: a number > 0 and <= 1250 Hz"],
        ),
        (["--levels", "0.01"], ["--levels does not apply to --variant tva"]),
        (["--optimize", "--tuning-hz", "10"], ["--tuning-hz does not apply with --optimize"]),
        (["--optimize", "--variant", "nltva"], ["--variant nltva does not apply with --optimize"]),
        (["--pop", "10"], ["--pop does not apply without --optimize"]),
        (["--range", "low"], ["--range does not apply without --optimize"]),
        (
            ["--variant", "TVA"],
            ["--variant 'TVA' is not allowed: one of tva, tva-inerter, nltva, nltva-inerter"],
        ),
    ],
)
def test_absorber_values_are_checked_before_any_work(argv, fragments):
    one_line_error(run("absorber", *argv), *fragments)


def test_absorber_nonlinear_output_says_its_ranges_are_linear():
    code, out, _ = run("absorber", "--variant", "nltva", "--levels", "0.002", "--f-range", "4", "8", "--json")
    data = json.loads(out)
    assert code == 0 and data["ranges_model"] == "linear (k_nl = 0)" and list(data["nonlinear"]) == ["0.002"]


@pytest.mark.parametrize(
    "address", ["notaurl", "http://127.0.0.1:8786", "tls://127.0.0.1:8786", "", " ", "tcp://127.0.0.1:99999"]
)
def test_scheduler_addresses_that_are_not_tcp_are_refused(address):
    one_line_error(
        run("robust", "evaluate", "--subjects", "2", "--scheduler", address),
        "--scheduler",
        "is not allowed: a Dask scheduler address tcp://HOST:PORT",
    )


def _peer(reply: bytes | None):
    """A loopback TCP server that accepts and then says nothing (None) or ``reply``."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    held = []

    def serve():
        while True:
            try:
                connection, _ = server.accept()
            except OSError:
                return
            held.append(connection)
            if reply:
                try:
                    connection.sendall(reply)
                except OSError:
                    pass

    threading.Thread(target=serve, daemon=True).start()
    return server


@pytest.mark.parametrize("reply", [None, b"\xff" * 64 + b"garbage" * 100], ids=["silent", "garbage"])
def test_a_peer_that_is_not_a_scheduler_is_an_error_not_a_hang(reply, monkeypatch):
    """(The connection timeout shortened to 2 s here: the silent peer is answered when it runs out. What is
    asserted is the answer, not how soon it comes: no test bounds the wall clock.)"""
    import avglove.parallel.scheduler

    monkeypatch.setattr(avglove.parallel.scheduler, "CONNECT_TIMEOUT_S", 2.0)
    server = _peer(reply)
    try:
        address = f"tcp://127.0.0.1:{server.getsockname()[1]}"
        one_line_error(
            run("robust", "evaluate", "--subjects", "2", "--scheduler", address),
            f"--scheduler {address!r} cannot be used",
        )
    finally:
        server.close()


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--samples", "S", "--subjects", "10"], "--subjects does not apply with --samples"),
        (["--samples", "S", "--cv", "0.3"], "--cv does not apply with --samples"),
        (["--samples", "S", "--seed", "3"], "--seed does not apply with --samples"),
        (["--cv", "1e10"], "--cv '1e10' is not allowed: a number >= 0 and <= 1"),
        (["--workers", "3", "--in-process"], "--workers does not apply with --scheduler or --in-process"),
        (["--samples", "HUGE"], "--samples row 1 gives a non-finite response"),
    ],
)
def test_robust_options_that_do_not_apply_or_do_not_fit(tmp_path, argv, fragment):
    samples = tmp_path / "s.csv"
    samples.write_text("m_p,k_3\n0.03,30000\n")
    huge = tmp_path / "h.csv"
    huge.write_text("m_p\n0.03\n")
    argv = [str(samples) if a == "S" else a for a in argv]
    if "HUGE" in argv:  # a hand mass within the ceiling but a hand-arm spring of 0: the hand is free
        huge.write_text("k_0,k_w,k_1,k_2,k_3,c_0,c_w,c_1,c_2,c_3\n" + ",".join(["1e-300"] * 10) + "\n")
        argv = [str(huge) if a == "HUGE" else a for a in argv]
    if "--in-process" not in argv:
        argv.append("--in-process")
    one_line_error(run("robust", "evaluate", *argv), fragment)


def test_a_hand_mass_of_1e300_is_refused_before_any_work():
    one_line_error(
        run("robust", "evaluate", "--set", "m_0=1e300", "--in-process"),
        "--set m_0=1e300: m_0 = 1e+300 is outside its physical range: a mass must be > 0 and <= 10000 kg",
    )


def test_exposure_refuses_a_record_too_slow_for_w_h(tmp_path):
    signal = tmp_path / "x.csv"
    signal.write_text("acceleration_m_s2\n" + "\n".join(str(i % 3) for i in range(500)) + "\n")
    one_line_error(
        run("exposure", "--signal", signal, "--fs", "100"),
        "--fs 100 is not allowed: W_h weights content up to 1250 Hz",
        ">= 2500 Hz",
    )
    timed = tmp_path / "t.csv"
    timed.write_text(
        "time_s,acceleration_m_s2\n" + "\n".join(f"{i / 100!r},{i % 3}" for i in range(500)) + "\n"
    )
    one_line_error(run("exposure", "--signal", timed), "--signal is sampled at 100 Hz")


def test_exposure_hours_beyond_a_day_are_not_printed_as_hours(tmp_path):
    spectrum = tmp_path / "s.csv"
    spectrum.write_text("frequency_hz,acceleration_rms_m_s2\n31.5,0.05\n")
    code, out, _ = run("exposure", "--spectrum", spectrum)
    assert code == 0 and "> 24" in out
    assert not any(
        len(word) > 4 and word.replace(",", "").replace(".", "").isdigit() and float(word) > 24
        for line in out.splitlines()[1:6]
        for word in line.split()[-2:]
    ), out


def test_serve_on_a_busy_port_is_one_line_and_says_nothing_about_serving():
    busy = socket.socket()
    busy.bind(("127.0.0.1", 0))
    busy.listen(1)
    try:
        err = one_line_error(run("serve", "--port", busy.getsockname()[1]), "--port", "cannot serve there")
        assert "designer on" not in err
    finally:
        busy.close()


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["weighted", "--set", "k6=1"], "--set k6=1: unknown parameter 'k6'; did you mean k_6"),
        (["weighted", "--set", "k_6=-1"], "--set k_6=-1: k_6 = -1.0 is outside"),
    ],
)
def test_messages_name_the_option_and_no_internals(argv, fragment):
    err = one_line_error(run(*argv), fragment)
    assert "replace()" not in err and "np.float64" not in err


def test_optimize_into_a_finished_folder_needs_overwrite_or_resume(tmp_path):
    assert run("optimize", "--range", "low", *SMALL, "--out", tmp_path)[0] == 0
    before = (tmp_path / "low" / "pareto.csv").read_bytes()
    one_line_error(
        run("optimize", "--range", "low", *SMALL, "--seed", "5", "--out", tmp_path),
        "already holds a previous run (low/summary.json)",
        "--resume",
        "--overwrite",
    )
    assert (tmp_path / "low" / "pareto.csv").read_bytes() == before
    assert run("optimize", "--range", "low", *SMALL, "--seed", "5", "--out", tmp_path, "--overwrite")[0] == 0
    assert (tmp_path / "low" / "pareto.csv").read_bytes() != before


def test_resume_removes_what_an_interrupted_atomic_write_left(tmp_path):
    folder = tmp_path / "low"
    folder.mkdir()
    leftover = folder / ".checkpoint.pkl.abc123.tmp"
    leftover.write_bytes(b"half a checkpoint")
    assert run("optimize", "--range", "low", *SMALL, "--out", tmp_path, "--resume")[0] == 0
    assert not leftover.exists() and (folder / "pareto.csv").exists()


def test_optimize_takes_set_and_prints_a_json_summary(tmp_path):
    code, out, _ = run("optimize", "--range", "high", *SMALL, "--set", "m_H=1.5", "--out", tmp_path, "--json")
    data = json.loads(out)
    assert code == 0 and data["out"] == str(tmp_path) and set(data["ranges"]) == {"high"}
    high = data["ranges"]["high"]
    assert {"pareto.csv", "summary.json", "front.png"} <= set(high["files"]) and not high["skipped"]
    summary = json.loads((tmp_path / "high" / "summary.json").read_text())
    assert summary["fingerprint"]["base"]["m_H"] == 1.5


def test_a_failed_run_leaves_nothing_new_in_its_folder(tmp_path):
    kept = tmp_path / "notes.txt"
    kept.write_text("mine")
    one_line_error(
        run("simulate", "random", "--duration", "1", "--out", tmp_path / "new"), "--duration 1 is too short"
    )
    one_line_error(run("compare", "--measured", tmp_path / "missing.csv", "--out", tmp_path), "no such file")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"] and kept.read_text() == "mine"


def _leaves():
    for name, entry in COMMANDS.items():
        if isinstance(entry, Command):
            yield [name]
        else:
            yield from ([name, sub] for sub in entry[2])


@pytest.mark.parametrize("path", list(_leaves()), ids=" ".join)
def test_every_command_has_json_quiet_and_help_on_every_option(path):
    parser = build_parser()
    for word in path:
        parser = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction").choices[word]
    options = {s for a in parser._actions for s in a.option_strings}
    assert {"--json", "--quiet"} <= options
    for action in parser._actions:
        assert action.help and action.help.strip(), (path, action.option_strings)
        if (
            action.option_strings
            and action.default not in (None, False, [], "==SUPPRESS==")
            and action.option_strings[0] != "--help"
        ):
            assert "default" in action.help, (path, action.option_strings, action.help)
    if "--out" in options and path != ["serve"]:
        assert "--overwrite" in options


def test_long_commands_report_progress_off_a_terminal(tmp_path):
    code, _, err = run("simulate", "random", "--duration", "5", "--out", tmp_path)
    stages = [line for line in err.splitlines() if line.startswith("simulate: ")]
    assert code == 0 and len(stages) == 4 and stages[-1].startswith("simulate: 4/4 stages"), err


def test_module_entry_point_contract_without_a_terminal(tmp_path):
    import subprocess
    import sys

    env = {**os.environ, "PYTHONWARNINGS": "default"}
    bad = subprocess.run(
        [sys.executable, "-m", "avglove", "absorber", "--tuning-hz", "1e200"],
        capture_output=True,
        text=True,
        env=env,
    )
    assert bad.returncode == 2 and bad.stdout == "" and bad.stderr.count("\n") == 1
    assert Path(tmp_path).exists()


def test_the_committed_reference_is_current():
    """``docs/reference/cli.md`` is in the repository (it reads on GitHub) and equals what the parsers give."""
    from avglove.cli._reference import END, START, reference_markdown

    text = (Path(__file__).resolve().parents[1] / "docs" / "reference" / "cli.md").read_text("utf-8")
    block = text[text.index(START) : text.index(END) + len(END)]
    assert block == reference_markdown(), "run: python -m avglove.cli._reference docs/reference/cli.md"


def test_the_generated_reference_has_every_command_and_option_and_the_readme_names_every_command():
    import argparse

    from avglove.cli import COMMANDS, build_parser
    from avglove.cli._reference import reference_markdown

    text = reference_markdown()
    parsers = [build_parser()]
    seen = 0
    while parsers:
        parser = parsers.pop()
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                parsers += list(action.choices.values())
            elif action.option_strings and action.option_strings[0] != "-h":
                assert f"`{action.option_strings[-1]}" in text, (parser.prog, action.option_strings)
                seen += 1
    assert seen > 150
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text("utf-8")
    for name, entry in COMMANDS.items():
        shown = f"`{name}`" if not isinstance(entry, tuple) else f"`{name} {'|'.join(entry[2])}`"
        assert shown in readme and (f"**`avglove {name}`**" in text or f"**`avglove {name} " in text), name


def test_optimizer_bounds_that_let_the_hand_loose_are_refused(tmp_path):
    config = tmp_path / "loose.toml"
    config.write_text("[variables]\nk_6 = [0, 1e6]\nk_7 = [0, 1e6]\nc_6 = [0, 200]\nc_7 = [0, 200]\n")
    one_line_error(
        run("optimize", "--config", config, *SMALL, "--out", tmp_path / "o"),
        "the lower bounds (0 for k_6, k_7, c_6, c_7) allow a glove that does not tie the hand",
    )
    assert not (tmp_path / "o").exists()
    config.write_text("[variables]\nk_6 = [0, 1e6]\nc_6 = [0, 200]\n")  # the palm side still holds the hand
    assert run("optimize", "--config", config, "--range", "low", *SMALL, "--out", tmp_path / "ok")[0] == 0


def test_robust_refuses_a_glove_that_is_not_there():
    zeros = [f"{k}=0" for k in ("k_4", "k_5", "k_6", "k_7", "c_4", "c_5", "c_6", "c_7")]
    one_line_error(
        run("robust", "evaluate", "--subjects", "3", "--in-process", "--set", *zeros),
        "are not tied to the base",
    )


def test_a_reader_that_leaves_early_gets_no_traceback():
    import subprocess
    import sys

    process = subprocess.Popen(
        [sys.executable, "-m", "avglove", "power", "--freq", *map(str, range(1, 400)), "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    process.stdout.read(10)  # like `| head -c 10`
    process.stdout.close()
    with process.stderr:
        err = process.stderr.read().decode()
    assert process.wait() == 0 and "Traceback" not in err and "Broken pipe" not in err, err


def test_a_failed_run_removes_only_what_it_wrote(tmp_path, monkeypatch, capsys):
    """Another process writes into --out while a run fails: its file, and what was there before, survive."""
    import subprocess
    import sys

    from avglove import reproduce as reproduce_module
    from avglove.errors import AvgloveError
    from avglove.files import atomic_write_text

    out = tmp_path / "shared"
    out.mkdir()
    (out / "before.txt").write_text("there before the run")
    theirs = out / "theirs" / "saved-meanwhile.txt"

    def failing_reproduce(folder, *, quick=False, on_step=None, processes=None):
        atomic_write_text(Path(folder) / "figures" / "ours.png", "written by the run")
        code = f"import pathlib; p = pathlib.Path({str(theirs)!r}); p.parent.mkdir(); p.write_text('x')"
        subprocess.run([sys.executable, "-c", code], check=True)
        raise AvgloveError("the run fails after writing")

    monkeypatch.setattr(reproduce_module, "reproduce", failing_reproduce)
    assert main(["reproduce", "--quick", "--quiet", "--out", str(out)]) == 2
    assert "the run fails after writing" in capsys.readouterr().err
    assert (out / "before.txt").read_text() == "there before the run"
    assert theirs.read_text() == "x"
    assert not (out / "figures").exists()  # the run's own folder and file are gone


def test_a_failed_run_into_a_new_folder_leaves_nothing(tmp_path, monkeypatch):
    from avglove import reproduce as reproduce_module
    from avglove.errors import AvgloveError
    from avglove.files import atomic_write_text

    out = tmp_path / "new" / "report"

    def failing_reproduce(folder, *, quick=False, on_step=None, processes=None):
        atomic_write_text(Path(folder) / "data" / "a.csv", "x\n")
        raise AvgloveError("fails")

    monkeypatch.setattr(reproduce_module, "reproduce", failing_reproduce)
    assert main(["reproduce", "--quick", "--quiet", "--out", str(out)]) == 2
    assert not (tmp_path / "new").exists()


@pytest.mark.parametrize(
    ("redirect", "reason"),
    [(">/dev/full", "No space left on device"), (">&-", "it is closed")],
)
def test_output_that_cannot_be_written_is_one_line_and_exit_2(redirect, reason):
    import shlex
    import subprocess
    import sys

    if redirect == ">/dev/full" and not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full on this system")
    command = f"exec {shlex.quote(sys.executable)} -m avglove weighted --range high --json {redirect}"
    done = subprocess.run(["sh", "-c", command], capture_output=False, stderr=subprocess.PIPE, text=True)
    assert done.returncode == 2, done.stderr
    assert done.stderr == f"avglove weighted: error: standard output: {reason}\n"


def test_a_run_that_replaced_its_results_keeps_them_when_stdout_fails(tmp_path):
    """--overwrite (or --resume) then >/dev/full: the new results stay whole (removing them would leave neither
    the old run nor the new one), and the line says where they are."""
    import shlex
    import subprocess
    import sys

    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full on this system")
    out = tmp_path / "run"
    small = ["optimize", "--range", "high", "--pop", "8", "--generations", "2", "--out", str(out), "--quiet"]
    assert main(small) == 0
    first = (out / "high" / "summary.json").read_text()
    argv = " ".join(shlex.quote(a) for a in [*small, "--seed", "2", "--overwrite", "--json"])
    command = f"exec {shlex.quote(sys.executable)} -m avglove {argv} >/dev/full"
    done = subprocess.run(["sh", "-c", command], stderr=subprocess.PIPE, text=True)
    assert done.returncode == 2
    assert (
        done.stderr
        == f"avglove optimize: error: standard output: No space left on device (the results are written: {out})\n"
    )
    second = json.loads((out / "high" / "summary.json").read_text())
    assert second != json.loads(first) and second["settings"]["seed"] == 2


def test_inputs_that_are_not_regular_files_are_refused_without_reading(tmp_path, capsys):
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    for argv, option in (
        (["weighted", "--config", str(fifo)], "--config"),
        (["exposure", "--spectrum", str(fifo)], "--spectrum"),
        (["compare", "--measured", "/dev/zero"], "--measured"),
        (["compare", "--measured", str(tmp_path)], "--measured"),
    ):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert (
            err.count("\n") == 1 and option in err and ("not a regular file" in err or "directory" in err)
        ), err


def test_an_input_over_the_size_limit_is_refused(tmp_path, monkeypatch, capsys):
    from avglove import io as avglove_io

    monkeypatch.setattr(avglove_io, "MAX_INPUT_BYTES", 64)
    big = tmp_path / "big.csv"
    big.write_text("frequency_hz,palm_relative\n" + "25,0.98\n" * 20)
    assert main(["compare", "--measured", str(big)]) == 2
    err = capsys.readouterr().err
    assert "reads CSV files up to 64" in err and err.count("\n") == 1


def test_a_csv_with_a_byte_order_mark_is_read(tmp_path, capsys):
    path = tmp_path / "excel.csv"
    path.write_bytes("\ufefffrequency_hz,palm_relative\n25,0.98\n50,0.95\n".encode())
    assert main(["compare", "--measured", str(path), "--json"]) == 0
    assert "palm_relative" in json.loads(capsys.readouterr().out)["columns"]


def test_optimize_refuses_to_fix_a_variable_it_optimizes(tmp_path, capsys):
    assert main(["optimize", "--set", "m_g3=0.2", "--range", "high", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert (
        err.startswith("avglove optimize: error: --set m_g3 does not apply: m_g3 is optimized")
        and err.count("\n") == 1
    )
    assert not (tmp_path / "o").exists()


def test_the_limits_the_help_prints_are_accepted(capsys):
    """``absorber --help`` prints the tuning range rounded into it: both printed ends are accepted."""
    import re

    assert main(["absorber", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    low, high = re.findall(r"tuning frequency in Hz, ([\d.]+) to ([\d.]+)", text)[0]
    for value in (low, high):
        assert main(["absorber", "--tuning-hz", value, "--json"]) == 0, value
        capsys.readouterr()


@pytest.mark.parametrize(
    "argv",
    [
        ["transmissibility", "--freq", "10", "--freq", "20"],
        ["absorber", "--variant", "nltva", "--levels", "0.002", "--levels", "0.005"],
    ],
)
def test_an_option_of_several_values_given_twice_is_refused(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    option = argv[-2]
    assert (
        err.endswith(f"{option} is given twice: give all its values after one {option}\n")
        and err.count("\n") == 1
    )


def _lock(folder, pid, command="avglove optimize"):
    import socket

    folder.mkdir(parents=True, exist_ok=True)
    (folder / ".avglove.lock").write_text(
        json.dumps({"pid": pid, "host": socket.gethostname(), "command": command, "started": time.time()})
    )


def test_a_second_run_on_the_same_out_is_refused(tmp_path, capsys):
    out = tmp_path / "run"
    _lock(out, os.getpid())  # a live process holds it
    assert main(["absorber", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert (
        "is being written by another avglove run (avglove optimize, process" in err and err.count("\n") == 1
    )
    assert sorted(p.name for p in out.iterdir()) == [".avglove.lock"]  # the holder's lock is left alone


def test_a_killed_run_s_lock_is_taken_over_and_released(tmp_path, capsys):
    import subprocess
    import sys

    gone = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    )
    out = tmp_path / "run"
    _lock(out, int(gone.stdout))
    assert main(["absorber", "--out", str(out)]) == 0
    capsys.readouterr()
    names = {p.name for p in out.iterdir()}
    assert ".avglove.lock" not in names and "absorber.png" in names


def test_the_guide_states_the_input_limit_and_the_resumable_commands():

    from avglove.io import MAX_INPUT_BYTES

    root = Path(__file__).parents[1]
    guide = (root / "docs" / "guide" / "cli.md").read_text()
    assert f"at most {MAX_INPUT_BYTES // 2**20} MiB" in guide
    resumable = sorted(
        " ".join(command.split()[1:])
        for command in _leaf_labels()
        if "--resume" in build_parser_for(command).format_help()
    )
    assert resumable == ["optimize", "robust optimize", "sensitivity", "tool"]
    readme = " ".join((root / "README.md").read_text().split())
    assert (
        "`optimize`, `robust optimize`, `sensitivity` and `tool --optimize` continue an interrupted run with "
        "`--resume`" in readme
    )
    assert "`--resume` (`optimize`, `robust optimize`, `sensitivity`, `tool --optimize`)" in " ".join(
        guide.split()
    )


def _leaf_labels():
    for name, entry in COMMANDS.items():
        if isinstance(entry, Command):
            yield f"avglove {name}"
        else:
            for member in entry[2]:
                yield f"avglove {name} {member}"


def build_parser_for(label):
    import argparse

    parser = build_parser()
    for word in label.split()[1:]:
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        parser = sub.choices[word]
    return parser


@pytest.mark.parametrize("value", ["1", "99999999999999999999999"])
def test_a_config_value_out_of_range_is_named_as_the_file_writes_it(tmp_path, capsys, value):
    config = tmp_path / "run.toml"
    config.write_text(f"pop = {value}\n")
    assert main(["optimize", "--config", str(config), "--range", "high", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert f": pop = {value} is not allowed: a whole number from 2 to 10000\n" in err
    assert "pop_size" not in err and err.count("\n") == 1


def test_every_option_that_reads_a_file_states_the_size_limit():
    """An input path must be a regular file of at most 64 MiB (avglove.io.read_input): the help says so."""
    import argparse

    from avglove.cli import build_parser
    from avglove.cli._common import INPUT_FILE

    def parsers(parser):
        yield parser
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for sub in action.choices.values():
                    yield from parsers(sub)

    reading = [
        (parser.prog, action.option_strings[0], action.help)
        for parser in parsers(build_parser())
        for action in parser._actions
        if action.metavar in ("CSV", "FILE")
    ]
    assert len(reading) >= 10
    for prog, option, text in reading:
        assert INPUT_FILE in " ".join(text.split()), f"{prog} {option}: {text}"


def test_ctrl_c_while_the_command_line_starts_is_one_line_and_exit_130():
    """SIGINT while the command loads numpy, scipy and numba (its help loads none, so they load when it
    runs: about a second): no traceback."""
    import signal
    import subprocess
    import sys
    import time

    with subprocess.Popen(
        [sys.executable, "-m", "avglove", "robust", "evaluate", "--subjects", "200000", "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    ) as process:
        time.sleep(0.3)
        process.send_signal(signal.SIGINT)
        out, err = process.communicate(timeout=60)
    # 130 from the command, or the interpreter ending by the signal itself (-2): a shell shows 130 for both
    assert process.returncode in (130, -signal.SIGINT), (process.returncode, err)
    assert "Traceback" not in err and "interrupted" in err, err
    assert err.strip().count("\n") == 0 and out == ""


@pytest.mark.parametrize("phase", ["while the commands load", "while the command runs"])
def test_a_ctrl_c_that_python_drops_still_stops_the_command(monkeypatch, capsys, phase):
    """Ctrl-C inside a ``__del__`` (as inside importlib's module-lock callback, where CI once caught
    it): Python drops that KeyboardInterrupt and goes on; the command still exits 130 in one line."""
    import dataclasses
    import signal

    import avglove.cli as cli

    class Dropped:
        def __del__(self):
            signal.raise_signal(signal.SIGINT)

    def dropping(function):
        def wrapped(*args, **kwargs):
            Dropped()  # made and dropped at once: its __del__ runs here
            return function(*args, **kwargs)

        return wrapped

    if phase == "while the commands load":
        monkeypatch.setattr(cli, "build_parser", dropping(cli.build_parser))
    else:
        command = cli._commands()["weighted"]
        monkeypatch.setitem(
            cli._commands(), "weighted", dataclasses.replace(command, run=dropping(command.run))
        )
    handler = signal.getsignal(signal.SIGINT)
    assert cli.main(["weighted", "--range", "low", "--json"]) == 130
    out, err = capsys.readouterr()
    assert err.strip().endswith("interrupted") and err.strip().count("\n") == 0, err
    assert "Exception ignored" not in err and out == ""
    assert signal.getsignal(signal.SIGINT) is handler, "main() leaves the SIGINT handler as it found it"


def test_the_version_is_answered_before_the_commands_load():
    import subprocess
    import sys

    code = "import sys; from avglove.cli import main; main(['--version']); print(sorted(m for m in sys.modules if m.startswith('scipy') or m == 'numba'))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.splitlines()[0].startswith("avglove ") and out.splitlines()[1] == "[]", out


_HELP_EVERYWHERE = """
import contextlib, io, sys
from avglove.cli import _commands, main
from avglove.cli._common import Command
lines = [["--help"]]
for name, entry in _commands().items():
    lines.append([name, "--help"])
    if not isinstance(entry, Command):
        lines += [[name, member, "--help"] for member in entry[2]]
for argv in lines:
    with contextlib.redirect_stdout(io.StringIO()):
        assert main(argv) == 0, argv
print(len(lines), sorted({m.split(".")[0] for m in sys.modules} & set(sys.argv[1:])))
"""

NUMERICAL = ("numpy", "scipy", "numba", "pymoo", "dask", "distributed", "matplotlib", "SALib", "waitress")
"""The libraries a command loads when it runs, never to print its help."""


def test_every_help_is_printed_without_a_numerical_library():
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-c", _HELP_EVERYWHERE, *NUMERICAL], capture_output=True, text=True, check=True
    )
    count, loaded = done.stdout.split(" ", 1)
    assert int(count) >= 20 and loaded.strip() == "[]", done.stdout + done.stderr


_NO_LOCATOR = (
    "import sys, numba.core.caching as caching; caching.CacheImpl._locator_classes = []; "
    "from avglove.cli import main; sys.exit(main(sys.argv[1:]))"
)


def _nobody_without_home():
    """``setpriv`` arguments that run as ``nobody`` (root only), or None where that cannot be done."""
    import pwd
    import shutil

    if not hasattr(os, "geteuid") or os.geteuid() != 0 or shutil.which("setpriv") is None:
        return None
    try:
        nobody = pwd.getpwnam("nobody")
    except KeyError:
        return None
    return ["setpriv", f"--reuid={nobody.pw_uid}", f"--regid={nobody.pw_gid}", "--clear-groups"]


@pytest.mark.parametrize("how", ["no cache locator", "unprivileged, no HOME, read-only cache dir"])
def test_without_a_writable_cache_the_commands_run_and_say_so_once(how, tmp_path):
    """numba's on-disk cache unavailable: every compiled kernel is built without it, and one note says so."""
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k not in ("HOME", "NUMBA_CACHE_DIR")}
    argv = ["robust", "evaluate", "--subjects", "20", "--json"]  # runs the compiled kernel
    if how == "no cache locator":
        command = [sys.executable, "-c", _NO_LOCATOR, *argv]
    else:
        prefix = _nobody_without_home()
        if prefix is None:
            pytest.skip("needs root, setpriv and a 'nobody' user to run unprivileged")
        read_only = tmp_path / "cache"
        read_only.mkdir()
        read_only.chmod(0o555)
        tmp_path.chmod(0o755)
        env["NUMBA_CACHE_DIR"] = str(read_only)
        command = [*prefix, sys.executable, "-m", "avglove", *argv]
    done = subprocess.run(command, capture_output=True, text=True, env=env, cwd="/", timeout=120)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["high"]["T_fw"]["mean"] > 0
    assert done.stderr.count("\n") == 1 and done.stderr.startswith("avglove: note: numba finds no"), (
        done.stderr
    )
