r"""Obstacle avoidance for point and sphere obstacles, a coupling term (Hoffmann et al. 2009).

Hoffmann, Pastor, Park and Schaal (ICRA 2009) steer the velocity away from an obstacle at o by
an acceleration perpendicular to it,

.. math:: p(x, \dot x) = \gamma\, R\, \dot x\, \varphi\, e^{-\beta \varphi}, \qquad
   \varphi = \angle(o - x, \dot x),

with R the rotation by +90 degrees about :math:`(o - x) \times \dot x`, so that
:math:`R \dot x = \hat r \times \dot x` turns the velocity away from o; the steering is largest
when heading at the obstacle and fades as the path passes it. For a sphere of radius
:math:`\rho` (and for a point, :math:`\rho = 0`) the term is weighted by
:math:`e^{-\kappa \max(0,\, \lVert o - x \rVert - \rho)}`, so that it acts near the surface only,
with the decay length :math:`1/\kappa` equal to the clearance asked for (the distance weighting
is the usual extension of Hoffmann's point form to obstacles with a size).

The gains :math:`(\gamma, \beta)` are not set by hand: :func:`choose_gains` searches them with
the toolbox's own Bayesian optimiser (:func:`toolbox.tuning.optimize`, whose continuous
log-scale axis holds gamma and whose integer axis holds beta) for the smallest deviation from
the unperturbed path whose distance to every obstacle's surface stays at least the clearance.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidParameterError, NamesMismatchError
from .executor import Executor

__all__ = [
    "AvoidanceGains",
    "ObstacleAvoidance",
    "PointObstacle",
    "SphereObstacle",
    "choose_gains",
    "clearance_of",
]


def _point(value: ArrayLike, what: str) -> NDArray[np.float64]:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise InvalidParameterError(f"{what} must be 3 finite coordinates [m], got {value!r}")
    return arr


@dataclass(frozen=True)
class SphereObstacle:
    """A sphere to keep away from.

    Attributes:
        center: its centre (3,) [m], in the frame of the executor's position columns.
        radius: its radius [m], >= 0.
    """

    center: tuple[float, float, float]
    radius: float = 0.0

    def __post_init__(self) -> None:
        c = _point(self.center, "center")
        object.__setattr__(self, "center", tuple(c.tolist()))
        r = float(self.radius)
        if not (r >= 0.0 and math.isfinite(r)):
            raise InvalidParameterError(f"radius must be finite and >= 0 [m], got {self.radius!r}")
        object.__setattr__(self, "radius", r)


def PointObstacle(center: ArrayLike) -> SphereObstacle:
    """A point obstacle: a sphere of radius 0."""
    x, y, z = _point(center, "center").tolist()
    return SphereObstacle((x, y, z))


class AvoidanceGains(NamedTuple):
    """Gains of the steering term: gamma [1/s], beta [-], kappa [1/m]."""

    gamma: float
    beta: float
    kappa: float


class ObstacleAvoidance:
    """The steering term as a coupling callable ``c(t, y, yd) -> (D,)`` for :class:`Executor`.

    Args:
        obstacles: the spheres (and points).
        gains: :class:`AvoidanceGains`.
        names: the columns the coupling sees (:attr:`Executor.scalar_names`).
        axes: the position columns among them: three, or two for a skill on a surface (then
            the obstacles' first two coordinates are their centres in that plane).

    Raises:
        NamesMismatchError: an axis that is not a column, or not 2 or 3 axes.
    """

    def __init__(
        self,
        obstacles: Sequence[SphereObstacle],
        gains: AvoidanceGains,
        names: Sequence[str],
        axes: Sequence[str] = ("x", "y", "z"),
    ) -> None:
        names = tuple(names)
        missing = [a for a in axes if a not in names]
        if len(axes) not in (2, 3) or missing:
            raise NamesMismatchError(
                f"obstacle avoidance needs 2 or 3 position columns; {list(axes)} are not all "
                f"among the columns {list(names)}"
            )
        idx = [names.index(a) for a in axes]
        self._planar = len(idx) == 2
        self._axes = (idx[0], idx[1], idx[1] if self._planar else idx[2])
        self._d = len(names)
        keep = 2 if self._planar else 3
        self._obstacles = [
            ((*o.center[:keep], *(0.0,) * (3 - keep)), float(o.radius)) for o in obstacles
        ]
        self.gains = gains

    def __call__(
        self, t: float, y: NDArray[np.float64], yd: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """The steering acceleration (D,): nonzero on the position columns only."""
        out = np.zeros(self._d)
        i, j, k = self._axes
        x0, x1, v0, v1 = float(y[i]), float(y[j]), float(yd[i]), float(yd[j])
        x2, v2 = (0.0, 0.0) if self._planar else (float(y[k]), float(yd[k]))
        speed = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
        if speed < 1e-12:
            return out
        gamma, beta, kappa = self.gains
        s0 = s1 = s2 = 0.0
        for (c0, c1, c2), radius in self._obstacles:  # a few obstacles: plain float arithmetic
            a0, a1, a2 = c0 - x0, c1 - x1, c2 - x2
            dist = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
            r0, r1, r2 = a1 * v2 - a2 * v1, a2 * v0 - a0 * v2, a0 * v1 - a1 * v0  # (o - x) x v
            norm = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
            if norm <= 1e-12 * max(dist, 1e-12) * speed:
                continue  # moving straight through the centre or away along the line: no side
            phi = math.acos(max(-1.0, min(1.0, (a0 * v0 + a1 * v1 + a2 * v2) / (dist * speed))))
            w = gamma * phi * math.exp(-beta * phi - kappa * max(dist - radius, 0.0)) / norm
            s0 += w * (r1 * v2 - r2 * v1)  # (r_hat x v), r_hat = r / norm
            s1 += w * (r2 * v0 - r0 * v2)
            s2 += w * (r0 * v1 - r1 * v0)
        out[i], out[j] = s0, s1
        if not self._planar:
            out[k] = s2
        return out


def clearance_of(positions: ArrayLike, obstacles: Sequence[SphereObstacle]) -> float:
    """The smallest distance from a path (T, 3) or (T, 2) to the obstacles' surfaces [m]."""
    P = np.asarray(positions, dtype=float)
    best = math.inf
    for o in obstacles:
        gap = np.linalg.norm(P - np.asarray(o.center)[: P.shape[1]], axis=1) - o.radius
        best = min(best, float(gap.min()))
    return best


def choose_gains(
    make_executor: Callable[[], Executor],
    obstacles: Sequence[SphereObstacle],
    clearance: float,
    *,
    dt: float = 0.002,
    axes: Sequence[str] = ("x", "y", "z"),
    gamma_bounds: tuple[float, float] = (1.0, 1e4),
    beta_bounds: tuple[int, int] = (2, 20),
    budget: int = 16,
    seed: int = 0,
) -> tuple[AvoidanceGains, float]:
    """Gains that keep ``clearance`` [m] from every obstacle with the least change of the path.

    Each candidate runs a fresh executor from ``make_executor()`` to the end of its duration
    (steps of ``dt``) with the steering term; the cost is the RMS distance [m] from the
    unperturbed path plus 100 times the clearance shortfall [m]. kappa is ``1 / clearance``.

    Args:
        make_executor: builds the executor to run (the same movement each time).
        obstacles: the obstacles.
        clearance: the distance to keep from each surface [m], > 0.
        dt: the control step of the trial runs [s].
        axes: the position columns.
        gamma_bounds: the search range of gamma [1/s] (log scale).
        beta_bounds: the search range of beta (integers).
        budget: evaluations of the Bayesian search.
        seed: its seed.

    Returns:
        The chosen gains and the clearance they achieve [m].

    Raises:
        InvalidParameterError: a clearance that is not positive, no obstacle.
        TuningError: the search failed (see :func:`toolbox.tuning.optimize`).
    """
    from ..tuning import optimize

    if not (clearance > 0 and math.isfinite(clearance)):
        raise InvalidParameterError(f"clearance must be finite and > 0 [m], got {clearance!r}")
    if not obstacles:
        raise InvalidParameterError("choose_gains needs at least one obstacle")
    kappa = 1.0 / clearance
    nominal = make_executor()
    idx = [nominal.names.index(a) for a in axes]
    reference = nominal.run(dt)[:, idx]

    def path(gains: AvoidanceGains) -> NDArray[np.float64]:
        ex = make_executor()
        ex.coupling = ObstacleAvoidance(obstacles, gains, ex.scalar_names, axes)
        return ex.run(dt)[:, idx]

    def cost(alpha_z: float, nfs: int) -> float:  # the tuner's axes hold gamma and beta
        p = path(AvoidanceGains(alpha_z, float(nfs), kappa))
        n = min(len(p), len(reference))
        deviation = float(np.sqrt(np.mean(np.sum((p[:n] - reference[:n]) ** 2, axis=1))))
        shortfall = max(0.0, clearance - clearance_of(p, obstacles))
        return deviation + 100.0 * shortfall

    result = optimize(
        cost,
        budget=budget,
        seed=seed,
        alpha_bounds=gamma_bounds,
        nfs_bounds=beta_bounds,
        polish=False,
        n_initial=min(budget, 6),
    )
    gains = AvoidanceGains(result.alpha_z, float(result.nfs), kappa)
    return gains, clearance_of(path(gains), obstacles)
