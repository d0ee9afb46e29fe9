"""Run the per-dimension jobs of :func:`toolbox.learn` in worker processes, with progress."""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import signal
import warnings
from collections.abc import Callable
from queue import Empty
from typing import Any

from ..exceptions import ToolboxWarning
from ..skill import DimensionSkill
from ..skill.orientation_skill import OrientationSkill
from ._dimension import Job, learn_dimension
from .orientation import OrientationJob, learn_orientation

__all__ = ["run_jobs"]

#: in a worker process: the queue its progress ticks go to (set by :func:`_worker_init`)
_QUEUE: Any = None
#: in a worker process: the BLAS thread limit, kept alive for the worker's lifetime
_LIMITS: Any = None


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


def _learn(
    job: Job | OrientationJob, tick: Callable[[], None] | None
) -> DimensionSkill | OrientationSkill:
    """One job: a dimension, or the orientation group (qw..qz)."""
    if isinstance(job, OrientationJob):
        return learn_orientation(job, tick)
    return learn_dimension(job, tick)


def _worker_learn(
    job: Job | OrientationJob,
) -> tuple[DimensionSkill | OrientationSkill, list[tuple[str, type[Warning]]]]:
    """Learn in a worker; its toolbox warnings go back to the caller, who re-issues them."""
    queue = _QUEUE
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ToolboxWarning)
        dim = _learn(job, None if queue is None else (lambda: queue.put(1)))
    kept: list[tuple[str, type[Warning]]] = [
        (str(w.message), w.category) for w in caught if issubclass(w.category, ToolboxWarning)
    ]
    return dim, kept


def run_jobs(
    jobs: list[Job | OrientationJob], workers: int, progress: Callable[[int, int], None] | None
) -> list[DimensionSkill | OrientationSkill]:
    """Learn every job, in ``workers`` processes (fork where available) or here if 1.

    Args:
        jobs: one per dimension (and one for the orientation group, if any).
        workers: number of worker processes; 1 (or a single job) runs in this process.
        progress: ``progress(done, total)`` over the BO evaluations of all jobs, or None.

    Returns:
        The learned dimensions, in the order of ``jobs``.
    """
    total = sum(j.budget for j in jobs)
    done = [0]

    def tick() -> None:
        done[0] += 1
        if progress is not None:
            progress(min(done[0], total), total)

    if workers <= 1 or len(jobs) == 1:
        return [_learn(job, tick if progress is not None else None) for job in jobs]
    ctx = multiprocessing.get_context(
        "fork" if "fork" in multiprocessing.get_all_start_methods() else None
    )
    queue = ctx.Queue() if progress is not None else None
    results: dict[int, DimensionSkill | OrientationSkill] = {}
    pool = cf.ProcessPoolExecutor(
        max_workers=workers, mp_context=ctx, initializer=_worker_init, initargs=(queue,)
    )
    try:
        futures = {pool.submit(_worker_learn, job): i for i, job in enumerate(jobs)}
        pending = set(futures)
        while pending:
            finished, pending = cf.wait(pending, timeout=0.2)
            while queue is not None and not queue.empty():
                try:
                    queue.get_nowait()
                except Empty:  # a race with empty()
                    break
                tick()
            for fut in finished:
                results[futures[fut]], caught = fut.result()
                for message, category in caught:
                    warnings.warn(message, category, stacklevel=3)
    except BaseException:  # Ctrl-C or a failed job: stop the workers now, not after their jobs
        processes = list((getattr(pool, "_processes", None) or {}).values())  # no public handle
        for process in processes:
            process.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    if progress is not None:
        progress(total, total)
    return [results[i] for i in range(len(jobs))]
