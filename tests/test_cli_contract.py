"""The command-line contract, checked on generated invocations of every command.

For every subcommand, Hypothesis builds argument lists from the command's own
parser: each option is left out or given a value drawn from the ordinary
(small work sizes), the extreme (0, negatives, NaN, inf, 1e308, huge
integers) and the wrong (strings, empty strings, missing, unreadable and
unwritable paths, broken files). Each list runs in process through
``main(argv)``, and the contract is asserted: exit 0 with parseable output
(JSON without NaN or Infinity under ``--json``), or exit 2 with exactly one
line on stderr and nothing new on disk; never a traceback or a warning.

``reproduce`` runs its real argument handling and output-folder checks with
the study itself replaced by a stand-in that writes one file (the real run is
``test_reproduce.py``); ``serve`` binds its real server and returns instead
of serving (the served API is ``test_serve.py``).
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
import shutil
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from avglove.cli import COMMANDS, build_parser, main
from avglove.cli._common import Command

NASTY = [
    "0",
    "-1",
    "-0.5",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "1e400",
    str(10**30),
    str(-(10**30)),
    "",
    " ",
    "abc",
    "1,5",
    "0x10",
    "--",
    "1e-320",
]
"""Values that every option must either accept or refuse in one line."""

WORK = {
    "--pop": ["4", "6"],
    "--generations": ["1", "2"],
    "--subjects": ["1", "3"],
    "--checkpoint-every": ["1"],
    "--stop-tolerance": ["0", "2e-5", "0.05"],
    "--stop-window": ["1", "3"],
    "--duration": ["5", "8"],
    "--fs": ["5000", "3000"],
    "--resolution": ["1.25", "5"],
    "--workers": ["1"],
    "--levels": ["0.002", "0.01"],
    "--psd": ["3", "0.1"],
    "--hours": ["8", "0.5", "24"],
    "--freq": ["10", "100", "0", "1250"],
    "--statistic": ["mean", "p95", "p0", "median", "p101"],
    "--host": ["127.0.0.1", "localhost", "", "no such host.invalid", "::1"],
    "--scheduler": [
        "notaurl",
        "",
        "http://127.0.0.1:8786",
        "tls://127.0.0.1:8786",
        "tcp://127.0.0.1:99999",
        "tcp://:1",
        " ",
    ],
    "--seed": ["1", "7", "0"],
    "--cv": ["0.2", "0", "1"],
    "--correlation": ["0", "0.3", "-0.05"],
    "--max-mass-ratio": ["0.1", "0.5"],
    "--tuning-hz": ["10", "40", "2"],
    "--mass-ratio": ["0.05", "0.5"],
    "--damping-ratio": ["0.05", "0.2"],
    "--inertance-ratio": ["0.05", "0"],
    "--k-nl": ["1e8", "0", "1e5"],
    "--spectrum": ["flat", "wh", "WH"],
    "--samples": ["4", "8", "1000"],
    "--max-samples": ["8", "16"],
    "--tolerance": ["0.5", "0.02"],
    "--variables": ["k_6", "c_7", "k_9", "m_g3"],
    "--harmonics": ["1", "3", "4"],
    "--starts": ["1", "2"],
    "--candidates": ["8", "16"],
    "--bootstrap": ["0", "2"],
    "--params": ["k_6", "c_6", "k_7", "m_p", "k6", "k_6=1"],
    "--bounds": ["k_6=1e5,5e5", "k_6=5e5,1e5", "k_6=-1,2", "c_6=1", "k_7=1e5,2e5"],
    "--handle-accel": ["2.5", "10"],
    "--min-damping-ratio": ["0.05", "0.01"],
    "--blow-hz": ["40", "0.5", "1000", "20"],
    "--pulse-ms": ["3", "25", "0.01", "2000"],
    "--mount-stiffness": ["3e4", "100", "1e8"],
    "--task": ["grinder=3.2:1.5", "breaker=12:0.5", "x", "a=1:0", "a=-1:1", "this tool=1:1"],
}
"""(``--spectrum`` and ``--samples`` here are the non-path options of that name: power's band spectrum and
sensitivity's base sample; the path options of those names draw from :func:`_path_values`.)"""
"""Ordinary values by option: small work sizes, so that a valid invocation is quick."""

PAIRS = {
    "--band": [("4", "1250"), ("10", "200"), ("300", "100")],
    "--f-range": [("4", "6"), ("10", "11"), ("6", "4")],
}

SETS = [
    "k_6=1e6",
    "c_7=50",
    "m_g3=0.1302",
    "k_6=-1",
    "k6=1",
    "m_0=1e300",
    "c_6=nan",
    "k_4",
    "=",
    "k_4=1e400",
    "k_4=1 k_4=2",
    "k_0=0",
    "m_H=1e-300",
    "k_5=abc",
]

CHOICES = {
    "--excitation": ["pulse", "unbalance", "spectrum", "Pulse"],
    "--pulse-shape": ["half-sine", "rectangle", "sine"],
    "--glove": ["gel", "none", "GEL"],
    "--absorber": ["none", "tva", "tva-inerter", "nltva"],
    "--absorber-on": ["tool", "handle", "base"],
    "--optimize": ["mount", "absorber", "glove"],
    "--axis": ["x_h", "y_h", "z_h", "z"],
}
"""Ordinary values of options that take one of a few words."""

ALWAYS = {"--pop", "--generations", "--subjects", "--duration"}
"""Work sizes always drawn, so that their defaults (minutes of work) never run here."""

RARE_FLAGS = {"--optimize", "--quick"}
"""Flags that start long work: drawn less often."""

FILES = {
    "glove.toml": "[parameters]\nk_6 = 1e6\nc_6 = 62\n",
    "flat.toml": "k_6 = 200000.0\n",
    "bad.toml": "k_6 = = 1\n",
    "unknown.toml": "k_66 = 1.0\n",
    "negative.toml": "k_6 = -1.0\n",
    "optimize.toml": "pop = 4\ngenerations = 1\n[variables]\nk_6 = [1e5, 1e6]\nc_6 = [10, 200]\n",
    "ranges.toml": "[ranges]\nx = [30, 20]\n",
    "spectrum.csv": "frequency_hz,acceleration_rms_m_s2\n16,1.0\n31.5,2.0\n63,1.0\n",
    "spectrum_negative.csv": "frequency_hz,acceleration_rms_m_s2\n16,-1.0\n",
    "impedance.csv": "frequency_hz,modulus,phase_deg\n10,145,29\n40,315,-1\n100,158,-1\n400,243,21\n",
    "spectrum_high.csv": "frequency_hz,acceleration_rms_m_s2\n"
    + "".join(f"{f},1.5\n" for f in (200, 250, 315, 400, 500, 630, 800, 1000, 1250)),
    "signal.csv": "acceleration_m_s2\n" + "\n".join(str((i % 7) - 3) for i in range(600)) + "\n",
    "signal_timed.csv": "time_s,acceleration_m_s2\n"
    + "\n".join(f"{i / 5000!r},{(i % 5) - 2}" for i in range(600))
    + "\n",
    "signal_slow.csv": "time_s,acceleration_m_s2\n0,1\n0.01,2\n0.02,1\n",
    "measured.csv": "frequency_hz,palm_relative,finger_relative\n16,1.0,1.0\n31.5,0.9,1.1\n100,0.8,1.2\n",
    "measured_zero.csv": "frequency_hz,palm_relative\n16,0\n",
    "samples.csv": "m_p,k_3\n0.03,30000\n0.035,25000\n",
    "samples_huge.csv": "m_0\n1e300\n",
    "empty.csv": "",
    "header_only.csv": "frequency_hz,palm_relative\n",
    "ragged.csv": "frequency_hz,palm_relative\n16,1,3\n",
    "nan.csv": "frequency_hz,palm_relative\nnan,1\n",
    "fit.csv": "frequency_hz,T_p,T_f\n"
    + "".join(
        f"{f},{1 - i / 40},{1 + i / 50}\n"
        for i, f in enumerate((25, 31.5, 40, 50, 63, 80, 100, 125, 160, 200, 250, 315))
    ),
    "fit_std.csv": "frequency_hz,T_p,T_p_std\n25,1.0,0.03\n50,0.9,0.03\n100,0.8,0.0\n",
    "fit_descending.csv": "frequency_hz,T_p\n100,1.0\n50,0.9\n",
    "force_record.csv": "force_n\n"
    + "".join(f"{800 * max(0.0, math.sin(math.pi * j / 12)) if j < 12 else 0}\n" for j in range(100)),
    "force_short.csv": "force_n\n1\n2\n",
    "force_spectrum.csv": "frequency_hz,amplitude_n\n40,100\n80,50\n120,20\n",
    "force_spectrum_repeated.csv": "frequency_hz,amplitude_n\n40,100\n40,50\n",
}


@pytest.fixture(scope="module")
def fixtures():
    root = Path(tempfile.mkdtemp(prefix="avglove-contract-"))
    for name, text in FILES.items():
        (root / name).write_text(text)
    from avglove.core.hands import hand_preset

    hand = hand_preset("dong2007-grip").to_toml()
    (root / "hand.toml").write_text(hand)
    (root / "hand_unlinked.toml").write_text(hand.replace('b = "finger_skin"', 'b = "z_1"'))
    (root / "hand_negative.toml").write_text(hand.replace("M2 = 0.0897", "M2 = -0.0897"))
    (root / "binary.csv").write_bytes(b"\xff\xfe\x00garbage\x00")
    (root / "folder").mkdir()
    yield root
    shutil.rmtree(root, ignore_errors=True)


def _leaf_commands() -> list[tuple[list[str], Command]]:
    leaves = []
    for name, entry in COMMANDS.items():
        if isinstance(entry, Command):
            leaves.append(([name], entry))
        else:
            leaves += [([name, sub], command) for sub, command in entry[2].items()]
    return leaves


def _parser_of(path: list[str]) -> argparse.ArgumentParser:
    parser = build_parser()
    for word in path:
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        parser = sub.choices[word]
    return parser


def _path_values(option: str, fixtures: Path, work: Path) -> list[str]:
    common = [
        str(fixtures / "missing.csv"),
        str(fixtures / "folder"),
        str(fixtures / "empty.csv"),
        str(fixtures / "binary.csv"),
        "",
        "/proc/nope/x.csv",
    ]
    if option == "--out":
        return [
            str(work / "out"),
            str(work / "out" / "deeper"),
            str(work),
            str(fixtures / "glove.toml"),
            "/proc/nope",
            "",
            str(work / ("x" * 300)),
            str(fixtures / "empty.csv" / "sub"),
        ]
    if option == "--data":
        return [
            str(fixtures),
            str(fixtures / "folder"),
            str(fixtures / "missing"),
            str(fixtures / "glove.toml"),
        ]
    if option == "--config":
        return [
            str(fixtures / n)
            for n in (
                "glove.toml",
                "flat.toml",
                "bad.toml",
                "unknown.toml",
                "negative.toml",
                "optimize.toml",
                "ranges.toml",
            )
        ] + common
    named = {
        "--spectrum": ["spectrum.csv", "spectrum_negative.csv", "signal.csv"],
        "--signal": ["signal.csv", "signal_timed.csv", "signal_slow.csv", "spectrum.csv"],
        "--measured": [
            "measured.csv",
            "measured_zero.csv",
            "nan.csv",
            "ragged.csv",
            "header_only.csv",
            "spectrum.csv",
            "spectrum_high.csv",
            "fit.csv",
            "fit.csv",
            "fit_std.csv",
            "fit_descending.csv",
            "impedance.csv",
        ],
        "--samples": ["samples.csv", "samples_huge.csv", "measured.csv"],
        "--pulse-record": ["force_record.csv", "force_short.csv", "force_spectrum.csv"],
        "--hand": ["hand.toml", "hand_unlinked.toml", "hand_negative.toml", "glove.toml", "bad.toml"],
        "--force-spectrum": [
            "force_spectrum.csv",
            "force_spectrum_repeated.csv",
            "force_record.csv",
            "spectrum.csv",
        ],
    }[option]
    if option == "--hand":
        return (
            ["thesis", "dong2007-grip", "dong2013-x", "dong2099", ""]
            + [str(fixtures / n) for n in named]
            + common
        )
    return [str(fixtures / n) for n in named] + common


PATH_OPTIONS = {
    "--out",
    "--data",
    "--config",
    "--spectrum",
    "--signal",
    "--measured",
    "--samples",
    "--pulse-record",
    "--force-spectrum",
    "--hand",
}


def _values(action: argparse.Action, fixtures: Path, work: Path) -> st.SearchStrategy:
    option = action.option_strings[-1]
    if option in PATH_OPTIONS and action.type is None:  # a path; a typed option of the same name is not
        return st.sampled_from(_path_values(option, fixtures, work)).map(lambda v: [v])
    if option == "--set":
        return st.lists(st.sampled_from(SETS + NASTY[:6]), min_size=1, max_size=3).map(
            lambda items: [w for item in items for w in item.split(" ")]
        )
    if option in PAIRS:
        return st.one_of(
            st.sampled_from(PAIRS[option]).map(list), st.lists(st.sampled_from(NASTY), min_size=2, max_size=2)
        )
    if option == "--range":
        ordinary = st.sampled_from(["low", "medium", "high", "all", "x", "mid"])
    elif option in ("--variant", "--at"):
        ordinary = st.sampled_from(["tva", "tva-inerter", "nltva", "nltva-inerter", "handle", "base", "TVA"])
    elif option in CHOICES:
        ordinary = st.sampled_from(CHOICES[option])
    elif option == "--port":
        ordinary = st.integers(20000, 60000).map(str)
    else:
        ordinary = st.sampled_from(WORK.get(option, ["1", "10", "0.5"]))
    one = st.one_of(ordinary, ordinary, st.sampled_from(NASTY))
    if action.nargs == "+":
        return st.lists(one, min_size=1, max_size=3)
    return one.map(lambda v: [v])


@st.composite
def invocations(draw, path: list[str], fixtures: Path, work: Path) -> list[str]:
    parser = _parser_of(path)
    argv = list(path)
    for action in parser._actions:
        if not action.option_strings or action.option_strings[0] in ("-h", "--help"):
            continue
        option = action.option_strings[-1]
        required = getattr(action, "required", False)
        if isinstance(action, argparse._StoreTrueAction):
            weights = [False] * 5 + [True] if option in RARE_FLAGS else [False, True]
            if draw(st.sampled_from(weights)):
                argv.append(option)
            continue
        if not required and option not in ALWAYS and not draw(st.booleans()):
            continue
        argv.append(option)
        argv += draw(_values(action, fixtures, work))
    if path[0] == "robust" and "--scheduler" not in argv:
        argv.append(
            "--in-process"
        )  # a LocalCluster per example would take seconds; test_robust starts real ones
    if path[0] == "serve" and "--quiet" not in argv:
        argv.append("--quiet")
    if (
        path[0] == "sensitivity"
    ):  # at most 16 as the base sample: seconds, not minutes; test_sensitivity runs real sizes
        argv += [] if "--max-samples" in argv else ["--max-samples", "16"]
        argv += [] if "--samples" in argv else ["--samples", "4"]
    if path[0] == "fit":  # a few candidates and starts: a fit in milliseconds; test_fitting runs the defaults
        argv += [] if "--candidates" in argv else ["--candidates", "8"]
        argv += [] if "--starts" in argv else ["--starts", "1"]
    return argv


def _tree(*roots: Path) -> dict[str, float]:
    found = {}
    for root in roots:
        for folder, dirs, files in os.walk(root):
            for name in dirs + files:
                p = Path(folder) / name
                found[str(p)] = p.lstat().st_mtime_ns
    return found


def _run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def _reject_constant(name: str) -> None:
    raise ValueError(f"JSON holds {name}")


def check_contract(argv: list[str], fixtures: Path, work: Path) -> None:
    before = _tree(fixtures, work)
    code, out, err = _run(argv)
    assert "Traceback" not in err and "Warning" not in err, (argv, err)
    assert code in (0, 2), (argv, code, err)
    if code == 2:
        assert out == "", (argv, out)
        assert err.endswith("\n") and err.count("\n") == 1 and err.startswith("avglove"), (argv, err)
        assert _tree(fixtures, work) == before, (argv, "an error left files behind")
    elif "--json" in argv:
        json.loads(out, parse_constant=_reject_constant)


LEAVES = _leaf_commands()
CHEAP = {"transmissibility", "weighted", "screen", "exposure", "compare", "serve", "power"}
EXAMPLES = {"cheap": 130, "costly": 60}
"""Examples per command: 7 cheap x 130 + 11 costly x 60 = 1,570 invocations a run (the same ones each
run, derandomized; ``AVGLOVE_CONTRACT_SCALE=N`` draws N times as many at random, to explore)."""
SCALE = int(os.environ.get("AVGLOVE_CONTRACT_SCALE", "0") or 0)


@pytest.fixture
def stand_ins(monkeypatch):
    """``reproduce`` without its 20 s of studies, ``serve`` bound but not serving."""
    from avglove import reproduce as reproduce_module
    from avglove.cli import serve as serve_cli

    def quick_reproduce(out, *, quick=False, on_step=None, processes=None):
        from avglove.files import atomic_write_text

        atomic_write_text(Path(out) / "report.html", "<p>stand-in</p>\n")
        return reproduce_module.ReproduceResult(Path(out), (), [])

    real_make_server = serve_cli.make_server

    def bound_only(args):
        server = real_make_server(args)
        server.run = lambda: None
        return server

    monkeypatch.setattr(reproduce_module, "reproduce", quick_reproduce)
    monkeypatch.setattr(serve_cli, "make_server", bound_only)


@pytest.mark.parametrize("path, command", LEAVES, ids=[" ".join(p) for p, _ in LEAVES])
def test_every_invocation_keeps_the_contract(path, command, fixtures, stand_ins):
    examples = EXAMPLES["cheap" if path[0] in CHEAP else "costly"] * max(SCALE, 1)
    work_root = Path(tempfile.mkdtemp(prefix="avglove-work-"))
    counter = iter(range(10**9))

    @settings(
        max_examples=examples,
        deadline=None,
        derandomize=not SCALE,
        database=None,
        suppress_health_check=[
            HealthCheck.too_slow,
            HealthCheck.data_too_large,
            HealthCheck.function_scoped_fixture,
        ],
    )
    @given(st.data())
    def check(data):
        work = work_root / str(next(counter))
        work.mkdir()
        argv = data.draw(invocations(path, fixtures, work))
        check_contract(argv, fixtures, work)
        shutil.rmtree(work, ignore_errors=True)

    try:
        check()
    finally:
        shutil.rmtree(work_root, ignore_errors=True)


@settings(max_examples=200, deadline=None)
@given(
    values=st.lists(st.floats(allow_nan=False, allow_infinity=False), max_size=30),
    bad=st.sampled_from([math.nan, math.inf, -math.inf]),
    where=st.integers(0, 30),
)
def test_the_first_non_finite_number_is_found_where_it_is(values, bad, where):
    """The reply check finds a NaN or infinity by its place, in a list of numbers or beside other data."""
    from avglove.results import first_non_finite

    assert first_non_finite({"a": values, "b": ["text", 10**400, True, values]}) is None
    i = min(where, len(values))
    spoilt = [*values[:i], bad, *values[i:]]
    assert first_non_finite({"a": {"curve": spoilt}}) == f"a.curve[{i}]"
    assert first_non_finite([["x", 1], spoilt]) == f"[1][{i}]"
