r"""Limit-aware timing: the shortest duration at which a Cartesian path stays within joint limits.

A path too fast for a joint is refused by :func:`~toolbox.robot.solve_ik` (its velocity clipping
cannot keep up). :func:`fit_limits` finds the timing instead. The joint path does not depend on
the timing (IK follows the same geometric path), and stretching time uniformly by a factor k
divides joint velocities by k and accelerations by :math:`k^2`. So the shortest admissible
stretch is

.. math:: k = \max\Big(\max_{j,i} \frac{|\dot q_j(t_i)|}{f\,\dot q_{j,max}},\;
    \max_{j,i} \sqrt{\frac{|\ddot q_j(t_i)|}{f\,\ddot q_{j,max}}}\Big)

with f the fraction of each limit allowed (``limit_fraction``, a margin for tracking), the
derivatives taken by finite differences on the solved path, and the path then solved again at
the new timing. The derivatives come from a timing at which no velocity limit clipped the IK's
steps (the path is slowed 4x at a time until then): speeds read off a clipped path sit at the
limit, and stretching those by 1 / f would leave the path above f of it. The stretch is uniform
(the whole path slows down, not only its fast part).

When no duration works, :class:`TimingError` says why, telling apart: samples **out of reach**
(no joint at a limit, the tool cannot get there), samples that need a joint beyond its
**position limit** (the joint sits at its limit where the residual stays), and a **velocity** or
**acceleration** limit that would need a duration longer than ``max_duration``. It names the
joint, the limit and the samples.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..demonstration.validation import as_time
from ..exceptions import InvalidParameterError, RobotError, UnreachableError
from .ik import IKResult, solve_ik
from .model import Robot

__all__ = ["TimedPath", "TimingError", "fit_limits"]


class TimingError(RobotError, ValueError):
    """No duration lets the path stay within the robot's limits.

    Attributes:
        kind: ``"reach"``, ``"position limit"``, ``"velocity"`` or ``"acceleration"``.
        joint: the joint's name (None for ``"reach"``).
        limit: the limit that binds: (lower, upper) [rad], or a speed [rad/s], an acceleration
            [rad/s^2] (None for ``"reach"``).
        samples: indices of the samples concerned.
    """

    def __init__(
        self,
        message: str,
        *,
        kind: str,
        joint: str | None,
        limit: float | tuple[float, float] | None,
        samples: list[int],
    ) -> None:
        super().__init__(message)
        self.kind, self.joint, self.limit, self.samples = kind, joint, limit, samples


class TimedPath(NamedTuple):
    """Result of :func:`fit_limits`.

    Attributes:
        ik: the IK solution at the new timing (its trajectory has the new time base).
        stretch: the factor applied to the path's time since its start (> 1: slower).
        duration: the new duration [s].
        limiting_joint: the joint whose limit sets the timing, or None (the path's own timing
            was kept).
        limiting_kind: ``"velocity"``, ``"acceleration"`` or None.
    """

    ik: IKResult
    stretch: float
    duration: float
    limiting_joint: str | None
    limiting_kind: str | None


def _ranges(samples: NDArray[np.int64]) -> str:
    from .ik import _ranges as ranges

    return ranges(samples)


def _diagnose(
    robot: Robot, err: UnreachableError, tol: float, solve: Callable[[], IKResult]
) -> TimingError:
    """The error for samples that stay out of tolerance however slowly the path is run.

    ``solve`` runs the same IK; it is run once more with the position limits lifted: samples
    that it then reaches need a joint beyond its limit, the others are out of reach.
    """
    idx = np.array(err.samples, dtype=np.int64)
    lower, upper = robot.lower, robot.upper
    robot.lower, robot.upper = np.full(robot.nq, -1e3), np.full(robot.nq, 1e3)
    try:
        q: NDArray[np.float64] | None = solve().trajectory.q
        still = np.zeros(idx.size, dtype=bool)
    except UnreachableError as free:
        q = None
        still = np.isin(idx, free.samples)
    finally:
        robot.lower, robot.upper = lower, upper
    if not still.all():
        where = idx[~still]
        if q is None:  # some reached, some not: say which joint for the reached ones
            q = np.array(err.configurations, dtype=float)[~still]
        else:
            q = q[where]
        over = np.maximum(q - upper, lower - q).max(axis=0)
        j = int(np.argmax(over))
        name = robot.joint_names[j]
        lo, hi = float(lower[j]), float(upper[j])
        return TimingError(
            f"no timing helps: samples {_ranges(where)} need joint {name} beyond its position "
            f"limit [{lo:.4f}, {hi:.4f}] rad (the path is in reach only with that joint "
            "outside its range)",
            kind="position limit",
            joint=name,
            limit=(lo, hi),
            samples=where.tolist(),
        )
    dist = np.array(err.distances, dtype=float)
    return TimingError(
        f"no timing helps: samples {_ranges(idx)} are out of the robot's reach (even with the "
        f"joint position limits lifted; the tool stays up to {dist.max():.4f} m from the path, "
        f"tolerance {tol:g} m)",
        kind="reach",
        joint=None,
        limit=None,
        samples=idx.tolist(),
    )


def _as_limits(value: ArrayLike | None, n: int, what: str) -> NDArray[np.float64] | None:
    if value is None:
        return None
    arr = np.broadcast_to(np.asarray(value, dtype=float), (n,)) if np.ndim(value) == 0 else None
    if arr is None:
        arr = np.asarray(value, dtype=float)
    if arr.shape != (n,) or not np.all(np.isfinite(arr)) or not np.all(arr > 0):
        raise InvalidParameterError(
            f"{what} must be one positive number or {n} (one per joint), got {value!r}"
        )
    return arr


def fit_limits(
    robot: Robot,
    t: ArrayLike,
    positions: ArrayLike,
    rotations: ArrayLike | None = None,
    *,
    task_frame: str | None = None,
    acceleration_limit: ArrayLike | None = None,
    limit_fraction: float = 0.95,
    max_duration: float | None = None,
    allow_faster: bool = False,
    position_tolerance: float = 1e-3,
    orientation_tolerance: float = 1e-2,
    max_stretch: float = 64.0,
    progress: Callable[[int, int], None] | None = None,
) -> TimedPath:
    """Solve IK along a Cartesian path at the shortest timing that the joint limits allow.

    Args:
        robot: the robot (position limits ``lower`` / ``upper``, ``velocity_limit``).
        t: the path's time stamps (T,) [s]; the new time base is ``t0 + k (t - t0)``.
        positions: TCP positions (T, 3) [m] (task frame if named, else base frame).
        rotations: TCP orientation(s), as for :func:`~toolbox.robot.solve_ik`.
        task_frame: the task frame's name, or None.
        acceleration_limit: joint acceleration limits [rad/s^2], one number or one per joint;
            None: accelerations are not limited (the robot descriptions hold none).
        limit_fraction: the fraction of each limit the timing may use, in (0, 1].
        max_duration: the longest acceptable duration [s], or None.
        allow_faster: also speed the path up when it is slower than the limits require (by
            default its own timing is the fastest one returned).
        position_tolerance: largest accepted position residual [m].
        orientation_tolerance: largest accepted orientation residual [rad].
        max_stretch: slowest trial while searching for a solvable timing (velocity clipping).
        progress: passed to each IK run.

    Returns:
        The :class:`TimedPath`.

    Raises:
        TimingError: no duration works (out of reach, a position limit, or a velocity /
            acceleration limit needing more than ``max_duration``).
        InvalidParameterError: bad shapes or parameters.
    """
    tt = as_time(t)
    if not 0.0 < limit_fraction <= 1.0:
        raise InvalidParameterError(f"limit_fraction must lie in (0, 1], got {limit_fraction!r}")
    if max_duration is not None and not (max_duration > 0 and math.isfinite(max_duration)):
        raise InvalidParameterError(f"max_duration must be finite and > 0, got {max_duration!r}")
    amax = _as_limits(acceleration_limit, robot.nq, "acceleration_limit")
    t0, span = float(tt[0]), tt - tt[0]
    k = 1.0

    def solve() -> IKResult:
        return solve_ik(
            robot, t0 + k * span, positions, rotations, task_frame=task_frame,
            position_tolerance=position_tolerance,
            orientation_tolerance=orientation_tolerance, progress=progress,
        )  # fmt: skip

    while True:  # slow down until the IK follows the path without a velocity limit clipping it
        try:
            res = solve()
            if not res.velocity_limited.any() or k >= max_stretch:
                break  # the unclipped joint path: its speeds scale exactly with 1 / k
        except UnreachableError as err:
            if k >= max_stretch or not any(err.velocity_limited):
                raise _diagnose(robot, err, position_tolerance, solve) from None
        k *= 4.0
    traj = res.trajectory
    qd = traj.qd
    need_v = np.abs(qd) / (limit_fraction * robot.velocity_limit)
    ratio, kind = float(need_v.max()), "velocity"
    _, j = np.unravel_index(int(np.argmax(need_v)), need_v.shape)
    if amax is not None:
        qdd = np.gradient(qd, traj.t, axis=0, edge_order=2 if traj.t.size > 2 else 1)
        need_a = np.sqrt(np.abs(qdd) / (limit_fraction * amax))
        if need_a.max() > ratio:
            ratio, kind = float(need_a.max()), "acceleration"
            _, j = np.unravel_index(int(np.argmax(need_a)), need_a.shape)
    stretch = k * ratio
    limiting: tuple[str | None, str | None] = (robot.joint_names[j], kind)
    if stretch <= 1.0 and not allow_faster:
        stretch, limiting = 1.0, (None, None)
    duration = float(span[-1]) * stretch
    if max_duration is not None and duration > max_duration * (1 + 1e-12):
        name = robot.joint_names[j]
        lim = float(robot.velocity_limit[j] if kind == "velocity" else amax[j])  # type: ignore[index]
        unit = "rad/s" if kind == "velocity" else "rad/s^2"
        need = need_v if kind == "velocity" else need_a
        where = np.flatnonzero(need[:, j] * k > max_duration / span[-1])
        raise TimingError(
            f"joint {name}'s {kind} limit {limit_fraction:g} x {lim:g} {unit} needs a duration "
            f"of {duration:.3f} s, more than the accepted {max_duration:g} s "
            f"(samples {_ranges(where)})",
            kind=kind,
            joint=name,
            limit=lim,
            samples=where.tolist(),
        )
    final = solve_ik(
        robot, t0 + stretch * span, positions, rotations, task_frame=task_frame,
        position_tolerance=position_tolerance,
        orientation_tolerance=orientation_tolerance, progress=progress,
    )  # fmt: skip
    return TimedPath(final, stretch, duration, *limiting)
