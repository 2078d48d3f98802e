"""Chunks sized to a Dask cluster, with every worker warmed: the scale-out of the robust study.

The robust study evaluates designs x subjects *rows*, each over the bands of a
range; its unit of work is the *row-band* (one 6-DOF solve and the ungloved
reference of that subject). :func:`plan_chunks` cuts ``rows`` into tasks:

- at most :data:`MAX_TASK_ROWS` rows per task (the memory of one kernel call);
- at least :data:`MIN_TASK_ROW_BANDS` row-bands per task, so that Dask's
  per-task cost (:data:`TASK_OVERHEAD_S`, from measurements) stays within
  :data:`OVERHEAD_SHARE` of the task's compute (:data:`ROW_BAND_S`);
- :data:`TASKS_PER_SLOT` tasks per worker thread where the work allows that;
- none at all, *in process*, where the work does not fill one such task per
  worker thread (at most two): one task on one worker is only overhead.

:func:`local_cluster` starts the workers this work runs best on: one
thread each, numba and BLAS single-threaded, and glibc's own memory trimming
(Dask's nannies set ``MALLOC_TRIM_THRESHOLD_``, which disables glibc's
adaptive mmap threshold, so every large temporary array is mapped and
unmapped anew: measured, the same chunks then cost about 40% more CPU).

The constants were measured on a 2-core machine with
``benchmarks/bench_robust.py``, which prints them again on any machine. The
chunking never changes a number: every row is computed alone, so any cut
gives bit-identical results (tested).

:class:`DaskRunner` holds a client: at start it warms every worker (the
compiled kernel loaded from numba's cache or compiled) and asks each how many
numba threads it runs; while it runs it counts the tasks each worker ran and
the calls it kept in process, for the run's summary.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = [
    "TASK_OVERHEAD_S",
    "ROW_BAND_S",
    "OVERHEAD_SHARE",
    "MIN_TASK_ROW_BANDS",
    "MAX_TASK_ROWS",
    "TASKS_PER_SLOT",
    "KERNEL_ROWS",
    "ChunkPlan",
    "plan_chunks",
    "DaskRunner",
    "runner_for",
    "run_plan",
    "local_cluster",
]

TASK_OVERHEAD_S = 2.0e-3
"""The wall time per task the plan allows for (s). bench_robust.py measures a batch of no-op tasks on a
2-worker LocalCluster: 1.7-1.9 ms a task when the scheduler placed them, 0.9-1.1 ms with the runner's
round robin; 2 ms keeps a margin for a busier scheduler."""

ROW_BAND_S = 8.0e-8
"""Compute time of one row-band on one single-threaded worker (s); bench_robust.py measures 72-75 ns."""

OVERHEAD_SHARE = 0.1
"""The most of a task's time that the per-task overhead may take."""

MIN_TASK_ROW_BANDS = math.ceil(TASK_OVERHEAD_S / (OVERHEAD_SHARE * ROW_BAND_S))
"""The least row-bands in a task: the overhead is then at most :data:`OVERHEAD_SHARE` of it."""

MAX_TASK_ROWS = 1_000_000
"""The most rows in one task (in process, one chunk): bounds the memory of its inputs and results."""

KERNEL_ROWS = 10_000
"""Rows per kernel call within a task, so that its working set stays small: of 5,000, 10,000 and 20,000,
10,000 gave the best two-worker efficiency in bench_robust.py runs on the development machine."""

TASKS_PER_SLOT = 2
"""Tasks per worker thread where the work allows (a slow worker then holds back less)."""


@dataclass(frozen=True)
class ChunkPlan:
    """How ``rows`` rows over ``bands`` bands are cut: ``bounds`` (start, stop), on the cluster or in process.

    Attributes
    ----------
    rows : int
        Rows to compute (designs x subjects).
    bands : int
        Bands per row.
    slots : int
        Worker threads of the cluster (0: none).
    bounds : tuple of (int, int)
        The chunks' row ranges.
    on_cluster : bool
        Whether the chunks go to the cluster.

    Examples
    --------
    >>> plan = plan_chunks(60 * 1000, 9, 2)
    >>> plan.tasks, plan.reason
    (2, '60,000 rows x 9 bands = 540,000 row-bands in 2 tasks on 2 worker thread(s)')
    """

    rows: int
    bands: int
    slots: int
    bounds: tuple[tuple[int, int], ...]
    on_cluster: bool

    @property
    def tasks(self) -> int:
        return len(self.bounds) if self.on_cluster else 0

    def by_items(self, items: int) -> ChunkPlan:
        """The same plan over ``items`` whole items (designs) of ``rows / items`` rows each."""
        parts = min(items, len(self.bounds)) if items else 1
        return ChunkPlan(self.rows, self.bands, self.slots, _cut(items, parts), self.on_cluster)

    @property
    def reason(self) -> str:
        """Why the plan runs where it does, in words."""
        work = self.rows * self.bands
        if self.on_cluster:
            return (
                f"{self.rows:,} rows x {self.bands} bands = {work:,} row-bands in {self.tasks} tasks "
                f"on {self.slots} worker thread(s)"
            )
        if self.slots == 0:
            return "no cluster: in process"
        return (
            f"{work:,} row-bands is less than {min(self.slots, 2)} task(s) of {MIN_TASK_ROW_BANDS:,} "
            "(the least that amortises the per-task overhead): in process"
        )


def _cut(rows: int, tasks: int) -> tuple[tuple[int, int], ...]:
    """``rows`` in ``tasks`` contiguous parts whose sizes differ by at most one."""
    tasks = max(1, min(tasks, rows))
    return tuple((i * rows // tasks, (i + 1) * rows // tasks) for i in range(tasks)) if rows else ((0, 0),)


def plan_chunks(rows: int, bands: int, slots: int, *, chunk_rows: int | None = None) -> ChunkPlan:
    """Cut ``rows`` rows of ``bands`` bands each for ``slots`` worker threads (0: no cluster).

    Parameters
    ----------
    rows : int
        Designs x subjects.
    bands : int
        Bands per row.
    slots : int
        Worker threads of the cluster; 0 where there is none.
    chunk_rows : int, optional
        A fixed number of rows per chunk instead of the plan (kept on the
        cluster where there is one).

    Returns
    -------
    ChunkPlan
        The chunks and where they run.

    Examples
    --------
    >>> plan_chunks(60 * 1000, 9, 2).bounds     # a robust generation at the defaults, 2 workers
    ((0, 30000), (30000, 60000))
    >>> plan_chunks(600 * 1000, 9, 2).tasks     # more work: 2 tasks per worker
    4
    >>> plan_chunks(60 * 200, 9, 2).on_cluster  # too little work to pay for a task
    False
    """
    if chunk_rows is not None:
        return ChunkPlan(rows, bands, slots, _cut(rows, math.ceil(rows / max(1, int(chunk_rows)))), slots > 0)
    in_process = ChunkPlan(rows, bands, slots, _cut(rows, math.ceil(rows / MAX_TASK_ROWS)), False)
    fits = rows // math.ceil(MIN_TASK_ROW_BANDS / max(1, bands))  # tasks of at least MIN_TASK_ROW_BANDS
    if slots == 0 or fits < min(slots, 2):
        return in_process
    tasks = max(min(TASKS_PER_SLOT * slots, fits), math.ceil(rows / MAX_TASK_ROWS))
    return ChunkPlan(rows, bands, slots, _cut(rows, tasks), True)


def _warm_worker() -> dict[str, Any]:  # pragma: no cover - runs on the workers
    """Load the compiled kernel on this worker; its numba threads."""
    import time

    import numpy as np

    from ..metrics.designs import evaluate_designs
    from ..solvers.kernel import HAVE_NUMBA

    start = time.perf_counter()
    evaluate_designs(np.array([[1e5]]), ["k_6"], (23, 24))
    threads = 0
    if HAVE_NUMBA:
        import numba

        threads = int(numba.get_num_threads())
    return {"numba_threads": threads, "warm_up_s": time.perf_counter() - start}


def _run_task(
    function: Callable[..., Any], shared: Any, args: tuple[Any, ...]
) -> tuple[str, Any]:  # pragma: no cover
    from dask.distributed import get_worker

    return get_worker().address, function(shared, *args)


class DaskRunner:
    """A Dask client with every worker warmed, its chunk plans and what ran where.

    Parameters
    ----------
    client : dask.distributed.Client
    workers : sequence of str, optional
        Only these workers' addresses (default: all of the client's).

    Examples
    --------
    >>> from dask.distributed import Client
    >>> with Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=None) as client:
    ...     runner = DaskRunner(client)
    ...     run_plan(runner, plan_chunks(4, 1, 1, chunk_rows=2), lambda shared, a: shared + a, 10, [(1,), (2,)])
    [11, 12]
    """

    def __init__(self, client: Any, workers: Sequence[str] | None = None) -> None:
        self.client = client
        info = client.scheduler_info()["workers"]
        if workers is not None:
            unknown = sorted(set(workers) - set(info))
            if unknown or not workers:
                raise ValueError(f"workers = {list(workers)!r}: not workers of this client ({sorted(info)})")
            info = {a: w for a, w in info.items() if a in workers}
        self._addresses = sorted(info)
        self._restricted = workers is not None
        self.workers = len(info)
        self.threads_per_worker = sorted({int(w["nthreads"]) for w in info.values()})
        self.slots = sum(int(w["nthreads"]) for w in info.values())
        self.warm = client.run(_warm_worker, workers=self._addresses)
        self.tasks_per_worker: Counter[str] = Counter()
        self.cluster_calls = 0
        self.in_process_calls = 0
        self.last_plan: ChunkPlan | None = None
        self._shared: dict[int, tuple[Any, Any]] = {}

    def plan(self, rows: int, bands: int, chunk_rows: int | None = None) -> ChunkPlan:
        return plan_chunks(rows, bands, self.slots, chunk_rows=chunk_rows)

    def share(self, value: Any) -> Any:
        """``value`` on every worker (scattered once per object; the object is kept alive with its future)."""
        key = id(value)
        if key not in self._shared:
            future = self.client.scatter(
                value, broadcast=True, hash=False, workers=self._addresses if self._restricted else None
            )
            self._shared[key] = (value, future)
        return self._shared[key][1]

    def map(
        self, plan: ChunkPlan, function: Callable[..., Any], shared: Any, args: Sequence[tuple[Any, ...]]
    ) -> list[Any]:
        """``function(shared, *a)`` for each ``a``: tasks on the cluster, or here where ``plan`` says so.

        The tasks go to the workers in turn, as a loose restriction (a task
        whose worker has gone runs on another), so that a call's few tasks
        spread over the workers: left to itself the scheduler now and then
        queued both tasks of a generation on one worker (measured).
        """
        self.last_plan = plan
        if not plan.on_cluster:
            self.in_process_calls += 1
            return [function(shared, *a) for a in args]
        self.cluster_calls += 1
        remote = self.share(shared)
        futures = [
            self.client.submit(
                _run_task,
                function,
                remote,
                a,
                pure=False,
                workers=[self._addresses[i % len(self._addresses)]],
                allow_other_workers=not self._restricted,
            )
            for i, a in enumerate(args)
        ]
        done = self.client.gather(futures)
        self.tasks_per_worker.update(address for address, _ in done)
        return [part for _, part in done]

    def reset_counts(self) -> None:
        """Start counting tasks and calls afresh (for one part of a run, such as one range)."""
        self.tasks_per_worker.clear()
        self.cluster_calls = self.in_process_calls = 0
        self.last_plan = None

    def close(self) -> None:
        """Release the data shared with the workers (before the client or the cluster closes)."""
        futures = [future for _, future in self._shared.values()]
        self._shared.clear()
        for future in futures:
            future.release()

    def summary(self) -> dict[str, Any]:
        """Workers, threads, and where the work ran (JSON-ready)."""
        plan = self.last_plan
        return {
            "workers": self.workers,
            "threads_per_worker": self.threads_per_worker,
            "numba_threads_per_worker": sorted({int(w["numba_threads"]) for w in self.warm.values()}),
            "calls_on_cluster": self.cluster_calls,
            "calls_in_process": self.in_process_calls,
            "tasks_per_worker": dict(sorted(self.tasks_per_worker.items())),
            "last_plan": None
            if plan is None
            else {
                "rows": plan.rows,
                "bands": plan.bands,
                "tasks": plan.tasks,
                "on_cluster": plan.on_cluster,
                "reason": plan.reason,
            },
            "min_task_row_bands": MIN_TASK_ROW_BANDS,
        }


def run_plan(
    runner: DaskRunner | None,
    plan: ChunkPlan,
    function: Callable[..., Any],
    shared: Any,
    args: Sequence[tuple[Any, ...]],
) -> list[Any]:
    """``function(shared, *a)`` for each ``a``: by ``runner`` (:meth:`DaskRunner.map`), or here without one.

    Parameters
    ----------
    runner : DaskRunner or None
        Where the tasks run; ``None``: here, one after the other.
    plan : ChunkPlan
        The chunks (their count and placement).
    function : callable
        ``function(shared, *a)``, a top-level function (sent to the workers).
    shared : object
        What every call shares (sent once per worker).
    args : sequence of tuple
        One tuple per call.

    Returns
    -------
    list
        The results, in the order of ``args``.

    Examples
    --------
    >>> run_plan(None, plan_chunks(4, 1, 0), max, 3, [(1,), (5,)])
    [3, 5]
    """
    if runner is None:
        return [function(shared, *a) for a in args]
    return runner.map(plan, function, shared, args)


def runner_for(client: Any) -> DaskRunner | None:
    """``client`` as a :class:`DaskRunner` (it may be one already, or None for in process).

    Parameters
    ----------
    client : dask.distributed.Client or DaskRunner or None
        The client.

    Returns
    -------
    DaskRunner or None
        The runner.

    Examples
    --------
    >>> runner_for(None) is None
    True
    """
    if client is None or isinstance(client, DaskRunner):
        return client
    return DaskRunner(client)


def local_cluster(workers: int) -> Any:
    """A ``dask.distributed.LocalCluster`` of ``workers`` single-threaded worker processes for this work.

    Each worker runs one thread, numba and BLAS on one thread
    (``NUMBA_NUM_THREADS=1``, ``OMP_NUM_THREADS=1``, set before the worker
    starts), and keeps glibc's adaptive memory trimming (Dask's
    ``MALLOC_TRIM_THRESHOLD_`` unset; see the module's docstring). The workers
    ignore Ctrl-C: the process that started them answers it and closes them
    (while they start, a second or two, Ctrl-C waits).

    Parameters
    ----------
    workers : int
        Worker processes.

    Returns
    -------
    dask.distributed.LocalCluster
        The cluster (close it, or use it as a context manager).
    """
    import dask
    from dask.distributed import LocalCluster

    environ = {
        "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
        "distributed.nanny.pre-spawn-environ.NUMBA_NUM_THREADS": 1,
        "distributed.nanny.pre-spawn-environ.OMP_NUM_THREADS": 1,
    }
    import signal
    import threading

    # the workers start with Ctrl-C ignored (a disposition they inherit and Python keeps): a Ctrl-C at the
    # terminal reaches the whole process group, and only this process should answer it, by closing them
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        with dask.config.set(environ):
            # the scheduler's HTTP server on a free port: with Dask's default (8787) a second cluster on the
            # machine (another run, a notebook) makes it warn, and this command treats warnings as errors
            return LocalCluster(
                n_workers=int(workers), threads_per_worker=1, processes=True, dashboard_address=":0"
            )
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
