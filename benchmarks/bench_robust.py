"""The robust study's evaluation in process and on a 1- and a 2-worker Dask LocalCluster, timed alike.

Run: ``python benchmarks/bench_robust.py [--designs 600] [--subjects 1000]``.

An *evaluation* is one row-band: one design for one subject over one band
(a 6-DOF solve and the ungloved reference of that subject). The default size
is 600 designs x 1,000 subjects x the 9 bands of the high range = 5.4 million
evaluations. Every figure is the best of 5 warm runs, the kinds interleaved so
that a slow spell of the machine hits all alike (the compiled kernel loaded, every worker warmed by :class:`avglove.parallel.cluster.DaskRunner`,
the subjects already on the workers):

- ``in_process_s``: in this process, numba on every core;
- ``dask_1_s``, ``dask_2_s``: one and both workers of a LocalCluster of 2
  single-threaded workers (:func:`avglove.parallel.cluster.local_cluster`;
  one worker: every task sent to the first), the chunks planned by
  :func:`avglove.parallel.cluster.plan_chunks`; ``tasks`` is the 2-worker plan's;
- ``efficiency_2 = dask_1_s / (2 dask_2_s)``;
- ``task_overhead_s``: the wall time per task of a batch of 200 no-op tasks
  sent the way the chunks are, on the 2-worker cluster (best of 5);
- ``row_band_s``: one evaluation's time on one thread in process (best of 5).

The scaling table that follows is a model, not a measurement: a run of W
single-threaded workers like these takes ``compute / W + tasks(W) x overhead``,
with ``tasks(W)`` from the plan and the overhead counted as serial (the
scheduler's), which is pessimistic where the workers' share of it runs in
parallel; data transfer beyond the measured tasks is left out.
The last line is one JSON object.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from _timing import best

from avglove.optimize.space import DesignSpace
from avglove.parallel.cluster import (
    MIN_TASK_ROW_BANDS,
    OVERHEAD_SHARE,
    DaskRunner,
    local_cluster,
    plan_chunks,
)
from avglove.studies.robust import evaluate_rows, evaluate_statistic, lognormal_subjects

BANDS = (23, 31)
REPEAT = 5
NOOP_TASKS = 200


def _noop(shared, i):
    return i


def _timed(fn, times):
    start = time.perf_counter()
    fn()
    times.append(time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=600)
    parser.add_argument("--subjects", type=int, default=1000)
    args = parser.parse_args()
    space = DesignSpace.thesis()
    X = space.lower + np.random.default_rng(0).random((args.designs, 9)) * (space.upper - space.lower)
    subjects = lognormal_subjects(args.subjects, rng=np.random.default_rng(1))
    bands = BANDS[1] - BANDS[0] + 1
    rows = args.designs * args.subjects
    n_eval = rows * bands

    from dask.distributed import Client

    cluster = local_cluster(2)
    client = Client(cluster)
    try:
        first = sorted(client.scheduler_info()["workers"])[0]
        runners = [DaskRunner(client, workers=[first]), DaskRunner(client)]
        local = evaluate_rows(X, space.names, subjects, BANDS)  # loads the compiled kernel
        results = [
            evaluate_rows(X, space.names, subjects, BANDS, client=r) for r in runners
        ]  # subjects shared
        means = [evaluate_statistic(X, space.names, subjects, BANDS, client=r) for r in (None, *runners)]
        times: dict[str, list[float]] = {
            k: []
            for k in (
                "in_process",
                "dask_1",
                "dask_2",
                "noop",
                "mean_in_process",
                "mean_dask_1",
                "mean_dask_2",
            )
        }
        noop_plan = plan_chunks(NOOP_TASKS, MIN_TASK_ROW_BANDS, runners[1].slots)
        noop_args = [(i,) for i in range(NOOP_TASKS)]
        for _ in range(REPEAT):
            _timed(lambda: evaluate_rows(X, space.names, subjects, BANDS), times["in_process"])
            _timed(lambda: evaluate_rows(X, space.names, subjects, BANDS, client=runners[0]), times["dask_1"])
            _timed(lambda: evaluate_rows(X, space.names, subjects, BANDS, client=runners[1]), times["dask_2"])
            _timed(lambda: runners[1].map(noop_plan, _noop, subjects, noop_args), times["noop"])
            for key, runner in (
                ("mean_in_process", None),
                ("mean_dask_1", runners[0]),
                ("mean_dask_2", runners[1]),
            ):
                _timed(
                    lambda runner=runner: evaluate_statistic(X, space.names, subjects, BANDS, client=runner),
                    times[key],
                )
        plan = runners[1].plan(rows, bands)
        spread = runners[1].tasks_per_worker
    finally:
        for runner in runners:
            runner.close()
        client.close()
        cluster.close()
    in_process_s, dask_1_s, dask_2_s = min(times["in_process"]), min(times["dask_1"]), min(times["dask_2"])
    overhead = min(times["noop"]) / NOOP_TASKS

    import numba

    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    part = max(1, args.designs // 10)
    row_band_s = best(lambda: evaluate_rows(X[:part], space.names, subjects, BANDS), repeat=REPEAT) / (
        part * args.subjects * bands
    )
    numba.set_num_threads(threads)
    efficiency_2 = dask_1_s / (2 * dask_2_s)
    identical = bool(
        all(np.array_equal(local, r) for r in results) and all(np.array_equal(means[0], m) for m in means)
    )
    mean_s = [min(times[k]) for k in ("mean_in_process", "mean_dask_1", "mean_dask_2")]
    mean_efficiency_2 = mean_s[1] / (2 * mean_s[2])

    print(f"{args.designs} designs x {args.subjects} subjects x {bands} bands = {n_eval:,} evaluations")
    print(
        f"  in process (numba, {threads} threads):  {in_process_s:7.3f} s  {n_eval / in_process_s:14,.0f} /s"
    )
    print(f"  LocalCluster, 1 of 2 workers:   {dask_1_s:7.3f} s  {n_eval / dask_1_s:14,.0f} /s")
    print(
        f"  LocalCluster, 2 workers:         {dask_2_s:7.3f} s  {n_eval / dask_2_s:14,.0f} /s  "
        f"({plan.tasks} tasks a run; all tasks per worker: {sorted(spread.values())})"
    )
    print(f"  efficiency on 2 workers, dask_1 / (2 dask_2): {efficiency_2:.1%}")
    print(
        f"  the robust objective (the mean over the subjects, reduced on the workers): in process "
        f"{mean_s[0]:.3f} s, 1 worker {mean_s[1]:.3f} s, 2 workers {mean_s[2]:.3f} s; efficiency {mean_efficiency_2:.1%}"
    )
    print(
        f"  per-task overhead ({NOOP_TASKS} no-op tasks): {overhead * 1e3:.2f} ms; one evaluation on one "
        f"thread: {row_band_s * 1e9:.0f} ns"
    )
    print(
        f"  least task for <= {OVERHEAD_SHARE:.0%} overhead: {overhead / (OVERHEAD_SHARE * row_band_s):,.0f} "
        f"evaluations measured, {MIN_TASK_ROW_BANDS:,} in the code (avglove.parallel.cluster)"
    )
    print(f"  identical results in process and on one and two workers: {identical}")
    print("  model (see the docstring): W workers, compute / W + tasks x overhead")
    scaling = {}
    for size in (n_eval, 1000 * n_eval):
        for W in (10, 100, 1000):
            tasks = plan_chunks(size // bands, bands, W).tasks
            wall = size * row_band_s / W + tasks * overhead
            efficiency = size * row_band_s / (W * wall)
            scaling[f"{size}@{W}"] = {"tasks": tasks, "wall_s": wall, "efficiency": efficiency}
            print(
                f"    {size:>16,} evaluations on {W:>4} workers: {tasks:5} tasks, {wall:9.3f} s, "
                f"efficiency {efficiency:.0%}"
            )
    print(
        json.dumps(
            {
                "evaluations": n_eval,
                "in_process_s": in_process_s,
                "dask_1_s": dask_1_s,
                "dask_2_s": dask_2_s,
                "efficiency_2": efficiency_2,
                "objective_s": dict(zip(("in_process", "dask_1", "dask_2"), mean_s)),
                "objective_efficiency_2": mean_efficiency_2,
                "task_overhead_s": overhead,
                "tasks": plan.tasks,
                "row_band_s": row_band_s,
                "identical": identical,
                "model": scaling,
            }
        )
    )


if __name__ == "__main__":
    main()
