"""Maximising the acquisition over the mixed space: every nfs, and alpha_z continuously.

nfs has at most a few hundred admissible values, so the integer dimension is searched exhaustively:
the analytic log expected improvement (BoTorch's ``LogExpectedImprovement`` formula; with one
candidate per step and a noise-free objective it is qLogEI without Monte-Carlo error) is evaluated
on every nfs times a grid of alpha_z in one batched posterior call (:mod:`.posterior`: the GP
factored once per step, 5x cheaper than BoTorch's per-point batch), the best few nfs are kept,
and at each of them alpha_z is refined continuously by a batched zoom (successively finer 1-D
grids around the best point, to about 1e-4 of the log range; L-BFGS-B through the GP with
autograd cost three times as much here). No rounding of a relaxed integer ever happens: each
candidate is an admissible nfs by construction.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import torch
from botorch.models import SingleTaskGP
from numpy.typing import NDArray

from .posterior import BatchedPosterior
from .space import SearchSpace

__all__ = ["Candidate", "maximize_acquisition"]

DTYPE = torch.float64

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
    model: SingleTaskGP,
    best_f: float,
    space: SearchSpace,
    evaluated: NDArray[np.float64],
    *,
    n_alpha_grid: int = 33,
    n_refine: int = 3,
) -> Candidate:
    """The admissible (alpha_z, nfs) of largest log EI that was not evaluated yet.

    Args:
        model: the GP on the unit square (see :mod:`.gp`).
        best_f: the best standardised target so far.
        space: the search space.
        evaluated: points already evaluated, in the unit square, shape (n, 2).
        n_alpha_grid: grid points of x_alpha per nfs for the exhaustive pass.
        n_refine: how many of the best nfs get a continuous refinement of alpha_z.

    Returns:
        The candidate (never a point of ``evaluated``).
    """
    posterior = BatchedPosterior(model)

    def acq(x: torch.Tensor) -> torch.Tensor:
        return posterior.log_expected_improvement(x, best_f)

    nfs_values = space.nfs_values
    x_nfs = torch.as_tensor(space.nfs_to_unit(nfs_values), dtype=DTYPE)
    x_alpha = torch.linspace(0.0, 1.0, n_alpha_grid, dtype=DTYPE)
    grid = torch.stack(torch.meshgrid(x_alpha, x_nfs, indexing="xy"), dim=-1)  # (N, M, 2)
    values = acq(grid)  # (N, M)
    values = _mask_evaluated(values, grid, evaluated)
    per_nfs, arg_alpha = values.max(dim=1)
    order = torch.argsort(per_nfs, descending=True)[: max(1, n_refine)]
    starts = grid[order, arg_alpha[order]]  # (K, 2)
    refined, refined_values = _refine_alpha(acq, starts, 1.0 / (n_alpha_grid - 1))
    candidates = torch.cat([refined, starts])
    scores = torch.cat([refined_values, per_nfs[order]])
    for i in torch.argsort(scores, descending=True).tolist():
        x = candidates[i].numpy()
        if not _is_evaluated(x, evaluated):
            nfs = int(space.unit_to_nfs(x[1]))
            return Candidate(float(space.unit_to_alpha(x[0])), nfs, float(scores[i]))
    # every refined point and grid maximum repeats an evaluation: take the best unseen grid point
    flat = int(torch.argmax(values.reshape(-1)))
    x = grid.reshape(-1, 2)[flat].numpy()
    nfs = int(space.unit_to_nfs(x[1]))
    return Candidate(float(space.unit_to_alpha(x[0])), nfs, float(values.reshape(-1)[flat]))


def _mask_evaluated(
    values: torch.Tensor, grid: torch.Tensor, evaluated: NDArray[np.float64]
) -> torch.Tensor:
    if len(evaluated) == 0:
        return values
    ev = torch.as_tensor(evaluated, dtype=DTYPE)
    same = (torch.abs(grid[..., None, :] - ev) < 1e-9).all(dim=-1).any(dim=-1)
    return values.masked_fill(same, -torch.inf)


def _is_evaluated(x: NDArray[np.float64], evaluated: NDArray[np.float64]) -> bool:
    if len(evaluated) == 0:
        return False
    same_nfs = np.abs(evaluated[:, 1] - x[1]) < 1e-9
    return bool(np.any(same_nfs & (np.abs(evaluated[:, 0] - x[0]) < 1e-6)))


def _refine_alpha(
    acq: Callable[[torch.Tensor], torch.Tensor], starts: torch.Tensor, spacing: float
) -> tuple[torch.Tensor, torch.Tensor]:
    """Zoom in on x_alpha around each start, x_nfs fixed; returns points (K, 2), values (K,).

    Each level evaluates ``_ZOOM_POINTS`` points across one grid spacing either side of the
    current best and divides the spacing by ``_ZOOM_POINTS // 2``: after ``_ZOOM_LEVELS`` levels
    x_alpha is resolved to about 1e-4 of the log range. Batched and derivative-free: four
    posterior calls in all (L-BFGS-B through the GP made 7 to 9 forward-backward passes).
    """
    best = starts.clone()
    best_values = acq(best)
    half = float(spacing)
    offsets = torch.linspace(-1.0, 1.0, _ZOOM_POINTS, dtype=DTYPE)
    for _ in range(_ZOOM_LEVELS):
        x_alpha = (best[:, :1] + half * offsets).clamp(0.0, 1.0)  # (K, P)
        trial = torch.stack([x_alpha, best[:, 1:2].expand_as(x_alpha)], dim=-1)  # (K, P, 2)
        values = acq(trial)  # (K, P)
        top, arg = values.max(dim=1)
        better = top > best_values
        rows = torch.arange(len(best))
        best[better] = trial[rows, arg][better]
        best_values = torch.where(better, top, best_values)
        half /= _ZOOM_POINTS // 2
    return best, best_values
