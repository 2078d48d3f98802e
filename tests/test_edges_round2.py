"""Edges of issue 44, second round: inputs opened before they are looked at, locks that exist only whole and
are judged by what can be known, and numbers too large for arithmetic refused in one line."""

from __future__ import annotations

import json
import os
import socket
import threading
import time
from pathlib import Path

import pytest

from avglove.cli import main
from avglove.errors import AvgloveError, ConfigError
from avglove.files import LOCK, output_lock
from avglove.io import read_input


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_fifo_is_refused_without_blocking_even_with_no_writer(tmp_path):
    """The path is opened (non-blocking) and then looked at: a FIFO, swapped in or not, never blocks the open.

    Were it opened blocking, the writer below would release it after a while and the read would return data;
    it must be refused instead."""
    fifo = tmp_path / "swapped.csv"
    os.mkfifo(fifo)
    outcome: list[object] = []

    def read() -> None:
        try:
            outcome.append(read_input(fifo, "--measured", "CSV"))
        except ConfigError as error:
            outcome.append(error)

    reader = threading.Thread(target=read)
    reader.start()
    reader.join(5.0)
    if reader.is_alive():  # a blocked open: release it so that the test ends, and fail
        with open(fifo, "wb") as writer:
            writer.write(b"frequency_hz\n1\n")
        reader.join()
    assert isinstance(outcome[0], ConfigError) and "is not a regular file" in str(outcome[0])


def test_a_directory_and_a_missing_file_are_named(tmp_path):
    with pytest.raises(ConfigError, match="is a directory, not a TOML file"):
        read_input(tmp_path, "--config", "TOML")
    with pytest.raises(ConfigError, match="no such file"):
        read_input(tmp_path / "nope.toml", "--config", "TOML")


def _lock_of(folder: Path, **fields) -> None:
    holder = {
        "pid": os.getpid(),
        "host": socket.gethostname(),
        "command": "avglove optimize",
        "started": time.time(),
    }
    (folder / LOCK).write_text(json.dumps({**holder, **fields}))


@pytest.mark.parametrize(
    "fields",
    [{"pid": 10**30}, {"pid": -5}, {"pid": "12"}, {"pid": True}, {"started": "yesterday", "pid": 2**40}],
    ids=["huge pid", "negative pid", "text pid", "bool pid", "text start"],
)
def test_a_lock_whose_pid_no_process_can_have_is_taken_over(tmp_path, fields):
    _lock_of(tmp_path, **fields)
    with output_lock(tmp_path, "avglove optimize"):
        assert json.loads((tmp_path / LOCK).read_text())["pid"] == os.getpid()
    assert not (tmp_path / LOCK).exists()


def test_a_pid_reused_by_a_newer_process_is_not_the_run(tmp_path):
    """A lock that names this process's pid but says its run started long before this process did."""
    _lock_of(tmp_path, started=time.time() - 10**6)
    with output_lock(tmp_path, "avglove optimize"):
        pass


def test_a_live_run_holds_and_another_hosts_lock_names_the_file(tmp_path):
    with output_lock(tmp_path, "avglove optimize"):
        with pytest.raises(AvgloveError, match="is being written by another avglove run"):
            with output_lock(tmp_path, "avglove optimize"):
                pass
    _lock_of(tmp_path, host="elsewhere.example", started=1e300)
    with pytest.raises(AvgloveError) as refused:
        with output_lock(tmp_path, "avglove optimize"):
            pass
    message = str(refused.value)
    assert str(tmp_path / LOCK) in message and "delete" in message and "started ?" in message


def test_two_runs_in_the_lock_window_one_wins(tmp_path, monkeypatch):
    """Both runs pause after writing their lock's content and before placing it (the old empty-lock window):
    exactly one takes the folder, the other is refused, and the lock is never seen empty."""
    import avglove.files as files

    arrived = threading.Barrier(2)
    real_link = os.link
    seen: list[str] = []

    def slow_link(source, target, *args, **kwargs):
        seen.append(Path(source).read_text())
        arrived.wait(timeout=10)
        return real_link(source, target, *args, **kwargs)

    monkeypatch.setattr(files.os, "link", slow_link)
    results: list[str] = []
    refused = threading.Event()

    def one_run() -> None:
        try:
            with output_lock(tmp_path, "avglove optimize"):
                refused.wait(timeout=10)  # the winner holds the folder until the other has been answered
                results.append("ran")
        except AvgloveError:
            results.append("refused")
            refused.set()

    threads = [threading.Thread(target=one_run) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=20)
    assert sorted(results) == ["ran", "refused"], results
    assert len(seen) == 2 and all(json.loads(text)["pid"] == os.getpid() for text in seen)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["weighted", "--config", "{big}"], "k_6 is an integer of 401 digits, too large for a number"),
        (
            ["optimize", "--config", "{big_variables}", "--out", "{out}"],
            "variables.k_6[1] is an integer of 401",
        ),
        (["tool", "--task", "g=1e200:1"], "a_hv from 0 to 10000 m/s^2"),
        (["tool", "--excitation", "spectrum", "--force-spectrum", "{big_force}"], "from 0 to 1e+06 N"),
        (
            [
                "tool",
                "--optimize",
                "mount",
                "--pop",
                "4",
                "--generations",
                "1",
                "--task",
                "x",
                "--out",
                "{out}",
            ],
            "--task 'x'",
        ),
    ],
)
def test_numbers_too_large_for_arithmetic_are_refused_in_one_line(argv, message, tmp_path, capsys):
    files = {
        "big": "k_6 = 1" + "0" * 400 + "\n",
        "big_variables": "[variables]\nk_6 = [1, 1" + "0" * 400 + "]\n",
        "big_force": "frequency_hz,amplitude_n\n40,1e308\n",
    }
    paths = {}
    for name, text in files.items():
        path = tmp_path / (name + (".csv" if "force" in name else ".toml"))
        path.write_text(text)
        paths[name] = str(path)
    out = tmp_path / "out"
    code, _, err = run(capsys, *(a.format(out=out, **paths) for a in argv))
    assert code == 2 and len(err.strip().splitlines()) == 1 and message in err, err
    assert not out.exists()


@pytest.mark.parametrize(
    "argv, message",
    [
        (["tool", "--blow-hz", "1000"], "--blow-hz 1000 with the default 200 harmonics"),
        (["tool", "--blow-hz", "1000", "--harmonics", "150"], "--blow-hz 1000 with --harmonics 150"),
        (
            ["fit", "--measured", "{fit}", "--bootstrap-method", "percentile", "--out", "{out}"],
            "--bootstrap-method percentile does not apply without --bootstrap",
        ),
        (
            [
                "fit-hand",
                "--measured",
                "{impedance}",
                "--bootstrap",
                "0",
                "--bootstrap-method",
                "percentile",
                "--out",
                "{out}",
            ],
            "--bootstrap-method percentile does not apply without --bootstrap",
        ),
    ],
)
def test_a_line_names_the_option_the_user_typed(argv, message, tmp_path, capsys):
    from avglove.studies.samples import sample_path

    out = tmp_path / "out"
    paths = {"fit": sample_path("fit"), "impedance": sample_path("impedance-z"), "out": out}
    code, _, err = run(capsys, *(a.format(**paths) for a in argv))
    assert code == 2 and len(err.strip().splitlines()) == 1 and message in err, err
    assert not out.exists()


@pytest.mark.parametrize("bootstrap, source", [("0", "(Jacobian)"), ("2", "(bootstrap, 2 refits)")])
def test_the_fit_table_says_whose_interval_it_prints(bootstrap, source, tmp_path, capsys):
    from avglove.studies.samples import sample_path

    argv = ["fit", "--measured", str(sample_path("fit")), "--starts", "1", "--candidates", "64"]
    code, out, err = run(capsys, *argv, "--bootstrap", bootstrap, "--out", str(tmp_path / "fit"))
    assert code == 0, err
    header = out.splitlines()[0]
    assert f"95% low {source}" in header and f"95% high {source}" in header


def test_the_help_names_the_tools_and_the_hands(capsys):
    assert main(["--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "force-driven hand-held tools" in text and "--hand" in text


@pytest.mark.parametrize("checkpoint", [False, True])
def test_ctrl_c_names_a_checkpoint_only_where_one_is_kept(tmp_path, capsys, monkeypatch, checkpoint):
    """Ctrl-C of ``tool`` (a command with --resume): the line points to --resume only where --out has a checkpoint."""
    from avglove.cli import tool as tool_module

    out = tmp_path / "out"

    def interrupted(*args):
        if checkpoint:
            (out / "optimization").mkdir(parents=True)
            (out / "optimization" / "checkpoint.npz").write_bytes(b"")
        raise KeyboardInterrupt

    monkeypatch.setattr(tool_module, "hand_and_parameters", interrupted)  # the run's first step
    assert main(["tool", "--out", str(out)]) == 130
    err = capsys.readouterr().err
    assert ("rerun with --resume" in err) is checkpoint, err


def test_a_lock_that_is_a_folder_is_named(tmp_path, capsys):
    """An ``.avglove.lock`` folder in --out: one line naming it and the way past it; the folder untouched."""
    out = tmp_path / "out"
    (out / ".avglove.lock").mkdir(parents=True)
    assert main(["optimize", "--range", "high", "--pop", "8", "--generations", "2", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is a folder, not a lock file: remove it and run again" in err, err
    assert sorted(p.name for p in out.iterdir()) == [".avglove.lock"]


def test_serve_json_prints_its_stop_on_ctrl_c():
    """``serve --json``: Ctrl-C is how it ends: the promised ``{"url": ..., "stopped": true}`` and exit 0."""
    import json
    import signal
    import subprocess
    import sys

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    server = subprocess.Popen(
        [sys.executable, "-m", "avglove", "serve", "--port", str(port), "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert "Ctrl-C to stop" in server.stderr.readline()  # serving: the line comes once it listens
        server.send_signal(signal.SIGINT)
        out, err = server.communicate(timeout=60)
    finally:
        server.kill()
    assert server.returncode == 0 and err == "", err
    assert json.loads(out) == {"url": f"http://127.0.0.1:{port}/", "stopped": True}


def test_ctrl_c_before_anything_is_written_leaves_no_empty_out(tmp_path, capsys, monkeypatch):
    """--out is made when the run starts (its lock); a Ctrl-C before any file: the folder goes again."""
    from avglove.cli import tool as tool_module

    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(tool_module, "hand_and_parameters", interrupted)
    out = tmp_path / "new" / "out"
    assert main(["tool", "--out", str(out)]) == 130
    capsys.readouterr()
    assert not (tmp_path / "new").exists()
    kept = tmp_path / "kept"
    kept.mkdir()
    assert main(["tool", "--out", str(kept)]) == 130  # a folder that was there before stays
    assert kept.is_dir()
