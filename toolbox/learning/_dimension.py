"""Algorithm 1 on one dimension: pattern analysis, BO of (alpha_z, nfs), virtual generalisation."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..exceptions import PatternAmbiguityWarning
from ..skill import DimensionSkill
from .analysis_warnings import named_analysis
from .goal_reach import goal_reaching_bounds
from .verification import virtual_generalization

if TYPE_CHECKING:
    from ..dmp import FitObjective

__all__ = ["Job", "learn_dimension"]


@dataclass(frozen=True)
class Job:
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
    raw_t: NDArray[np.float64] | None = None
    raw_y: NDArray[np.float64] | None = None
    alpha_bounds: tuple[float, float] = (0.01, 50.0)
    nfs_bounds: tuple[int, int] = (2, 200)


def _objective(
    pattern: str,
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    k: tuple[float, float, float],
    *,
    forced: bool,
) -> tuple[str, FitObjective]:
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


def learn_dimension(job: Job, progress: Callable[[], None] | None = None) -> DimensionSkill:
    """Alg. 1 on one dimension.

    A discrete dimension that ends where it started is searched with alpha_z of at least
    :data:`~toolbox.learning.goal_reach.ALPHA_Z_FLOOR` (see :mod:`toolbox.learning.goal_reach`).
    """
    from ..analysis import analyze_pattern
    from ..tuning import optimize

    # the analysis is made for recordings as users give them (noise included): the raw samples
    raw = (job.t, job.y) if job.raw_t is None or job.raw_y is None else (job.raw_t, job.raw_y)
    analysis = named_analysis(analyze_pattern, job.name, job.forced, *raw)
    pattern, obj = _objective(
        job.forced or str(analysis.pattern), job.t, job.y, job.k, forced=job.forced is not None
    )
    alpha_bounds = job.alpha_bounds
    if pattern == "discrete":  # a motion back to its start needs a spring that reaches new goals
        alpha_bounds = goal_reaching_bounds(alpha_bounds, obj.fitted, job.name, stacklevel=3)
    res = optimize(
        obj,
        budget=job.budget,
        seed=job.seed,
        objective=job.objective,
        alpha_bounds=alpha_bounds,
        nfs_bounds=job.nfs_bounds,
        progress=None if progress is None else (lambda _done, _total: progress()),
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
        recording=None if job.raw_t is None or job.raw_y is None else (job.raw_t, job.raw_y),
    )
    h = res.history
    history = np.column_stack([h.alpha_z, h.nfs, h.epsilon]) if len(h) else np.zeros((0, 3))
    return DimensionSkill(
        job.name,
        dmp,
        cost=float(res.epsilon),
        verification=ver,
        history=history,
        polished=bool(res.polished),
    )
