"""What a search returns: the best parameters, the full history and the polish's record."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

__all__ = ["History", "OptimizationResult", "PolishReport", "StageCost", "Timings"]

#: the stages of the search proper (the rest is the polish and the parsimonious stage)
SEARCH_STAGES = ("initial", "bayes")


class History(NamedTuple):
    """Every evaluation of the objective, in the order it was made.

    Attributes:
        alpha_z: alpha_z of each evaluation, shape (n,) [1/s].
        nfs: number of basis functions of each evaluation, shape (n,), integers.
        epsilon: the objective's value (the paper's epsilon, Eq. 9-12), shape (n,); ``inf`` where
            the objective failed (a model that could not be fit or diverged).
        stage: where each evaluation came from, shape (n,): ``"initial"`` (space-filling design),
            ``"bayes"`` (acquisition), ``"scan"`` (the nfs and alpha_z scans before the polish),
            ``"polish"`` (gradient refinement of alpha_z) or ``"parsimony"`` (the search for a
            smaller model).
        seconds: wall time of each evaluation inside the objective, shape (n,) [s].
    """

    alpha_z: NDArray[np.float64]
    nfs: NDArray[np.int64]
    epsilon: NDArray[np.float64]
    stage: NDArray[np.str_]
    seconds: NDArray[np.float64]

    def __len__(self) -> int:  # the number of evaluations, not of fields
        return int(self.epsilon.shape[0])

    def best_so_far(self) -> NDArray[np.float64]:
        """Running minimum of epsilon, shape (n,)."""
        return np.minimum.accumulate(self.epsilon) if len(self) else self.epsilon.copy()


class PolishReport(NamedTuple):
    """The gradient refinement of alpha_z at a fixed nfs.

    Attributes:
        done: whether the refinement ran (``False`` when disabled or when the objective has no
            ``value_and_grad``); also ``True`` when the start, on a bound of alpha_z, was found a
            bound-constrained minimum (see :mod:`toolbox.tuning.polish`).
        method: the refinement (:data:`toolbox.tuning.polish.METHOD`), the bound check
            (:data:`toolbox.tuning.polish.AT_BOUND`), or why it did not run.
        nfs: the nfs at which alpha_z was refined.
        alpha_before: alpha_z before [1/s].
        alpha_after: alpha_z after (equal to ``alpha_before`` if nothing better was found) [1/s].
        epsilon_before: epsilon at ``alpha_before``.
        epsilon_after: epsilon at ``alpha_after``; never larger than ``epsilon_before``.
        n_evaluations: objective and gradient evaluations the refinement used.
    """

    done: bool
    method: str
    nfs: int
    alpha_before: float
    alpha_after: float
    epsilon_before: float
    epsilon_after: float
    n_evaluations: int

    @property
    def improvement(self) -> float:
        """Relative decrease of epsilon, ``1 - after / before`` (0 if nothing improved)."""
        if not np.isfinite(self.epsilon_before) or self.epsilon_before <= 0.0:
            return 0.0
        return 1.0 - self.epsilon_after / self.epsilon_before


class StageCost(NamedTuple):
    """What one stage of :func:`toolbox.tuning.optimize` cost.

    Attributes:
        evaluations: objective evaluations the stage made.
        objective_seconds: wall time spent inside the objective [s].
        seconds: wall time of the whole stage [s].
    """

    evaluations: int
    objective_seconds: float
    seconds: float

    @property
    def overhead_seconds(self) -> float:
        """Wall time of the stage outside the objective (GP, acquisition, line searches) [s]."""
        return max(0.0, self.seconds - self.objective_seconds)


class Timings(NamedTuple):
    """The cost of a search, split into the search proper and what follows it.

    Attributes:
        search: the initial design and the Bayesian steps (the ``budget`` evaluations).
        polish: the nfs and alpha_z scans, the gradient polish and the parsimonious stage.
        gp_fits: hyperparameter fits of the GP during the search.
    """

    search: StageCost
    polish: StageCost
    gp_fits: int

    @classmethod
    def from_history(
        cls, history: History, *, search_seconds: float, polish_seconds: float, gp_fits: int
    ) -> Timings:
        """Split ``history``'s evaluations into search and polish and attach the stage times [s]."""
        in_search = np.isin(history.stage, SEARCH_STAGES)

        def cost(mask: NDArray[np.bool_], seconds: float) -> StageCost:
            return StageCost(int(mask.sum()), float(history.seconds[mask].sum()), float(seconds))

        return cls(cost(in_search, search_seconds), cost(~in_search, polish_seconds), gp_fits)


@dataclass(frozen=True)
class OptimizationResult:
    """The outcome of :func:`toolbox.tuning.optimize`.

    Attributes:
        alpha_z: the chosen alpha_z [1/s].
        nfs: the chosen number of basis functions.
        epsilon: the paper's epsilon (Eq. 9-12) of the chosen model.
        weights: the fitted weights at the chosen parameters, shape (nfs,); ``None`` if the
            objective cannot return a fitted model.
        pattern: ``"discrete"`` or ``"rhythmic"`` (``None`` for a plain callable objective).
        dmp: the fitted model at the chosen parameters (``None`` as for ``weights``).
        history: every evaluation, in order (:class:`History`).
        polish: the record of the gradient refinement of the chosen model (:class:`PolishReport`).
        objective: ``"paper"`` (least epsilon) or ``"parsimonious"`` (smallest nfs within
            ``tolerance`` of the least epsilon found).
        tolerance: the relative tolerance of the parsimonious choice (``None`` for ``"paper"``).
        best_alpha_z: alpha_z of the least epsilon found (equals ``alpha_z`` for ``"paper"``).
        best_nfs: nfs of the least epsilon found (equals ``nfs`` for ``"paper"``).
        best_epsilon: the least epsilon found over the whole search.
        seed: the seed the search used.
        budget: the number of evaluations given to the Bayesian search (the polish and the
            parsimonious stage add a few, counted in ``n_evaluations``).
        timings: evaluations and wall time of the search and of the polish (:class:`Timings`);
            ``None`` if the result was not made by :func:`toolbox.tuning.optimize`.
    """

    alpha_z: float
    nfs: int
    epsilon: float
    weights: NDArray[np.float64] | None
    pattern: str | None
    dmp: Any
    history: History
    polish: PolishReport
    objective: str
    tolerance: float | None
    best_alpha_z: float
    best_nfs: int
    best_epsilon: float
    seed: int
    budget: int
    timings: Timings | None = None

    @property
    def polished(self) -> bool:
        """Whether the gradient refinement of alpha_z ran on the chosen model."""
        return self.polish.done

    @property
    def n_evaluations(self) -> int:
        """Objective evaluations made in total (Bayesian search, polish and parsimony)."""
        return len(self.history)

    def summary(self) -> str:
        """One line: the chosen parameters, epsilon and how they were found."""
        pol = (
            f"polished {self.polish.improvement:.2%}"
            if self.polish.done
            else f"not polished ({self.polish.method})"
        )
        return (
            f"alpha_z={self.alpha_z:.4g} nfs={self.nfs} epsilon={self.epsilon:.6g} "
            f"[{self.objective}, {self.n_evaluations} evaluations, {pol}]"
        )
