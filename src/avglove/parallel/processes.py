"""Independent calls on several cores: fresh worker processes, one thread each, results in order.

:func:`in_processes` is what :func:`~avglove.optimize.runs.run_many` (NSGA-II runs) and
:func:`avglove.reproduce.reproduce` (the report's independent sections) share. The workers are
started fresh (``spawn``: nothing of the caller's state but the arguments travels), each with one
numba thread and one BLAS thread (:data:`CHILD_THREADS`), since a worker runs on each core; the
kernel's numbers do not depend on its thread count, so a call gives what it gives in this process.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

__all__ = ["in_processes", "process_pool", "CHILD_THREADS"]

CHILD_THREADS = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
"""The environment the worker processes start with, unless already set: one BLAS thread each (a worker
per core; OpenBLAS's own threads would spin against the other workers')."""


def _one_thread() -> None:  # pragma: no cover - runs in the worker processes
    """A worker's start: one numba thread, and Ctrl-C left to the main process (a Ctrl-C at the terminal
    reaches the whole process group; the main process answers it and ends the workers)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from ..solvers.kernel import HAVE_NUMBA

    if HAVE_NUMBA:
        import numba

        numba.set_num_threads(1)


@contextmanager
def _one_blas_thread_in_children() -> Iterator[None]:
    """Set :data:`CHILD_THREADS` (where unset) for the processes started inside; restore afterwards."""
    added = [name for name in CHILD_THREADS if name not in os.environ]
    os.environ.update({name: CHILD_THREADS[name] for name in added})
    try:
        yield
    finally:
        for name in added:
            os.environ.pop(name, None)


@contextmanager
def process_pool(processes: int) -> Iterator[Any]:
    """A ``concurrent.futures`` pool of ``processes`` fresh workers (``spawn``), one thread each.

    The kernel is compiled (or loaded from numba's cache) here first, so that a cold start compiles it
    once rather than once in every worker at the same time.

    Parameters
    ----------
    processes : int
        Worker processes.

    Yields
    ------
    concurrent.futures.ProcessPoolExecutor
        Submit to it inside the block (the workers start with :data:`CHILD_THREADS` there). On an
        exception or a Ctrl-C inside the block, the calls not started are cancelled and the workers
        ended (they leave Ctrl-C to this process).

    Examples
    --------
    >>> import math
    >>> with process_pool(1) as pool:
    ...     pool.submit(math.hypot, 3.0, 4.0).result()
    5.0
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from ..solvers.kernel import compile_kernel

    compile_kernel()  # here, once: the workers load it from numba's cache instead of each compiling it
    pool = ProcessPoolExecutor(
        max_workers=processes, mp_context=multiprocessing.get_context("spawn"), initializer=_one_thread
    )
    try:
        with _one_blas_thread_in_children():  # the workers start at the first submissions
            yield pool
    except BaseException:  # an error or a Ctrl-C: nothing more is started, and what runs is ended
        # the workers ignore Ctrl-C: end them (ProcessPoolExecutor has no public way before Python 3.14)
        workers = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for worker in workers:
            worker.terminate()
        raise
    pool.shutdown()


def in_processes(
    function: Callable[..., Any], calls: Sequence[tuple[Any, ...]], processes: int | None = None
) -> list[Any]:
    """``[function(*arguments) for arguments in calls]``, on ``processes`` worker processes.

    Parameters
    ----------
    function : callable
        A module-level function (the workers import it by name); its arguments and result are pickled.
    calls : sequence of tuple
        The arguments of each call.
    processes : int, optional
        Worker processes (default: the cores, at most one per call); 1, or a single call, runs here.

    Returns
    -------
    list
        The results, in the order of ``calls``. The first call that raises stops the others and its
        exception is raised here (as is a Ctrl-C).

    Examples
    --------
    >>> import math
    >>> in_processes(math.hypot, [(3.0, 4.0), (5.0, 12.0)], processes=1)
    [5.0, 13.0]
    """
    count = min(len(calls), os.cpu_count() or 1) if processes is None else int(processes)
    if count <= 1 or len(calls) <= 1:
        return [function(*arguments) for arguments in calls]
    with process_pool(count) as pool:
        futures = [pool.submit(function, *arguments) for arguments in calls]
        return [future.result() for future in futures]
