"""The parsimonious choice: the smallest nfs whose epsilon is within a tolerance of the best.

The paper's epsilon keeps improving, ever more slowly, with more basis functions, so its optimum
sits at the upper bound of nfs. ``objective="parsimonious"`` instead returns the smallest model
that is almost as good: the least nfs at which some alpha_z reaches

    epsilon <= (1 + tolerance) * epsilon_best,

where ``epsilon_best`` is the least epsilon of the whole search (after its polish). The smallest
such nfs is found by bisection between the lower bound and the smallest qualifying nfs already
seen: at each probed nfs, alpha_z is searched by a bounded Brent line search on log alpha_z
(within a factor e either side of the alpha_z of the smallest model accepted so far; cheap numeric
evaluations), and the chosen model then gets the gradient polish. Bisection assumes that the best
epsilon at a given nfs does not increase with nfs (true of least-squares fits up to local effects);
where that fails the answer is still within the tolerance, since every accepted probe was
evaluated, only possibly not the very smallest.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import scipy.optimize

from .objective import Recorder
from .result import PolishReport
from .space import SearchSpace

__all__ = ["LINE_SEARCH", "ParsimoniousChoice", "smallest_within_tolerance"]

LINE_SEARCH = "bounded Brent search on log alpha_z (numeric epsilon)"


class ParsimoniousChoice(NamedTuple):
    """The smallest qualifying model.

    Attributes:
        alpha_z: [1/s].
        nfs: the smallest qualifying number of basis functions found.
        epsilon: its epsilon, ``<= (1 + tolerance) * best epsilon``.
        polish: the record of the line search at that nfs (``done=False`` if none).
    """

    alpha_z: float
    nfs: int
    epsilon: float
    polish: PolishReport


def smallest_within_tolerance(
    recorder: Recorder,
    space: SearchSpace,
    *,
    best_epsilon: float,
    tolerance: float,
    polish: bool,
) -> ParsimoniousChoice:
    """Bisect nfs for the smallest model within ``tolerance`` of ``best_epsilon``.

    Args:
        recorder: evaluates the objective and keeps the history (probes are labelled
            ``"parsimony"``).
        space: the search space.
        best_epsilon: the least epsilon found by the search.
        tolerance: the accepted relative excess, ``>= 0``.
        polish: whether to search alpha_z at each probe (else the nearest nfs's alpha_z is used).

    Returns:
        The :class:`ParsimoniousChoice`.
    """
    threshold = (1.0 + tolerance) * best_epsilon
    choice = _smallest_seen(recorder, threshold)
    lo = space.nfs_bounds[0] - 1  # an nfs known not to qualify (a sentinel below the bounds)
    while choice.nfs - lo > 1:
        mid = (lo + choice.nfs) // 2
        probe = _probe(recorder, space, mid, choice.alpha_z, polish=polish)
        if probe.epsilon <= threshold:
            choice = probe
        else:
            lo = mid
    return choice


def _smallest_seen(recorder: Recorder, threshold: float) -> ParsimoniousChoice:
    h = recorder.history()
    ok = np.flatnonzero(h.epsilon <= threshold)
    i = int(ok[np.lexsort((h.epsilon[ok], h.nfs[ok]))[0]])
    alpha, nfs, eps = float(h.alpha_z[i]), int(h.nfs[i]), float(h.epsilon[i])
    return ParsimoniousChoice(alpha, nfs, eps, _no_polish(alpha, nfs, eps))


def _probe(
    recorder: Recorder, space: SearchSpace, nfs: int, alpha: float, *, polish: bool
) -> ParsimoniousChoice:
    eps = recorder(alpha, nfs, "parsimony")
    if not (polish and math.isfinite(eps)):
        return ParsimoniousChoice(alpha, nfs, eps, _no_polish(alpha, nfs, eps))
    lo, hi = space.log_alpha_bounds
    u0 = math.log(alpha)
    calls = 0
    best = [alpha, eps]

    def fun(u: float) -> float:
        nonlocal calls
        calls += 1
        trial = float(np.clip(math.exp(u), *space.alpha_bounds))
        value = recorder(trial, nfs, "parsimony")
        if value < best[1]:
            best[0], best[1] = trial, value
        return value if math.isfinite(value) else 1e300

    scipy.optimize.minimize_scalar(
        fun,
        bounds=(max(lo, u0 - 1.0), min(hi, u0 + 1.0)),
        method="bounded",
        options={"xatol": 0.01, "maxiter": 20},
    )
    report = PolishReport(True, LINE_SEARCH, int(nfs), alpha, best[0], eps, best[1], calls)
    return ParsimoniousChoice(best[0], nfs, best[1], report)


def _no_polish(alpha: float, nfs: int, eps: float) -> PolishReport:
    return PolishReport(False, "not run", int(nfs), alpha, alpha, eps, eps, 0)
