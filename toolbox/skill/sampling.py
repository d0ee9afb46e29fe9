r"""Weight vectors drawn from a skill's members (:meth:`toolbox.skill.Skill.sample`).

A skill learned from several recordings keeps one fitted model per recording (its members). The
draws come from the normal distribution of the members' weights (their mean and sample
covariance, as a ProMP keeps them), each clipped to the bound every fitted state must keep
(:func:`toolbox.dmp.state.weight_limits`, :math:`|c_i w_i| \le 10^{12}` with the phase floor),
so that every drawn model is one the toolbox saves and loads.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..dmp.state import weight_limits
from ..exceptions import ToolboxWarning

__all__ = ["SampleClippedWarning", "draw_weights"]


class SampleClippedWarning(ToolboxWarning):
    """Some of :meth:`~toolbox.skill.Skill.sample`'s draws were clipped to the weights' bound."""


def draw_weights(
    members: Sequence[Any], count: int, rng: np.random.Generator
) -> tuple[NDArray[np.float64], int]:
    """``count`` weight arrays drawn from the members' mean and covariance, within the bound.

    The draw is ``mean + z @ (W - mean) / sqrt(N - 1)`` with ``z`` standard normal (count, N):
    a sample of the normal distribution with the members' sample covariance (its rank is at most
    N - 1). Every weight is then clipped to :func:`~toolbox.dmp.state.weight_limits` of the
    members' pattern, alpha_z and nfs (per basis function; all three columns of a quaternion
    DMP's row alike), the bound the fit and the skill file's loader check.

    Args:
        members: N >= 1 fitted models of one pattern, alpha_z and nfs, with ``weights_`` of shape
            (nfs,) or (nfs, 3).
        count: number of draws, >= 1.
        rng: the generator the draws come from (``count * N`` standard normals are taken).

    Returns:
        ``(weights, clipped)``: the draws, shape (count, nfs) or (count, nfs, 3) as the members'
        weights, and how many of them had a weight clipped.
    """
    first = members[0]
    shape = np.shape(first.weights_)
    W = np.stack([np.asarray(m.weights_, dtype=np.float64).ravel() for m in members])  # (N, K)
    mean = W.mean(axis=0)
    root = (W - mean) / np.sqrt(max(len(W) - 1, 1))
    ws = (mean + rng.standard_normal((count, len(W))) @ root).reshape(count, *shape)
    limit = weight_limits(first.pattern, int(first.nfs), float(first.alpha_z))
    limit = limit.reshape(-1, *([1] * (len(shape) - 1)))  # (nfs,) or (nfs, 1)
    over = np.abs(ws) > limit
    clipped = int(np.count_nonzero(over.reshape(count, -1).any(axis=1)))
    return np.clip(ws, -limit, limit), clipped
