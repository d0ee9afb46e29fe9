"""``learn``: Algorithm 1 of the paper on every dimension of a demonstration.

Per dimension (the paper: "the algorithm will be performed in each dimension"):

1. pattern analysis (Alg. 1 lines 1-12, :func:`toolbox.analysis.analyze_pattern`), unless forced;
2. Bayesian optimisation of (alpha_z, nfs) on epsilon (line 13, :func:`toolbox.tuning.optimize`);
3. virtual generalisation and recognition (lines 15-28,
   :func:`toolbox.learning.verification.virtual_generalization`).

Dimensions are independent, so with several of them they run in parallel worker processes (torch
limited to one thread per worker); all share the preprocessed demonstration's time base.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from queue import Empty
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..demonstration import Demonstration
from ..exceptions import InvalidParameterError, NamesMismatchError, PatternAmbiguityWarning
from ..skill import DimensionSkill, Skill
from ..skill.model import dimension_from_dmp
from .preprocessing import Preprocessing
from .preprocessing import preprocess as preprocess_demo
from .verification import DEFAULT_THRESHOLD, virtual_generalization

__all__ = ["ProgressCallback", "learn"]

#: ``progress(done, total)``: evaluations made so far over all dimensions, and their total.
ProgressCallback = Callable[[int, int], None]

PATTERNS = ("discrete", "rhythmic")
OBJECTIVES = ("paper", "parsimonious")


@dataclass(frozen=True)
class _Job:
    """Everything one worker needs to learn one dimension (picklable)."""

    name: str
    t: NDArray[np.float64]
    y: NDArray[np.float64]
    forced: str | None
    budget: int
    seed: int
    k: tuple[float, float, float]
    objective: str
    threshold: float


def _objective(
    pattern: str, t: NDArray[np.float64], y: NDArray[np.float64], k: Any, *, forced: bool
) -> tuple[str, Any]:
    """The pattern to fit and its DMP fit objective.

    A rhythmic model needs a period. When none can be estimated: if the pattern was forced (the
    paper's wrong-pattern study) the whole demonstration is taken as one period; if the analysis
    chose "rhythmic" but the period estimate disagrees, the dimension falls back to "discrete"
    with a :class:`~toolbox.exceptions.PatternAmbiguityWarning`.
    """
    from ..dmp import FitObjective
    from ..dmp.period import NoPeriodError

    try:
        return pattern, FitObjective(pattern, t, y, k=k)
    except NoPeriodError:
        if pattern != "rhythmic":  # pragma: no cover - a discrete objective needs no period
            raise
        if forced:
            return pattern, FitObjective(pattern, t, y, k=k, period=float(t[-1] - t[0]))
        warnings.warn(
            "the pattern analysis found a rhythmic motion but no period could be estimated; "
            "learning it as discrete",
            PatternAmbiguityWarning,
            stacklevel=3,
        )
        return "discrete", FitObjective("discrete", t, y, k=k)


def _learn_one(job: _Job, progress: Callable[[], None] | None = None) -> DimensionSkill:
    """Alg. 1 on one dimension."""
    from ..analysis import analyze_pattern
    from ..tuning import optimize

    analysis = analyze_pattern(job.t, job.y)
    pattern, obj = _objective(
        job.forced or str(analysis.pattern), job.t, job.y, job.k, forced=job.forced is not None
    )
    res = optimize(
        obj,
        budget=job.budget,
        seed=job.seed,
        k=job.k,
        objective=job.objective,
        progress=None if progress is None else (lambda *_: progress()),
    )
    dmp = res.dmp
    ver = virtual_generalization(
        pattern,
        dmp,
        job.t,
        job.y,
        threshold=job.threshold,
        demo_pattern=str(analysis.pattern),
        forced=job.forced is not None,
    )
    h = res.history
    history = np.column_stack([h.alpha_z, h.nfs, h.epsilon]) if len(h) else np.zeros((0, 3))
    return dimension_from_dmp(
        job.name,
        dmp,
        cost=float(res.epsilon),
        verification=ver,
        history=history,
        polished=bool(res.polished),
    )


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
    _QUEUE = queue
    torch.set_num_threads(1)
    _LIMITS = threadpool_limits(limits=1)


def _worker_learn(job: _Job) -> DimensionSkill:
    queue = _QUEUE
    return _learn_one(job, None if queue is None else (lambda: queue.put(1)))


def _check_args(
    demo: Demonstration, budget: int, seed: int, k: Sequence[float], patterns: Any, objective: str
) -> tuple[tuple[float, float, float], dict[str, str]]:
    if not isinstance(demo, Demonstration):
        raise InvalidParameterError(f"learn() takes a Demonstration, got {type(demo).__name__}")
    if isinstance(budget, bool) or not isinstance(budget, int | np.integer) or budget < 2:
        raise InvalidParameterError(f"budget must be an integer >= 2, got {budget!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InvalidParameterError(f"seed must be a non-negative integer, got {seed!r}")
    try:
        kk = tuple(float(v) for v in k)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"k must be three non-negative numbers, got {k!r}") from None
    if len(kk) != 3 or not all(np.isfinite(v) and v >= 0 for v in kk) or not any(kk):
        raise InvalidParameterError(f"k must be three non-negative numbers, not all 0, got {k!r}")
    if objective not in OBJECTIVES:
        raise InvalidParameterError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
    forced: dict[str, str] = {}
    if patterns is not None:
        if not isinstance(patterns, Mapping):
            raise InvalidParameterError("patterns must map dimension names to a pattern")
        for name, pat in patterns.items():
            if name not in demo.names:
                raise NamesMismatchError(
                    f"patterns names unknown dimension {name!r}; valid names: {list(demo.names)}"
                )
            if pat not in PATTERNS:
                raise InvalidParameterError(
                    f"pattern of {name!r} must be one of {PATTERNS}, got {pat!r}"
                )
            forced[str(name)] = str(pat)
    return (kk[0], kk[1], kk[2]), forced


def learn(
    demo: Demonstration,
    *,
    budget: int = 40,
    seed: int = 0,
    k: Sequence[float] = (1.0, 1.0, 1.0),
    patterns: Mapping[str, str] | None = None,
    preprocess: bool | Preprocessing = True,
    objective: str = "paper",
    threshold: float = DEFAULT_THRESHOLD,
    n_jobs: int | None = None,
    progress: ProgressCallback | None = None,
) -> Skill:
    r"""Learn a skill from one demonstration (paper Alg. 1 on every dimension).

    Args:
        demo: the recording, shape (T, D).
        budget: objective evaluations of the Bayesian search per dimension.
        seed: seed of the search (the same for every dimension); same seed, same skill.
        k: weights (k1, k2, k3) of position, velocity and acceleration errors in epsilon (Eq. 9).
        patterns: force the pattern of some dimensions (name -> ``"discrete"`` | ``"rhythmic"``)
            instead of analysing it; for the paper's wrong-pattern study (Sec. IV-A).
        preprocess: ``True`` for the paper's preprocessing (:class:`Preprocessing`: zero-phase
            2nd-order Butterworth at 5 Hz, then spline to 1 kHz), ``False`` to learn on the samples
            as given, or a :class:`Preprocessing` of your own. Recorded in the skill.
        objective: ``"paper"`` (least epsilon) or ``"parsimonious"`` (see
            :func:`toolbox.tuning.optimize`).
        threshold: :math:`\text{threshold}_4` of the Eq. 13 test.
        n_jobs: worker processes over dimensions; ``None`` is one per dimension up to the number of
            CPUs, 1 runs in this process.
        progress: called as ``progress(done, total)`` with evaluations made over all dimensions.

    Returns:
        The :class:`~toolbox.skill.Skill`.

    Raises:
        InvalidParameterError: a bad budget, seed, k, pattern, objective or n_jobs.
        NamesMismatchError: ``patterns`` names an unknown dimension.
        DemonstrationError: the (preprocessed) demonstration cannot be learned (too short...).
    """
    kk, forced = _check_args(demo, budget, seed, k, patterns, objective)
    if n_jobs is not None and (
        isinstance(n_jobs, bool) or not isinstance(n_jobs, int) or n_jobs < 1
    ):
        raise InvalidParameterError(f"n_jobs must be a positive integer or None, got {n_jobs!r}")
    if isinstance(preprocess, Preprocessing):
        settings = preprocess
    else:
        settings = Preprocessing() if preprocess else Preprocessing.off()
    data, used = preprocess_demo(demo, settings)
    jobs = [
        _Job(
            name,
            data.t,
            data.Y[:, i].copy(),
            forced.get(name),
            int(budget),
            int(seed),
            kk,
            objective,
            float(threshold),
        )
        for i, name in enumerate(data.names)
    ]
    workers = min(len(jobs), os.cpu_count() or 1) if n_jobs is None else min(n_jobs, len(jobs))
    dims = _run(jobs, workers, progress)
    return Skill(
        dimensions=tuple(dims),
        t=data.t,
        preprocessing=used.to_dict(),
        settings={
            "budget": int(budget),
            "seed": int(seed),
            "k": list(kk),
            "objective": objective,
            "threshold": float(threshold),
            "patterns": dict(forced),
        },
    )


def _run(jobs: list[_Job], workers: int, progress: ProgressCallback | None) -> list[DimensionSkill]:
    total = sum(j.budget for j in jobs)
    done = [0]

    def tick() -> None:
        done[0] += 1
        if progress is not None:
            progress(min(done[0], total), total)

    if workers <= 1 or len(jobs) == 1:
        return [_learn_one(job, tick if progress is not None else None) for job in jobs]
    ctx = multiprocessing.get_context(
        "fork" if "fork" in multiprocessing.get_all_start_methods() else None
    )
    queue = ctx.Queue() if progress is not None else None
    results: dict[int, DimensionSkill] = {}
    with cf.ProcessPoolExecutor(
        max_workers=workers, mp_context=ctx, initializer=_worker_init, initargs=(queue,)
    ) as pool:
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
                results[futures[fut]] = fut.result()
    if progress is not None:
        progress(total, total)
    return [results[i] for i in range(len(jobs))]
