"""The Bayesian-optimisation loop: a space-filling start, then one acquisition maximum per step."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import numpy as np
import torch
from botorch.utils.sampling import manual_seed
from threadpoolctl import threadpool_limits

from ..progress import Progress
from .acquisition import maximize_acquisition
from .gp import Surrogate, gp_target
from .objective import Recorder
from .space import SearchSpace

__all__ = ["bayes_search", "initial_design", "single_thread"]

#: refit the GP hyperparameters when this many points were added since the last fit
REFIT_EVERY = 4


@contextlib.contextmanager
def single_thread() -> Iterator[None]:
    """Run torch and BLAS on one thread (the search is many small solves; threads only contend).

    OpenBLAS threads spin while they wait: on a busy machine two of them made the search's
    30 x 30 factorisations and products several times slower than one.
    """
    previous = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        with threadpool_limits(limits=1):
            yield
    finally:
        torch.set_num_threads(previous)


def initial_design(space: SearchSpace, n: int, seed: int) -> list[tuple[float, int]]:
    """``n`` distinct admissible points from a scrambled Sobol sequence (seeded).

    Sobol points fill the unit square evenly; after nfs is set to the nearest admissible integer
    a pair can repeat, so more points are drawn until ``n`` distinct pairs are found (or every nfs
    value has been used with distinct alpha_z, which always succeeds for n up to the budget).
    """
    engine = torch.quasirandom.SobolEngine(dimension=2, scramble=True, seed=seed)
    points: list[tuple[float, int]] = []
    seen: set[tuple[float, int]] = set()
    while len(points) < n:
        draw = engine.draw(max(n, 8), dtype=torch.float64).numpy()
        for x_alpha, x_nfs in draw:
            pair = (float(space.unit_to_alpha(x_alpha)), int(space.unit_to_nfs(x_nfs)))
            if pair not in seen:
                seen.add(pair)
                points.append(pair)
            if len(points) == n:
                break
    return points


def bayes_search(
    recorder: Recorder,
    space: SearchSpace,
    *,
    budget: int,
    n_initial: int,
    seed: int,
    progress: Progress | None = None,
) -> int:
    """Evaluate ``budget`` points: ``n_initial`` from a Sobol design, the rest by GP-BO (log EI).

    Args:
        recorder: evaluates the objective and keeps the history.
        space: the search space.
        budget: the number of evaluations of the search, ``>= n_initial``.
        n_initial: the size of the space-filling initial design, ``>= 1``.
        seed: seeds the Sobol scrambling and the GP fits; the search is deterministic given it.
        progress: called as ``progress(i, budget)`` after evaluation ``i``
            (:class:`toolbox.progress.Progress`).

    Returns:
        The number of GP hyperparameter fits made.
    """

    def step(alpha_z: float, nfs: int, stage: str) -> None:
        recorder(alpha_z, nfs, stage)
        if progress is not None:
            progress(len(recorder), budget)

    surrogate = Surrogate(refit_every=REFIT_EVERY, seed=seed)
    with single_thread(), manual_seed(seed):
        for alpha_z, nfs in initial_design(space, n_initial, seed):
            step(alpha_z, nfs, "initial")
        while len(recorder) < budget:
            history = recorder.history()
            x = space.to_unit(history.alpha_z, history.nfs)
            if not np.isfinite(history.epsilon).any():
                recorder.best()  # raises ObjectiveError: nothing to model
            y, best_f = gp_target(history.epsilon)
            posterior = surrogate.posterior(x, y)
            candidate = maximize_acquisition(posterior, best_f, space, x)
            before = len(recorder)
            step(candidate.alpha_z, candidate.nfs, "bayes")
            if len(recorder) == before:  # a repeat (cannot happen unless the space is exhausted)
                break
    return surrogate.n_fits
