r"""The exact one-step update of D transformation systems for one step length, as one matrix.

With the state :math:`x = (y, v)` (position and :math:`v = \tau \dot y`) and the input
:math:`w = f + \alpha_z \beta_z g` (forcing term plus the spring's pull to the goal), Eq. 1-2 read
:math:`\dot x = A x + B w` with the matrices of :mod:`toolbox.dmp.integration`. Over a step h with
w interpolated linearly (first-order hold) the update is exact,

.. math:: x_{k+1} = E x_k + G_0 w_k + G_1 w_{k+1},

the same recurrence as the batch rollout (there written for :math:`y - g`, which for a constant
goal is the same system shifted by a constant). For D dimensions the update is one (2D, 4D)
matrix acting on the stacked vector :math:`(y, v, w_k, w_{k+1})`: a single matrix-vector
product per step.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..dmp.integration import MAX_STEP, step_maps

__all__ = ["StepMatrices", "step_matrices", "substeps_of"]


class StepMatrices(NamedTuple):
    """The update of one control step ``dt`` split into ``substeps`` steps of length ``h``.

    Attributes:
        substeps: steps per control step (each at most :data:`~toolbox.dmp.integration.MAX_STEP`).
        h: their length [s].
        update: the (2D, 4D) matrix mapping ``(y, v, w_k, w_{k+1})`` to ``(y, v)`` after h.
        goal_decay: the goal filter's factor ``exp(-alpha_g h / tau)``, per dimension, for the
            goal and again for the amplitude factor, (2D,).
        slowest_decay: its largest entry.
    """

    substeps: int
    h: float
    update: NDArray[np.float64]
    goal_decay: NDArray[np.float64]
    slowest_decay: float


def substeps_of(dt: float, stretch: float = 1.0) -> int:
    """Substeps of a control step ``dt`` [s] of a movement slowed by ``stretch``.

    As the batch rollout on its default grid (the demonstration's, stretched with the duration):
    steps of at most :data:`~toolbox.dmp.integration.MAX_STEP` of the fitted timing, that is
    ``MAX_STEP * stretch`` [s] of the stretched one.
    """
    return max(1, math.ceil(dt / (MAX_STEP * stretch) - 1e-9))


def step_matrices(
    dt: float,
    alpha_z: NDArray[np.float64],
    tau: NDArray[np.float64],
    alpha_g: NDArray[np.float64],
    stretch: float = 1.0,
) -> StepMatrices:
    """The update matrices of a control step ``dt`` [s] for D systems.

    Args:
        dt: the control step [s], > 0.
        alpha_z: spring gains (D,).
        tau: time constants (D,) [s].
        alpha_g: goal filter gains (D,): ``tau dg/dt = alpha_g (g_target - g)`` (the amplitude
            factor is filtered alike).
        stretch: the duration over the fitted one (sets the substeps, :func:`substeps_of`).
    """
    m = substeps_of(dt, stretch)
    h = dt / m
    d = alpha_z.size
    e11, e12, e21, e22, g0y, g0v, g1y, g1v = step_maps(alpha_z, tau, np.full(d, h))
    update = np.zeros((2 * d, 4 * d))
    idx = np.arange(d)
    for row, entries in ((0, (e11, e12, g0y, g1y)), (d, (e21, e22, g0v, g1v))):
        for block, values in enumerate(entries):
            update[row + idx, block * d + idx] = values
    decay = np.exp(-alpha_g * h / tau)
    return StepMatrices(m, h, update, np.concatenate([decay, decay]), float(decay.max()))
