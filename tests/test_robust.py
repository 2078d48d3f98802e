import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from avglove import GEL_GLOVE, AvgloveError, weighted_transmissibility
from avglove.cli import main
from avglove.core.parameters import HAND_ARM_NAMES
from avglove.optimize.nsga2 import run_nsga2
from avglove.optimize.settings import OptimizationSettings
from avglove.optimize.space import DesignSpace
from avglove.parallel.cluster import (
    MAX_TASK_ROWS,
    MIN_TASK_ROW_BANDS,
    TASKS_PER_SLOT,
    DaskRunner,
    local_cluster,
    plan_chunks,
)
from avglove.studies.robust import (
    RobustProblem,
    Subjects,
    evaluate_population,
    evaluate_rows,
    evaluate_statistic,
    lognormal_subjects,
    robust_comparison,
    statistic,
    subjects_from_csv,
)

NAMES = DesignSpace.thesis().names


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("dask.distributed")
    cluster = local_cluster(2)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_subjects_are_lognormal_around_the_nominal_and_seeded():
    a = lognormal_subjects(40000, rng=np.random.default_rng(3), cv=0.3)
    assert a.names == HAND_ARM_NAMES and a.values.shape == (40000, len(HAND_ARM_NAMES))
    nominal = np.array([GEL_GLOVE[n] for n in HAND_ARM_NAMES])
    np.testing.assert_allclose(np.median(a.values, axis=0) / nominal, 1.0, atol=0.01)
    np.testing.assert_allclose(np.std(np.log(a.values), axis=0), np.sqrt(np.log1p(0.09)), rtol=0.02)
    b = lognormal_subjects(10, rng=np.random.default_rng(3), cv=0.3)
    np.testing.assert_array_equal(a.values[:10], b.values)
    c = lognormal_subjects(20000, rng=np.random.default_rng(5), correlation=0.6)
    r = np.corrcoef(np.log(c.values).T)
    assert r[0, 1] == pytest.approx(0.6, abs=0.03)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"cv": -0.1}, "cv = -0.1 is not allowed"),
        ({"correlation": 1.5}, "not positive definite"),
        ({"n": 0}, "subjects = 0 is not allowed"),
    ],
)
def test_subject_errors(kwargs, message):
    args = {"n": 5, "rng": np.random.default_rng(0), **kwargs}
    with pytest.raises(AvgloveError, match=message):
        lognormal_subjects(**args)


def test_each_row_is_the_core_metric_for_that_subject():
    subjects = lognormal_subjects(4, rng=np.random.default_rng(8))
    X = np.array(
        [[0.1302, 1000, 1000, 1e5, 1e5, 1, 0, 16.6, 50.58], [0.0651, 2417, 1, 454779, 454779, 1, 0, 106, 106]]
    )
    F = evaluate_rows(X, NAMES, subjects, (23, 31))
    for d in range(2):
        for s in range(4):
            params = GEL_GLOVE.replace(
                **dict(zip(NAMES, X[d])), **dict(zip(subjects.names, subjects.values[s]))
            )
            w = weighted_transmissibility(params, "high")
            np.testing.assert_allclose(F[d, s], [w.T_pw, w.T_fw], rtol=1e-10)


def test_dask_gives_identical_numbers(client):
    subjects = lognormal_subjects(300, rng=np.random.default_rng(1))
    X = DesignSpace.thesis().lower + np.random.default_rng(2).random((7, 9)) * (
        DesignSpace.thesis().upper - DesignSpace.thesis().lower
    )
    local = evaluate_population(X, NAMES, subjects)
    remote = evaluate_population(X, NAMES, subjects, client=client)
    for name in local.F:
        np.testing.assert_array_equal(local.F[name], remote.F[name])
    np.testing.assert_array_equal(local.passes, remote.passes)
    # several chunks, spread over both workers
    rows_local = evaluate_rows(X, NAMES, subjects, (14, 23), chunk_rows=500)
    rows_remote = evaluate_rows(X, NAMES, subjects, (14, 23), client=client, chunk_rows=500)
    np.testing.assert_array_equal(rows_local, rows_remote)


def test_population_summary_and_screening_share():
    subjects = lognormal_subjects(200, rng=np.random.default_rng(4))
    r = evaluate_population(np.array([[GEL_GLOVE[n] for n in NAMES]]), NAMES, subjects)
    s = r.summary(0)
    F = r.F["high"][0, :, 0]
    assert s["high"]["T_pw"]["p95"] == pytest.approx(np.percentile(F, 95))
    assert s["high"]["T_pw"]["p5"] <= s["high"]["T_pw"]["p50"] <= s["high"]["T_pw"]["p95"]
    medium, high = r.F["medium"][0, :, 0], r.F["high"][0, :, 0]
    assert s["screening_pass_share"] == pytest.approx(np.mean((medium <= 0.9) & (high <= 0.6)))


def test_statistics():
    values = np.arange(1.0, 11.0)[None, :, None] * np.ones((1, 1, 2))
    assert statistic(values, "mean")[0, 0] == 5.5
    assert statistic(values, "p50")[0, 0] == 5.5
    with pytest.raises(AvgloveError, match="statistic = 'median'"):
        statistic(values, "median")
    with pytest.raises(AvgloveError, match="statistic = 'p120'"):
        statistic(values, "p120")


def test_robust_optimization_is_seeded_and_resumable(tmp_path, interrupt_at):
    subjects = lognormal_subjects(30, rng=np.random.default_rng(6))
    settings = OptimizationSettings(pop_size=12, n_generations=12, seed=3, checkpoint_every=4)
    whole = run_nsga2(RobustProblem("high", subjects, "p95"), settings)
    again = run_nsga2(RobustProblem("high", subjects, "p95"), settings)
    np.testing.assert_array_equal(whole.F, again.F)

    checkpoint = tmp_path / "checkpoint.npz"
    interrupt_at(RobustProblem("high", subjects, "p95"), settings, checkpoint, 9)
    resumed = run_nsga2(RobustProblem("high", subjects, "p95"), settings, checkpoint=checkpoint, resume=True)
    np.testing.assert_array_equal(resumed.F, whole.F)
    other = Subjects(subjects.names, subjects.values * 1.01)
    interrupt_at(RobustProblem("high", subjects, "p95"), settings, checkpoint, 9)
    with pytest.raises(AvgloveError, match="other settings"):
        run_nsga2(RobustProblem("high", other, "p95"), settings, checkpoint=checkpoint, resume=True)


def test_robust_against_nominal_on_the_same_population(client):
    subjects = lognormal_subjects(40, rng=np.random.default_rng(7))
    c = robust_comparison(
        "high", subjects, OptimizationSettings(pop_size=16, n_generations=10), client=client
    )
    rows = {r["design"]: r for r in c["rows"]}
    assert set(rows) == {f"{k} set{i}" for k in ("nominal optimum", "robust optimum") for i in (1, 2, 3)}
    # the robust Set 1 is chosen on the population: it is no worse there than the nominal Set 1
    assert rows["robust optimum set1"]["mean_T_pw"] <= rows["nominal optimum set1"]["mean_T_pw"] * 1.02


def test_robust_evaluate_runs_in_process_unless_told_and_says_so(capsys, monkeypatch):
    """One glove over the population is too little work for a cluster: no LocalCluster starts (issue 33)."""
    import avglove.parallel.cluster as cluster

    def refuse(*args, **kwargs):
        raise AssertionError("robust evaluate started a LocalCluster by default")

    monkeypatch.setattr(cluster, "local_cluster", refuse)
    assert main(["robust", "evaluate", "--subjects", "5"]) == 0
    last = capsys.readouterr().out.splitlines()[-1]
    assert last == "ran in this process (the default of robust evaluate; --workers N runs it on Dask)"
    assert main(["robust", "evaluate", "--subjects", "5", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["cluster"] == {"in_process": True}


def test_cli_robust_evaluate_json_and_csv_samples(capsys, tmp_path):
    code = main(["robust", "evaluate", "--subjects", "50", "--in-process", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["subjects"] == 50 and set(data["high"]) == {"T_pw", "T_fw"}
    assert (
        set(data["high"]["T_pw"]) == {"mean", "p5", "p50", "p95"} and 0 <= data["screening_pass_share"] <= 1
    )
    samples = tmp_path / "subjects.csv"
    samples.write_text("m_p,k_3\n1.2,50000\n1.6,60000\n1.4,55000\n")
    code = main(
        [
            "robust",
            "evaluate",
            "--samples",
            str(samples),
            "--in-process",
            "--json",
            "--out",
            str(tmp_path / "o"),
        ]
    )
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["subjects"] == 3
    assert (tmp_path / "o" / "population.csv").exists()
    assert subjects_from_csv(samples).values.shape == (3, len(HAND_ARM_NAMES))


def test_cli_robust_optimize_writes_and_resumes(capsys, tmp_path):
    args = [
        "robust",
        "optimize",
        "--range",
        "low",
        "--subjects",
        "20",
        "--pop",
        "10",
        "--generations",
        "4",
        "--in-process",
        "--quiet",
        "--out",
        str(tmp_path),
    ]
    assert main(args) == 0
    summary = json.loads((tmp_path / "low" / "summary.json").read_text())
    assert summary["statistic"] == "mean" and len(summary["comparison"]) == 6
    first = (tmp_path / "low" / "robust_pareto.csv").read_bytes()
    assert main(args + ["--resume"]) == 0
    assert (tmp_path / "low" / "robust_pareto.csv").read_bytes() == first


@pytest.mark.parametrize(
    "argv, message",
    [
        (
            ["optimize", "--statistic", "median", "--out", "x"],
            "--statistic 'median' is not allowed: mean or p0 ... p100",
        ),
        (["evaluate", "--cv", "-1"], "--cv '-1' is not allowed: a number >= 0 and <= 1"),
        (["evaluate", "--workers", "0"], "--workers '0' is not allowed: a whole number from 1 to 64"),
        (
            ["evaluate", "--subjects", "0", "--in-process"],
            "--subjects '0' is not allowed: a whole number from 1 to 1000000",
        ),
    ],
)
def test_cli_robust_errors(capsys, argv, message):
    code = main(["robust", *argv])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and message in err and err.count("\n") == 1, err


def test_cli_robust_samples_errors(capsys, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("m_p,k_6\n1.2,50000\n")
    assert main(["robust", "evaluate", "--samples", str(bad), "--in-process"]) == 2
    assert "unknown columns ['k_6']" in capsys.readouterr().err


@pytest.mark.parametrize("range_name", ["low", "medium", "high"])
def test_robust_sets_never_lose_to_nominal_on_the_same_population(range_name):
    subjects = lognormal_subjects(60, rng=np.random.default_rng(11))
    c = robust_comparison(range_name, subjects, OptimizationSettings(pop_size=20, n_generations=10))
    rows = {r["design"]: r for r in c["rows"]}
    assert rows["robust optimum set1"]["mean_T_pw"] <= rows["nominal optimum set1"]["mean_T_pw"]
    assert rows["robust optimum set3"]["mean_T_fw"] <= rows["nominal optimum set3"]["mean_T_fw"]
    d = c["dominance"]
    assert d["nominal_points_weakly_dominated"] == d["nominal_front_points"] > 0


def test_the_pass_shares_the_guide_cites(capsys):
    from avglove.thesis import table_set

    params, _ = table_set("high", "set2")
    shares = {}
    for label, assignments in (("gel", []), ("high set2", [f"{k}={v!r}" for k, v in params.items()])):
        argv = ["robust", "evaluate", "--in-process", "--json"] + (
            ["--set", *assignments] if assignments else []
        )
        assert main(argv) == 0
        shares[label] = json.loads(capsys.readouterr().out)["screening_pass_share"]
    assert shares == {"gel": 0.0, "high set2": 0.046}
    guide = " ".join(
        (Path(__file__).resolve().parents[1] / "docs" / "guide" / "robust.md").read_text().split()
    )
    assert (
        "With the defaults (1,000 subjects, cv 20%, seed 1) the share is 0% for the gel glove and 4.6% for the "
        "thesis's high-range Set 2"
    ) in guide


def test_kill_during_the_second_range_then_resume_redoes_no_finished_work(tmp_path, kill_9_when):
    args = [
        "robust",
        "optimize",
        "--range",
        "all",
        "--subjects",
        "40",
        "--pop",
        "12",
        "--generations",
        "150",
        "--seed",
        "2",
        "--in-process",
        "--quiet",
    ]
    assert main(args + ["--out", str(tmp_path / "whole")]) == 0
    killed = tmp_path / "killed"
    marker = (
        killed / "medium" / "nominal" / "summary.json"
    )  # medium's nominal run is done: its robust run is under way
    kill_9_when([*args, "--out", killed], marker)
    assert marker.exists() and not (killed / "medium" / "summary.json").exists(), (
        "killed inside the second range"
    )
    kept = {p: (p.stat().st_mtime_ns, p.read_bytes()) for p in (killed / "low" / "summary.json", marker)}
    assert main(args + ["--out", str(killed), "--resume"]) == 0
    for path, (mtime, content) in kept.items():
        assert path.stat().st_mtime_ns == mtime and path.read_bytes() == content, f"{path} was redone"
    for name in ("low", "medium", "high"):
        for csv_name in ("robust_pareto.csv", "nominal_pareto.csv"):
            assert (killed / name / csv_name).read_bytes() == (
                tmp_path / "whole" / name / csv_name
            ).read_bytes()


@settings(max_examples=300, deadline=None, derandomize=True)
@given(rows=st.integers(0, 10**8), bands=st.integers(1, 40), slots=st.integers(0, 2000))
def test_the_chunk_plan_covers_every_row_in_tasks_sized_to_the_cluster(rows, bands, slots):
    plan = plan_chunks(rows, bands, slots)
    starts, stops = np.array(plan.bounds).T
    assert starts[0] == 0 and stops[-1] == rows and np.array_equal(starts[1:], stops[:-1])
    sizes = stops - starts
    assert sizes.max() - sizes.min() <= 1 and sizes.max() <= MAX_TASK_ROWS
    if slots == 0:
        assert not plan.on_cluster
    elif not plan.on_cluster:  # in process only where the work does not fill min(slots, 2) least tasks
        assert rows * bands < min(slots, 2) * (MIN_TASK_ROW_BANDS + bands), plan.reason
    else:
        assert plan.tasks >= min(slots, 2), plan.reason
        assert sizes.min() * bands >= MIN_TASK_ROW_BANDS, "a task too small to amortise its overhead"
        room = rows * bands // MIN_TASK_ROW_BANDS
        assert plan.tasks >= min(TASKS_PER_SLOT * slots, room // 2), (
            "work that allows it is spread over the slots"
        )


def test_any_cut_and_any_place_give_identical_numbers(client):
    subjects = lognormal_subjects(1000, rng=np.random.default_rng(12))
    space = DesignSpace.thesis()
    X = space.lower + np.random.default_rng(13).random((120, 9)) * (space.upper - space.lower)
    whole = evaluate_rows(X, NAMES, subjects, (14, 23))
    for chunk_rows in (1, 333, 10_000, 10**6):
        np.testing.assert_array_equal(
            evaluate_rows(X[:3] if chunk_rows == 1 else X, NAMES, subjects, (14, 23), chunk_rows=chunk_rows),
            whole[:3] if chunk_rows == 1 else whole,
        )
    runner = DaskRunner(client)
    try:
        for name in ("mean", "p95"):
            expected = statistic(whole, name)
            np.testing.assert_array_equal(evaluate_statistic(X, NAMES, subjects, (14, 23), name), expected)
            np.testing.assert_array_equal(
                evaluate_statistic(X, NAMES, subjects, (14, 23), name, client=runner), expected
            )
        assert runner.last_plan.on_cluster and runner.last_plan.tasks == 4, runner.last_plan
        counts = (
            runner.tasks_per_worker
        )  # the scheduler places them (and may steal a queued one): both ran some
        assert len(counts) == 2 and min(counts.values()) >= 1 and sum(counts.values()) == 8, counts
        summary = runner.summary()
        assert (
            summary["workers"] == 2
            and summary["numba_threads_per_worker"] == [1]
            and summary["calls_on_cluster"] == 2
        )
    finally:
        runner.close()
    with pytest.raises(ValueError, match="not workers of this client"):
        DaskRunner(client, workers=["tcp://nowhere:1"])


def test_a_default_robust_optimize_runs_tasks_on_both_workers(client, capsys, tmp_path):
    from dask.distributed import get_task_stream

    # the defaults of the population and of NSGA-II (pop 60, 1,000 subjects); two generations keep it short
    with get_task_stream(client) as stream:
        code = main(
            [
                "robust",
                "optimize",
                "--range",
                "high",
                "--generations",
                "2",
                "--scheduler",
                client.scheduler.address,
                "--json",
                "--quiet",
                "--out",
                str(tmp_path),
            ]
        )
    assert code == 0
    data = json.loads(capsys.readouterr().out)["high"]
    workers = {record["worker"] for record in stream.data if "_run_task" in str(record["key"])}
    assert workers == set(client.scheduler_info()["workers"]), "the scheduler saw tasks on both workers"
    assert data["cluster"]["calls_on_cluster"] >= 2 and len(data["cluster"]["tasks_per_worker"]) == 2


def test_at_the_defaults_robust_sets_never_lose_to_nominal(tmp_path, capsys):
    # robust optimize at its defaults (1,000 subjects, pop 60 x 100 generations, seed 1), in process
    assert main(["robust", "optimize", "--in-process", "--json", "--quiet", "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    for range_name in ("low", "medium", "high"):
        summary = data[range_name]
        assert summary["subjects"] == 1000 and summary["settings"]["pop_size"] == 60
        rows = {r["design"]: r for r in summary["comparison"]}
        assert rows["robust optimum set1"]["mean_T_pw"] <= rows["nominal optimum set1"]["mean_T_pw"], (
            range_name
        )
        assert rows["robust optimum set3"]["mean_T_fw"] <= rows["nominal optimum set3"]["mean_T_fw"], (
            range_name
        )
        d = summary["dominance"]
        assert d["nominal_points_weakly_dominated"] == d["nominal_front_points"] > 0, range_name
        assert summary["cluster"] == {"in_process": True}


def test_ctrl_c_at_the_terminal_stops_a_local_cluster_run_in_one_line(tmp_path):
    """SIGINT to the whole process group, as a terminal sends it, while --workers 1 runs: the workers
    ignore it, the command closes them, says one line with the resume hint and exits 130."""
    import os
    import signal
    import subprocess
    import sys
    import time

    # long enough (minutes) that the interruption lands mid-run, however fast the machine
    argv = [sys.executable, "-m", "avglove", "robust", "optimize", "--range", "low", "--subjects", "400"]
    argv += ["--pop", "40", "--generations", "5000", "--workers", "1", "--out", str(tmp_path / "run")]
    with subprocess.Popen(argv, stderr=subprocess.PIPE, text=True, start_new_session=True) as process:
        deadline = time.monotonic() + 120
        seen = [""]
        while time.monotonic() < deadline and "generations" not in seen[-1]:
            seen.append(process.stderr.readline())
        assert process.poll() is None, ("the run ended before it was interrupted", seen)
        os.killpg(process.pid, signal.SIGINT)
        rest = process.stderr.read()
        code = process.wait(60)
    assert code == 130, (code, seen, rest)
    assert "Traceback" not in rest and "interrupted" in rest, rest
    # the resume hint where a checkpoint was kept (the run may be stopped before its first one)
    kept = any((tmp_path / "run").rglob("*checkpoint*"))
    assert ("--resume" in rest) is kept, (kept, rest)
