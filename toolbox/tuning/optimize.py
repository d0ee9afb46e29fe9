"""``optimize``: the search of (alpha_z, nfs) for one dimension (Algorithm 1, line 13)."""

from __future__ import annotations

import time
from typing import TypedDict, Unpack

import numpy as np
from numpy.typing import ArrayLike

from ..progress import Progress, check_progress
from ..validation import (
    MIN_BUDGET,
    OBJECTIVES,
    check_count,
    check_number,
    check_objective,
    check_pattern,
    check_seed,
)
from .bayes import bayes_search, single_thread
from .exceptions import InvalidBudgetError, ObjectiveError
from .objective import Recorder, TuningObjective
from .parsimony import smallest_within_tolerance
from .polish import polish_alpha, scan_and_polish
from .result import OptimizationResult, PolishReport, Timings
from .space import SearchSpace

__all__ = ["OBJECTIVES", "SearchOptions", "optimize", "optimize_fit"]


class SearchOptions(TypedDict, total=False):
    """The search's keyword arguments, as :func:`optimize_fit` forwards them to :func:`optimize`."""

    budget: int
    seed: int
    alpha_bounds: tuple[float, float]
    nfs_bounds: tuple[int, int]
    objective: str
    tolerance: float
    n_initial: int | None
    polish: bool
    progress: Progress | None


def optimize_fit(
    pattern: str,
    t: ArrayLike,
    y: ArrayLike,
    *,
    k: tuple[float, float, float] = (1.0, 1.0, 1.0),
    period: float | None = None,
    regression: str = "lwr",
    **search: Unpack[SearchOptions],
) -> OptimizationResult:
    """:func:`optimize` on the DMP fit of one demonstrated dimension (a :class:`FitObjective`).

    Args:
        pattern: ``"discrete"`` or ``"rhythmic"``.
        t: time stamps, shape (T,) [s].
        y: one dimension of the demonstration, shape (T,).
        k: (k1, k2, k3) of Eq. 9.
        period: the rhythmic period [s]; ``None`` estimates it.
        regression: weight learning of the DMP, ``"lwr"`` (the paper's) or ``"ridge"``.
        search: the keyword arguments of :func:`optimize` (budget, seed, bounds, ...).

    Returns:
        As :func:`optimize`; ``result.dmp`` is the fitted model.

    Raises:
        InvalidParameterError: an unknown pattern, and as :func:`optimize`.
        DemonstrationError: ``t`` and ``y`` are not a usable signal.
    """
    from ..dmp import FitObjective  # the DMP layer, imported only when needed

    target = FitObjective(check_pattern(pattern), t, y, k=k, period=period, regression=regression)
    return optimize(target, **search)


def optimize(
    target: TuningObjective,
    /,
    *,
    budget: int = 40,
    seed: int = 0,
    alpha_bounds: tuple[float, float] = (0.01, 50.0),
    nfs_bounds: tuple[int, int] = (2, 200),
    objective: str = "paper",
    tolerance: float = 0.05,
    n_initial: int | None = None,
    polish: bool = True,
    progress: Progress | None = None,
) -> OptimizationResult:
    """Find the DMP parameters (alpha_z, nfs) of least epsilon by Bayesian optimisation.

    The search runs over ``log alpha_z`` (continuous) and ``nfs`` (integer): a scrambled Sobol
    design of ``n_initial`` points, then GP-BO with log expected improvement, maximised
    exhaustively over nfs and continuously over alpha_z, for ``budget`` evaluations in all. Then
    the result is refined (``polish=True``): the 8 nfs either side of the best are checked, then a
    16-point log scan of alpha_z, then L-BFGS-B on alpha_z with the objective's exact gradient.
    Torch runs on one thread in float64; the same arguments and seed give the same result.
    To search the fit of a demonstrated dimension, :func:`optimize_fit` builds the objective.

    Args:
        target: the objective, callable as ``target(alpha_z, nfs) -> epsilon`` (see
            :mod:`toolbox.tuning.objective`), e.g. a :class:`toolbox.dmp.FitObjective`.
        budget: evaluations of the Bayesian search (the paper's budget; the polish and the
            parsimonious stage add a few, counted in ``result.n_evaluations``).
        seed: the seed of the Sobol design and the GP fits, a non-negative integer.
        alpha_bounds: ``(lo, hi)`` of alpha_z, ``0 < lo < hi`` [1/s].
        nfs_bounds: ``(lo, hi)`` of nfs, integers with ``2 <= lo <= hi``.
        objective: ``"paper"``: least epsilon (Eq. 9). ``"parsimonious"``: the smallest nfs whose
            epsilon is at most ``(1 + tolerance)`` times the least epsilon found (see
            :mod:`toolbox.tuning.parsimony`).
        tolerance: the relative tolerance of ``"parsimonious"`` (0.05: within 5 %), ``>= 0``.
        n_initial: size of the initial design; ``None``: a quarter of the budget, at least 5
            and at most 10 (10 for the default budget).
        polish: refine the result after the search: the nfs within 8 of the best (at the best
            alpha_z), a log-spaced scan of 16 alpha_z, then L-BFGS-B on alpha_z with the exact
            gradient (``objective.value_and_grad``); see :func:`.polish.scan_and_polish`.
        progress: called as ``progress(done, budget)`` after each evaluation of the search
            (:class:`toolbox.progress.Progress`); ``None`` (default) is silent.

    Returns:
        The :class:`OptimizationResult`: the chosen parameters, weights and fitted model, the full
        history and the polish's record.

    Raises:
        InvalidBudgetError: budget, n_initial or tolerance out of range, or the budget smaller
            than the initial design.
        InvalidBoundsError: bounds not positive, reversed, not integer (nfs) or nfs below 2.
        InvalidParameterError: a bad seed, an unknown objective name, a progress that is not
            callable.
        ObjectiveError: the target is not callable, returns no number, or fails everywhere.
    """
    if isinstance(target, str) or not callable(target):
        raise ObjectiveError(
            "optimize() takes an objective callable as objective(alpha_z, nfs) -> epsilon, got "
            f"{type(target).__name__}; for a demonstrated dimension use "
            "optimize_fit(pattern, t, y, ...)"
        )
    budget = check_count(budget, "budget", minimum=1, error=InvalidBudgetError)
    if n_initial is None:
        n_initial = min(10, max(MIN_BUDGET, budget // 4))
    n_initial = check_count(n_initial, "n_initial", minimum=1, error=InvalidBudgetError)
    if budget < n_initial:
        raise InvalidBudgetError(
            f"budget {budget} is smaller than the initial design of {n_initial} points; "
            f"give budget >= {n_initial} (or a smaller n_initial)"
        )
    seed = check_seed(seed)
    objective = check_objective(objective).value
    tol = check_number(tolerance, "tolerance", lo=0.0, error=InvalidBudgetError)
    report_to = check_progress(progress)
    space = SearchSpace(alpha_bounds=alpha_bounds, nfs_bounds=nfs_bounds)

    recorder = Recorder(target)
    # the search and the polish are many small solves: one torch and BLAS thread
    with single_thread():
        start = time.perf_counter()
        fits = bayes_search(
            recorder, space, budget=budget, n_initial=n_initial, seed=seed, progress=report_to
        )
        searched = time.perf_counter()
        alpha, nfs, eps = recorder.best()
        if polish:
            report = scan_and_polish(recorder, space, alpha_z=alpha, nfs=nfs, epsilon=eps)
        else:
            report = _not_polished(alpha, nfs, eps)
        best_alpha, best_nfs, best_eps = report.alpha_after, report.nfs, report.epsilon_after

        if objective == "parsimonious":
            choice = smallest_within_tolerance(
                recorder, space, best_epsilon=best_eps, tolerance=tol, polish=polish
            )
            if choice.nfs != best_nfs:
                alpha, nfs, eps = choice.alpha_z, choice.nfs, choice.epsilon
                if polish:
                    report = polish_alpha(recorder, space, alpha_z=alpha, nfs=nfs, epsilon=eps)
                    alpha, eps = report.alpha_after, report.epsilon_after
                else:
                    report = _not_polished(alpha, nfs, eps)
            else:
                alpha, nfs, eps = best_alpha, best_nfs, best_eps
        else:
            alpha, nfs, eps = best_alpha, best_nfs, best_eps

    history = recorder.history()
    timings = Timings.from_history(
        history,
        search_seconds=searched - start,
        polish_seconds=time.perf_counter() - searched,
        gp_fits=fits,
    )
    dmp = _fitted(target, alpha, nfs)
    weights = getattr(dmp, "weights_", None)
    return OptimizationResult(
        alpha_z=float(alpha),
        nfs=int(nfs),
        epsilon=float(eps),
        weights=None if weights is None else np.asarray(weights, dtype=np.float64).copy(),
        pattern=getattr(target, "pattern", None),
        dmp=dmp,
        history=history,
        polish=report,
        objective=objective,
        tolerance=tol if objective == "parsimonious" else None,
        best_alpha_z=float(best_alpha),
        best_nfs=int(best_nfs),
        best_epsilon=float(best_eps),
        seed=seed,
        budget=budget,
        timings=timings,
    )


def _not_polished(alpha: float, nfs: int, eps: float) -> PolishReport:
    return PolishReport(False, "not run: polish=False", nfs, alpha, alpha, eps, eps, 0)


def _fitted(target: TuningObjective, alpha: float, nfs: int) -> object:
    fitted = getattr(target, "fitted", None)
    return None if fitted is None else fitted(alpha, nfs)
