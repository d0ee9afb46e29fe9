"""Maximising the acquisition over the mixed space: every nfs, and alpha_z continuously.

nfs has at most a few hundred admissible values, so the integer dimension is searched exhaustively:
the analytic log expected improvement (BoTorch's ``LogExpectedImprovement`` formula; with one
candidate per step and a noise-free objective it is qLogEI without Monte-Carlo error) is evaluated
on every nfs times a grid of alpha_z in one batched posterior call (:mod:`.posterior`: the GP
factored once per step, in float64 NumPy), the best few nfs are kept,
and at each of them alpha_z is refined continuously by a batched zoom (successively finer 1-D
grids around the best point, to about 1e-4 of the log range; L-BFGS-B through the GP with
autograd cost three times as much here). No rounding of a relaxed integer ever happens: each
candidate is an admissible nfs by construction.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .posterior import BatchedPosterior
from .space import SearchSpace

__all__ = ["Candidate", "maximize_acquisition"]

#: points per zoom level and levels of the continuous refinement of x_alpha
_ZOOM_POINTS = 17
_ZOOM_LEVELS = 3


class Candidate(NamedTuple):
    """The next point to evaluate.

    Attributes:
        alpha_z: [1/s].
        nfs: an admissible number of basis functions.
        log_acquisition: log expected improvement at the point (for diagnostics).
    """

    alpha_z: float
    nfs: int
    log_acquisition: float


def maximize_acquisition(
    posterior: BatchedPosterior,
    best_f: float,
    space: SearchSpace,
    evaluated: NDArray[np.float64],
    *,
    n_alpha_grid: int = 33,
    n_refine: int = 3,
) -> Candidate:
    """The admissible (alpha_z, nfs) of largest log EI that was not evaluated yet.

    Args:
        posterior: the GP's posterior on the unit square (see :mod:`.gp`).
        best_f: the best standardised target so far.
        space: the search space.
        evaluated: points already evaluated, in the unit square, shape (n, 2).
        n_alpha_grid: grid points of x_alpha per nfs for the exhaustive pass.
        n_refine: how many of the best nfs get a continuous refinement of alpha_z.

    Returns:
        The candidate (never a point of ``evaluated``).
    """

    def acq(x: NDArray[np.float64]) -> NDArray[np.float64]:
        return posterior.log_expected_improvement(x, best_f)

    x_nfs = np.asarray(space.nfs_to_unit(space.nfs_values), dtype=np.float64)
    x_alpha = np.linspace(0.0, 1.0, n_alpha_grid)
    grid = np.stack(np.meshgrid(x_alpha, x_nfs, indexing="xy"), axis=-1)  # (M, N, 2)
    values = posterior.grid_log_expected_improvement(best_f, x_alpha, x_nfs)  # (M, N)
    values = _mask_evaluated(values, x_alpha, x_nfs, evaluated)  # one row per nfs
    arg_alpha = values.argmax(axis=1)
    per_nfs = values[np.arange(len(values)), arg_alpha]
    order = np.argsort(-per_nfs, kind="stable")[: max(1, n_refine)]
    starts = grid[order, arg_alpha[order]]  # (K, 2)
    refined, refined_values = _refine_alpha(acq, starts, 1.0 / (n_alpha_grid - 1))
    candidates = np.concatenate([refined, starts])
    scores = np.concatenate([refined_values, per_nfs[order]])
    for i in np.argsort(-scores, kind="stable"):
        x = candidates[i]
        if not _is_evaluated(x, evaluated):
            nfs = int(space.unit_to_nfs(x[1]))
            return Candidate(float(space.unit_to_alpha(x[0])), nfs, float(scores[i]))
    # every refined point and grid maximum repeats an evaluation: take the best unseen grid point
    flat = int(np.argmax(values.reshape(-1)))
    x = grid.reshape(-1, 2)[flat]
    nfs = int(space.unit_to_nfs(x[1]))
    return Candidate(float(space.unit_to_alpha(x[0])), nfs, float(values.reshape(-1)[flat]))


def _mask_evaluated(
    values: NDArray[np.float64],
    x_alpha: NDArray[np.float64],
    x_nfs: NDArray[np.float64],
    evaluated: NDArray[np.float64],
) -> NDArray[np.float64]:
    """``values`` on the grid of rows ``x_nfs`` by columns ``x_alpha``, -inf where evaluated.

    Both axes increase; a point counts as evaluated when both its coordinates are within 1e-9.
    """
    values = values.copy()
    ev = np.asarray(evaluated, dtype=np.float64).reshape(-1, 2)
    cols = _nearest(x_alpha, ev[:, 0])
    rows = _nearest(x_nfs, ev[:, 1])
    on_grid = (np.abs(x_alpha[cols] - ev[:, 0]) < 1e-9) & (np.abs(x_nfs[rows] - ev[:, 1]) < 1e-9)
    values[rows[on_grid], cols[on_grid]] = -np.inf
    return values


def _nearest(grid: NDArray[np.float64], x: NDArray[np.float64]) -> NDArray[np.intp]:
    """The index of the value of the increasing ``grid`` nearest to each ``x``."""
    if len(grid) == 1:
        return np.zeros(len(x), dtype=np.intp)
    right = np.clip(np.searchsorted(grid, x), 1, len(grid) - 1)
    left = right - 1
    return np.where(np.abs(grid[right] - x) < np.abs(grid[left] - x), right, left)


def _is_evaluated(x: NDArray[np.float64], evaluated: NDArray[np.float64]) -> bool:
    if len(evaluated) == 0:
        return False
    same_nfs = np.abs(evaluated[:, 1] - x[1]) < 1e-9
    return bool(np.any(same_nfs & (np.abs(evaluated[:, 0] - x[0]) < 1e-6)))


def _refine_alpha(
    acq: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    starts: NDArray[np.float64],
    spacing: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Zoom in on x_alpha around each start, x_nfs fixed; returns points (K, 2), values (K,).

    Each level evaluates ``_ZOOM_POINTS`` points across one grid spacing either side of the
    current best and divides the spacing by ``_ZOOM_POINTS // 2``: after ``_ZOOM_LEVELS`` levels
    x_alpha is resolved to about 1e-4 of the log range. Batched and derivative-free: four
    posterior calls in all (L-BFGS-B through the GP made 7 to 9 forward-backward passes).
    """
    best = starts.copy()
    best_values = acq(best)
    half = float(spacing)
    offsets = np.linspace(-1.0, 1.0, _ZOOM_POINTS)
    rows = np.arange(len(best))
    for _ in range(_ZOOM_LEVELS):
        x_alpha = np.clip(best[:, :1] + half * offsets, 0.0, 1.0)  # (K, P)
        trial = np.stack([x_alpha, np.broadcast_to(best[:, 1:2], x_alpha.shape)], axis=-1)
        values = acq(trial)  # (K, P)
        arg = values.argmax(axis=1)
        top = values[rows, arg]
        better = top > best_values
        best[better] = trial[rows, arg][better]
        best_values = np.where(better, top, best_values)
        half /= _ZOOM_POINTS // 2
    return best, best_values
