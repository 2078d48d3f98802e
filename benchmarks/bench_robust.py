"""Throughput of the subjects x designs x bands evaluation, in process and on a Dask LocalCluster.

Run: ``python benchmarks/bench_robust.py [--designs 200] [--subjects 1000]``.

Counts subject-design-band evaluations (one 6-DOF solve each, plus the
ungloved reference of that subject) per second. In process the kernel uses
every core (numba threads); on the LocalCluster each of the 2 workers is one
single-threaded process (``NUMBA_NUM_THREADS=1``), so the cluster run shows
the per-worker rate and the cost of Dask's scheduling and data transfer.
The 100-worker figure assumes workers like these, chunks large enough to
keep the per-task overhead measured here small, and a scheduler that is not
the bottleneck (Dask's handles thousands of tasks per second): it is the
measured per-worker rate times 100 times the measured parallel efficiency.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from _timing import best

from avglove.studies.optimization import DesignSpace
from avglove.studies.robust import evaluate_rows, lognormal_subjects


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=200)
    parser.add_argument("--subjects", type=int, default=1000)
    parser.add_argument("--chunk-rows", type=int, default=50_000)
    args = parser.parse_args()
    space = DesignSpace.thesis()
    X = space.lower + np.random.default_rng(0).random((args.designs, 9)) * (space.upper - space.lower)
    subjects = lognormal_subjects(args.subjects, rng=np.random.default_rng(1))
    bands = (23, 31)
    n_eval = args.designs * args.subjects * (bands[1] - bands[0] + 1)

    evaluate_rows(X[:2], space.names, subjects, bands)  # load the compiled kernel
    local_s = best(lambda: evaluate_rows(X, space.names, subjects, bands, chunk_rows=args.chunk_rows), repeat=3)
    local = evaluate_rows(X, space.names, subjects, bands, chunk_rows=args.chunk_rows)

    from dask.distributed import Client, LocalCluster

    workers = 2
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None,
                           env={"NUMBA_NUM_THREADS": "1"})
    client = Client(cluster)
    evaluate_rows(X[:2], space.names, subjects, bands, client=client)  # warm the workers
    start = time.perf_counter()
    remote = evaluate_rows(X, space.names, subjects, bands, client=client, chunk_rows=args.chunk_rows)
    dask_s = time.perf_counter() - start
    one = evaluate_rows(X[:1], space.names, subjects, bands, client=client)
    start = time.perf_counter()
    evaluate_rows(X[:1], space.names, subjects, bands, client=client)
    task_overhead_s = time.perf_counter() - start
    client.close()
    cluster.close()
    del one

    import numba

    numba.set_num_threads(1)
    single_s = best(lambda: evaluate_rows(X, space.names, subjects, bands, chunk_rows=args.chunk_rows), repeat=2)
    per_worker = n_eval / single_s
    efficiency = (n_eval / dask_s) / (workers * per_worker)
    print(f"{args.designs} designs x {args.subjects} subjects x {bands[1] - bands[0] + 1} bands = {n_eval:,} evaluations")
    print(f"  in process (numba, all cores):       {local_s:7.3f} s  {n_eval / local_s:14,.0f} evaluations/s")
    print(f"  LocalCluster, {workers} single-thread workers: {dask_s:7.3f} s  {n_eval / dask_s:14,.0f} evaluations/s")
    print(f"  one single-thread worker's rate:                {per_worker:14,.0f} evaluations/s")
    print(f"  parallel efficiency on the cluster: {efficiency:.0%}; a one-design round trip: {task_overhead_s * 1e3:.0f} ms")
    print(f"  implied for 100 such workers: {100 * per_worker * efficiency:,.0f} evaluations/s "
          "(assumptions in this script's docstring)")
    print(f"  identical results in process and on Dask: {bool(np.array_equal(local, remote))}")
    print(json.dumps({"evaluations": n_eval, "in_process_per_s": n_eval / local_s, "dask_per_s": n_eval / dask_s,
                      "per_worker_per_s": per_worker, "efficiency": efficiency,
                      "implied_100_workers_per_s": 100 * per_worker * efficiency,
                      "identical": bool(np.array_equal(local, remote))}))


if __name__ == "__main__":
    main()
