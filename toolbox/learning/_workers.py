"""Run the per-dimension jobs of :func:`toolbox.learn` in worker processes, with progress.

The worker processes are started once, on the first :func:`toolbox.learn` that needs them, and
reused by every later call in the same process: a new pool per call made each worker import
torch and BoTorch again, a few seconds that hid the search itself. They stop when the process
exits (:mod:`atexit`), when a call asks for another number of them, after a failed call or
Ctrl-C, or when :func:`toolbox.learning.learn.shutdown_workers` (:func:`stop_pool`) is called.
"""

from __future__ import annotations

import atexit
import concurrent.futures as cf
import importlib
import itertools
import multiprocessing
import os
import signal
import threading
import warnings
from collections.abc import Callable
from queue import Empty
from typing import Any

from ..exceptions import ToolboxWarning
from ..skill import DimensionSkill
from ..skill.orientation_skill import OrientationSkill
from ._dimension import Job, learn_dimension
from .orientation import OrientationJob, learn_orientation

__all__ = ["pool_pids", "run_jobs", "stop_pool"]

#: in a worker process: the queue its progress ticks go to (set by :func:`_worker_init`)
_QUEUE: Any = None
#: in a worker process: the BLAS thread limit, kept alive for the worker's lifetime
_LIMITS: Any = None

#: numbers the calls of :func:`run_jobs`, so that a progress tick is counted by its own call
_CALLS = itertools.count(1)
_LOCK = threading.Lock()


class _Workers:
    """The persistent pool: its executor, the queue of progress ticks, its size and owner."""

    def __init__(self, size: int) -> None:
        ctx = multiprocessing.get_context(
            "fork" if "fork" in multiprocessing.get_all_start_methods() else None
        )
        self.size = size
        self.pid = os.getpid()  # a forked child must not reuse its parent's pool
        self.queue = ctx.Queue()
        self.executor = cf.ProcessPoolExecutor(
            max_workers=size, mp_context=ctx, initializer=_worker_init, initargs=(self.queue,)
        )

    def usable(self, size: int) -> bool:
        broken = bool(getattr(self.executor, "_broken", False))  # no public flag
        return self.size == size and self.pid == os.getpid() and not broken

    def stop(self, *, now: bool) -> None:
        """Stop the workers: at once (``now``: a failed call or Ctrl-C) or after their jobs."""
        if now:
            processes = list((getattr(self.executor, "_processes", None) or {}).values())
            for process in processes:  # no public handle on the processes
                process.terminate()
        self.executor.shutdown(wait=not now, cancel_futures=True)


_POOL: _Workers | None = None


def _workers(size: int) -> _Workers:
    """The pool of ``size`` processes, started on first use (or when the size changes)."""
    global _POOL
    with _LOCK:
        if _POOL is None or not _POOL.usable(size):
            if _POOL is not None and _POOL.pid == os.getpid():
                _POOL.stop(now=False)
            _POOL = _Workers(size)
        return _POOL


def stop_pool() -> bool:
    """Stop the worker processes of :func:`toolbox.learn`, after the jobs they are running.

    Returns:
        Whether there were worker processes (of this process) to stop.
    """
    global _POOL
    with _LOCK:
        running = _POOL is not None and _POOL.pid == os.getpid()
        if running:
            assert _POOL is not None
            _POOL.stop(now=False)
        _POOL = None
    return running


def pool_pids() -> tuple[int, ...]:
    """The process ids of the running worker processes (empty when none run)."""
    with _LOCK:
        pool = _POOL
        if pool is None or pool.pid != os.getpid():
            return ()
        processes = getattr(pool.executor, "_processes", None) or {}  # no public handle
        return tuple(sorted(p.pid for p in processes.values() if p.pid is not None))


# stop the workers while the interpreter is whole: an executor left to be collected at teardown
# found multiprocessing already gone and printed a traceback (seen at the end of a docs build)
atexit.register(stop_pool)


def _worker_init(queue: Any = None) -> None:
    """One thread per worker process for torch and BLAS: the dimensions already use the cores.

    OpenBLAS threads spin while they wait, so two workers with two BLAS threads each on two
    cores slow each other down several times over.
    """
    import torch
    from threadpoolctl import threadpool_limits  # a dependency of botorch

    global _QUEUE, _LIMITS
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's: it stops the workers
    _QUEUE = queue
    torch.set_num_threads(1)
    _LIMITS = threadpool_limits(limits=1)
    for module in ("analysis", "dmp", "tuning"):  # the learning stack, imported once here
        importlib.import_module(f"toolbox.{module}")


def _learn(
    job: Job | OrientationJob, tick: Callable[[], None] | None
) -> DimensionSkill | OrientationSkill:
    """One job: a dimension, or the orientation group (qw..qz)."""
    if isinstance(job, OrientationJob):
        return learn_orientation(job, tick)
    return learn_dimension(job, tick)


def _worker_learn(
    job: Job | OrientationJob, call: int, report: bool
) -> tuple[DimensionSkill | OrientationSkill, list[tuple[str, type[Warning]]]]:
    """Learn in a worker; its toolbox warnings go back to the caller, who re-issues them.

    With ``report``, each evaluation puts the number of its :func:`run_jobs` call on the queue.
    """
    queue = _QUEUE
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ToolboxWarning)
        tick = None if queue is None or not report else (lambda: queue.put(call))
        dim = _learn(job, tick)
    kept: list[tuple[str, type[Warning]]] = [
        (str(w.message), w.category) for w in caught if issubclass(w.category, ToolboxWarning)
    ]
    return dim, kept


def run_jobs(
    jobs: list[Job | OrientationJob], workers: int, progress: Callable[[int, int], None] | None
) -> list[DimensionSkill | OrientationSkill]:
    """Learn every job, in ``workers`` processes (fork where available) or here if 1.

    The processes are kept for the next call (see the module's note).

    Args:
        jobs: one per dimension (and one for the orientation group, if any).
        workers: number of worker processes; 1 (or a single job) runs in this process.
        progress: ``progress(done, total)`` over the BO evaluations of all jobs, or None.

    Returns:
        The learned dimensions, in the order of ``jobs``.
    """
    global _POOL
    total = sum(j.budget for j in jobs)
    done = [0]

    def tick() -> None:
        done[0] += 1
        if progress is not None:
            progress(min(done[0], total), total)

    if workers <= 1 or len(jobs) == 1:
        return [_learn(job, tick if progress is not None else None) for job in jobs]
    pool = _workers(workers)
    call = next(_CALLS)
    results: dict[int, DimensionSkill | OrientationSkill] = {}

    def drain() -> None:
        while True:
            try:
                tag = pool.queue.get_nowait()
            except Empty:
                return
            if tag == call:  # a late tick of an earlier, failed call is dropped
                tick()

    try:
        futures = {
            pool.executor.submit(_worker_learn, job, call, progress is not None): i
            for i, job in enumerate(jobs)
        }
        pending = set(futures)
        while pending:
            finished, pending = cf.wait(pending, timeout=0.2)
            if progress is not None:
                drain()
            for fut in finished:
                results[futures[fut]], caught = fut.result()
                for message, category in caught:
                    warnings.warn(message, category, stacklevel=3)
    except BaseException:  # Ctrl-C or a failed job: stop the workers now, not after their jobs
        with _LOCK:
            pool.stop(now=True)
            if _POOL is pool:
                _POOL = None
        raise
    if progress is not None:
        drain()
        progress(total, total)
    return [results[i] for i in range(len(jobs))]
