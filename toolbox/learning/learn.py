"""``learn``: Algorithm 1 of the paper on every dimension of a demonstration.

Per dimension (the paper: "the algorithm will be performed in each dimension"):

1. pattern analysis (Alg. 1 lines 1-12, :func:`toolbox.analysis.analyze_pattern`), unless forced,
   on the recording as given (the analysis is made for raw, noisy samples);
2. Bayesian optimisation of (alpha_z, nfs) on epsilon (line 13, :func:`toolbox.tuning.optimize`),
   on the preprocessed demonstration;
3. virtual generalisation and recognition (lines 15-28,
   :func:`toolbox.learning.verification.virtual_generalization`), on the preprocessed
   demonstration, its re-analysis seeing the generalisations as recordings.

Dimensions are independent, so with several of them they run in parallel worker processes (torch
limited to one thread per worker); all share the preprocessed demonstration's time base.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from ..demonstration import Demonstration
from ..exceptions import InvalidParameterError, NamesMismatchError
from ..skill import Skill
from .dimension import Job
from .preprocessing import Preprocessing
from .preprocessing import preprocess as preprocess_demo
from .verification import DEFAULT_THRESHOLD
from .workers import run_jobs

__all__ = ["ProgressCallback", "learn"]

#: ``progress(done, total)``: evaluations made so far over all dimensions, and their total.
ProgressCallback = Callable[[int, int], None]

PATTERNS = ("discrete", "rhythmic")
OBJECTIVES = ("paper", "parsimonious")
#: the smallest budget: the space-filling initial design of :func:`toolbox.tuning.optimize`
MIN_BUDGET = 5


def _check_args(
    demo: Demonstration, budget: int, seed: int, k: Sequence[float], patterns: Any, objective: str
) -> tuple[tuple[float, float, float], dict[str, str]]:
    if not isinstance(demo, Demonstration):
        raise InvalidParameterError(f"learn() takes a Demonstration, got {type(demo).__name__}")
    if isinstance(budget, bool) or not isinstance(budget, int | np.integer) or budget < MIN_BUDGET:
        raise InvalidParameterError(
            f"budget must be an integer >= {MIN_BUDGET} (the search's initial design alone takes "
            f"{MIN_BUDGET} evaluations), got {budget!r}"
        )
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or not 0 <= seed < 2**32:
        raise InvalidParameterError(f"seed must be an integer in [0, 2**32 - 1], got {seed!r:.40}")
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
        budget: objective evaluations of the Bayesian search per dimension (at least 5).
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
        InvalidParameterError: a bad budget, seed, k, pattern, objective, threshold or n_jobs.
        NamesMismatchError: ``patterns`` names an unknown dimension.
        DemonstrationError: the (preprocessed) demonstration cannot be learned (too short...).
    """
    kk, forced = _check_args(demo, budget, seed, k, patterns, objective)
    if isinstance(threshold, bool) or not isinstance(threshold, int | float):
        raise InvalidParameterError(f"threshold must be a number in (0, 1), got {threshold!r}")
    if not 0.0 < threshold < 1.0:
        raise InvalidParameterError(f"threshold must lie in (0, 1), got {threshold!r}")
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
        Job(
            name,
            data.t,
            data.Y[:, i].copy(),
            forced.get(name),
            int(budget),
            int(seed),
            kk,
            objective,
            float(threshold),
            demo.t,
            demo.Y[:, i].copy(),
        )
        for i, name in enumerate(data.names)
    ]
    workers = min(len(jobs), os.cpu_count() or 1) if n_jobs is None else min(n_jobs, len(jobs))
    dims = run_jobs(jobs, workers, progress)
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
