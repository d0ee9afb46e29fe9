r"""Inverse kinematics along a Cartesian path: damped least squares on Pinocchio frame Jacobians.

Each sample k is solved from the previous solution (the first from the home configuration), so the
solution stays on one branch. One iteration is

.. math::

    e = \begin{bmatrix} p^* - p(q) \\ \log(R^* R(q)^\top) \end{bmatrix}, \qquad
    \Delta q = J^\top (J J^\top + \lambda^2 I)^{-1} e,

with :math:`J` the TCP Jacobian in the base-aligned frame (``LOCAL_WORLD_ALIGNED``). An arm with
more joints than the pose has coordinates (the 7-joint Panda and xArm7) has a null space: joint
motions that leave the tool where it is. Damped least squares alone lets the arm drift along it
from sample to sample, until it sweeps through a poorly conditioned configuration where a small
tool motion needs fast joints. For such an arm each update also pulls the joints towards a
posture :math:`q_0` (the task frame's home) within the null space,

.. math::

    \Delta q = z + J^\top (J J^\top + \lambda^2 I)^{-1} (e - J z), \qquad
    z = \kappa\,(q_0 - q),

which is the damped null-space projection :math:`(I - J^\top (J J^\top + \lambda^2 I)^{-1} J)\,z`
added to the step above. Every sample then takes at least one update, and the first one is
iterated until the arm is still (it starts the path in the posture's part of the null space).
The posture gain :math:`\kappa` is ``posture_gain``; an arm of six joints or fewer is solved
without it, exactly as before.

The new configuration is clipped to the joint position limits and, from the second sample on, to
the velocity limits at the trajectory's timing,
:math:`|q_k - q_{k-1}| \le \dot q_{max} (t_k - t_{k-1})`, which also rules out branch flips.
Samples whose residual stays above tolerance are unreachable.

The iteration towards one target (the updates above, the posture step, the clip and the stop test)
is :class:`PoseSolver`; :func:`solve_ik` runs it once per sample of a path, and the online closed
loop (:mod:`toolbox.experiments.online.closed_loop`) once per control step.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import lapack

from ..demonstration.validation import as_signal, as_time
from ..exceptions import InvalidParameterError, UnreachableError
from .model import Robot
from .trajectory import JointTrajectory

__all__ = ["POSTURE_GAIN", "IKResult", "PoseSolution", "PoseSolver", "solve_ik", "targets_in_base"]

#: Default share of the posture error a redundant arm's update takes in the null space.
POSTURE_GAIN = 0.05
#: Coordinates of a pose target (position and orientation): an arm with more joints is redundant.
POSE_DIMENSIONS = 6
#: A redundant arm's first sample is solved until its update moves no joint by more [rad].
SETTLED_STEP = 1e-7
# Pinocchio's kinematics, looked up once (the IK loop calls them per update)
_FK, _PLACE, _JACOBIAN, _LOG3 = (
    pin.forwardKinematics,
    pin.updateFramePlacement,
    pin.computeFrameJacobian,
    pin.log3,
)
_LWA = pin.LOCAL_WORLD_ALIGNED


class IKResult(NamedTuple):
    """Result of :func:`solve_ik`.

    Attributes:
        trajectory: the joint trajectory (T, nq) on the Cartesian path's time base.
        position_error: per-sample TCP position residual (T,) [m].
        orientation_error: per-sample TCP orientation residual (T,) [rad].
        iterations: per-sample number of DLS updates (T,).
        velocity_limited: per-sample flag (T,): the velocity limit clipped the step.
        target_positions: the targets in the base frame (T, 3) [m].
        target_rotations: the target orientations in the base frame (T, 3, 3).
    """

    trajectory: JointTrajectory
    position_error: NDArray[np.float64]
    orientation_error: NDArray[np.float64]
    iterations: NDArray[np.int64]
    velocity_limited: NDArray[np.bool_]
    target_positions: NDArray[np.float64]
    target_rotations: NDArray[np.float64]


def targets_in_base(
    robot: Robot,
    positions: ArrayLike,
    rotations: ArrayLike | None = None,
    *,
    task_frame: str | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Express TCP targets in the base frame.

    Args:
        robot: the robot.
        positions: TCP positions (T, 3) [m], in the task frame if one is named, else the base frame.
        rotations: TCP orientations, one (3, 3) held fixed or one per sample (T, 3, 3), in the same
            frame; ``None``: the task frame's tool orientation (or the home TCP orientation).
        task_frame: name of a task frame of the robot's configuration, or ``None``.

    Returns:
        Positions (T, 3) [m] and rotations (T, 3, 3) in the base frame.
    """
    P = as_signal(positions, np.shape(positions)[0] if np.ndim(positions) else 0, what="positions")
    if P.shape[1] != 3:
        raise InvalidParameterError(f"positions must have shape (T, 3) (x, y, z), got {P.shape}")
    frame = pin.SE3.Identity() if task_frame is None else robot.task_frame(task_frame)
    if rotations is None:
        R = np.broadcast_to(robot.tool_rotation(task_frame), (P.shape[0], 3, 3))
    else:
        R = np.asarray(rotations, dtype=float)
        if R.shape == (3, 3):
            R = np.broadcast_to(R, (P.shape[0], 3, 3))
        if R.shape != (P.shape[0], 3, 3) or not np.all(np.isfinite(R)):
            raise InvalidParameterError(
                f"rotations must be finite, shape (3, 3) or ({P.shape[0]}, 3, 3), got {R.shape}"
            )
        if np.abs(np.einsum("tij,tkj->tik", R, R) - np.eye(3)).max() > 1e-6:
            raise InvalidParameterError("rotations must be orthonormal matrices")
        R = frame.rotation @ R
    P = P @ frame.rotation.T + frame.translation
    return np.ascontiguousarray(P), np.ascontiguousarray(R)


class PoseSolution(NamedTuple):
    """Result of :meth:`PoseSolver.solve`: the configuration reached and its residual.

    Attributes:
        q: the configuration (nq,) [rad], inside the bounds the updates were clipped to.
        position_error: the TCP position residual at ``q`` [m].
        orientation_error: the TCP orientation residual at ``q`` [rad].
        iterations: the number of updates taken.
        velocity_limited: an update left the velocity window (``previous +- max_step``) and was
            clipped to it.
    """

    q: NDArray[np.float64]
    position_error: float
    orientation_error: float
    iterations: int
    velocity_limited: bool


class PoseSolver:
    """Damped least squares towards one TCP pose, with the posture step of a redundant arm.

    The update of the module docstring: a damped least-squares step on the pose error, plus for
    an arm of more than six joints the posture step towards ``posture`` in the damped null space;
    each update is clipped to the joint position limits (and to a velocity window when one is
    given). :func:`solve_ik` calls :meth:`solve` once per sample of a path, the online closed loop
    once per control step.

    Args:
        robot: the robot (its TCP frame is the tool's when a tool is mounted).
        posture: configuration q0 (nq,) [rad] the null-space term pulls towards.
        damping: the damping lambda [m, rad], > 0.
        posture_gain: the share kappa of the posture error taken per update, in [0, 1); 0 turns
            the null-space term off. Ignored for an arm of six joints or fewer.

    Attributes:
        redundant: the posture step is taken (more than six joints and a positive gain).

    Raises:
        InvalidParameterError: a damping that is not > 0, a posture gain outside [0, 1), or a
            posture that is not nq finite joint angles.
    """

    def __init__(
        self,
        robot: Robot,
        posture: ArrayLike,
        *,
        damping: float = 1e-3,
        posture_gain: float = POSTURE_GAIN,
    ) -> None:
        if not damping > 0:
            raise InvalidParameterError(f"damping must be > 0, got {damping}")
        if not 0.0 <= posture_gain < 1.0:
            raise InvalidParameterError(f"posture_gain must lie in [0, 1), got {posture_gain!r}")
        q0 = np.array(posture, dtype=float)
        if q0.shape != (robot.nq,) or not np.all(np.isfinite(q0)):
            raise InvalidParameterError(
                f"posture must be {robot.nq} finite joint angles, got {q0.shape}"
            )
        self.robot = robot
        self.posture = q0
        self.posture_gain = float(posture_gain)
        self.redundant = robot.nq > POSE_DIMENSIONS and posture_gain > 0
        # what every solve reads, in one tuple: solve_ik calls it once per sample
        self._fixed = (
            robot.model, robot.data, robot.tcp_id, robot.lower, robot.upper,
            damping**2 * np.eye(6), self.redundant, self.posture_gain, q0,
        )  # fmt: skip

    def solve(
        self,
        q: NDArray[np.float64],
        position: NDArray[np.float64],
        rotation: NDArray[np.float64],
        *,
        max_iterations: int,
        position_tolerance: float,
        orientation_tolerance: float,
        previous: NDArray[np.float64] | None = None,
        max_step: NDArray[np.float64] | None = None,
        settle: bool = False,
    ) -> PoseSolution:
        """Iterate the update from ``q`` towards the TCP pose (position, rotation), base frame.

        The iteration stops when the residual is below both tolerances (for a redundant arm
        after one update at least, and with ``settle`` once an update moves no joint by more
        than ``SETTLED_STEP``), or after ``max_iterations`` updates.

        Args:
            q: the configuration to start from (nq,) [rad] (clipped into the velocity window
                first when one is given).
            position: the TCP position (3,) [m], base frame.
            rotation: the TCP orientation (3, 3), base frame.
            max_iterations: updates at most, >= 1.
            position_tolerance: the position residual the iteration stops under [m].
            orientation_tolerance: the orientation residual the iteration stops under [rad].
            previous: the configuration the velocity window is centred on (nq,) [rad], or
                ``None`` for the joint position limits only.
            max_step: the window's half width per joint (nq,) [rad] (velocity limit x time
                step); with ``previous``.
            settle: a redundant arm iterates until still (a path's first sample).

        Returns:
            The :class:`PoseSolution`.
        """
        # the lean loop: numpy ufuncs and LAPACK directly (np.clip and np.linalg.solve cost 5x more)
        model, data, fid, lo, hi, lam, redundant, gain, q0 = self._fixed
        maximum, minimum, dposv = np.maximum, np.minimum, lapack.dposv
        fk, place, jacobian, log3 = _FK, _PLACE, _JACOBIAN, _LOG3
        tol_p2, tol_r2 = position_tolerance**2, orientation_tolerance**2
        windowed = previous is not None and max_step is not None
        if previous is not None and max_step is not None:
            w_lo, w_hi = previous - max_step, previous + max_step
            lo, hi = maximum(lo, w_lo), minimum(hi, w_hi)
            q = minimum(maximum(q, lo), hi)
        limited = False
        it, settled = 0, not redundant  # redundant: >= 1 update (and with settle until still)
        while True:
            fk(model, data, q)
            oMf = place(model, data, fid)
            ep = position - oMf.translation
            er = log3(rotation @ oMf.rotation.T)
            ep2, er2 = ep @ ep, er @ er
            if (ep2 < tol_p2 and er2 < tol_r2 and settled) or it == max_iterations:
                break
            J = jacobian(model, data, q, fid, _LWA)
            e = np.concatenate((ep, er))
            if redundant:  # the posture step z, projected on the null space (module docstring)
                z = gain * (q0 - q)
                q_new = q + z + J.T @ dposv(J @ J.T + lam, e - J @ z)[1]
            else:
                q_new = q + J.T @ dposv(J @ J.T + lam, e)[1]
            q_clipped = minimum(maximum(q_new, lo), hi)
            settled = not redundant or not settle or abs(q_clipped - q).max() < SETTLED_STEP
            q = q_clipped
            if windowed and not limited:
                limited = bool(((q_new < w_lo) | (q_new > w_hi)).any())
            it += 1
        return PoseSolution(q, math.sqrt(ep2), math.sqrt(er2), it, limited)


def _limits_hit(
    robot: Robot,
    Q: NDArray[np.float64],
    steps: NDArray[np.float64],
    bad: NDArray[np.intp],
) -> str:
    """Which joints sit on a position or velocity limit at the unreachable samples, in words.

    Args:
        robot: the robot.
        Q: the IK configurations (T, nq) [rad].
        steps: the largest step of each joint at each sample (T, nq) [rad] (velocity limit x dt).
        bad: the unreachable samples.

    Returns:
        ``"; joints at a limit there: <joint> at its upper position limit 3.14 rad (120
        samples), ..."``, or ``""`` when no joint is at a limit.
    """
    tol = 1e-6
    Qb = Q[bad]
    dq = np.abs(np.diff(Q, axis=0, prepend=Q[:1]))[bad]
    moving = steps[bad] > 0
    found = []
    for j, name in enumerate(robot.joint_names):
        lo, hi = float(robot.lower[j]), float(robot.upper[j])
        for count, what in (
            (int(np.count_nonzero(Qb[:, j] <= lo + tol)), f"lower position limit {lo:.3g} rad"),
            (int(np.count_nonzero(Qb[:, j] >= hi - tol)), f"upper position limit {hi:.3g} rad"),
            (
                int(np.count_nonzero(moving[:, j] & (dq[:, j] >= steps[bad][:, j] - tol))),
                f"velocity limit {float(robot.velocity_limit[j]):.3g} rad/s",
            ),
        ):
            if count:
                found.append((count, f"{name} at its {what} ({count} samples)"))
    if not found:
        return ""
    found.sort(key=lambda c: -c[0])
    return "; joints at a limit there: " + ", ".join(text for _, text in found[:4])


def _ranges(indices: NDArray[np.int64]) -> str:
    parts, start = [], 0
    for k in range(1, indices.size + 1):
        if k == indices.size or indices[k] != indices[k - 1] + 1:
            a, b = indices[start], indices[k - 1]
            parts.append(f"{a}" if a == b else f"{a}-{b}")
            start = k
    return ", ".join(parts[:8]) + (", ..." if len(parts) > 8 else "")


def solve_ik(
    robot: Robot,
    t: ArrayLike,
    positions: ArrayLike,
    rotations: ArrayLike | None = None,
    *,
    task_frame: str | None = None,
    q_start: ArrayLike | None = None,
    damping: float = 1e-3,
    max_iterations: int = 20,
    first_iterations: int = 300,
    position_tolerance: float = 1e-3,
    orientation_tolerance: float = 1e-2,
    posture: ArrayLike | None = None,
    posture_gain: float = POSTURE_GAIN,
    progress: Callable[[int, int], None] | None = None,
) -> IKResult:
    """Joint trajectory whose TCP follows a Cartesian path (see the module docstring).

    Args:
        robot: the robot (its TCP frame is the tool's when a tool is mounted).
        t: time stamps (T,) [s].
        positions: TCP positions (T, 3) [m] (task frame if named, else base frame).
        rotations: TCP orientation(s); see :func:`targets_in_base`.
        task_frame: task frame name of the robot's configuration, or ``None``.
        q_start: configuration to start from (nq,) [rad]; default the task frame's or robot's home.
        damping: DLS damping lambda [m, rad].
        max_iterations: DLS updates per sample at most (from the second sample on).
        first_iterations: DLS updates at most for the first sample (reached from the start
            configuration without velocity limit: the robot is assumed to move there first).
        position_tolerance: largest accepted position residual [m].
        orientation_tolerance: largest accepted orientation residual [rad].
        posture: configuration (nq,) [rad] the null-space term pulls towards (a redundant arm
            only, see the module docstring); default the task frame's or robot's home.
        posture_gain: the share kappa of the posture error taken per update, in [0, 1); 0 turns
            the null-space term off. Ignored for an arm of six joints or fewer.
        progress: called as ``progress(done, total)`` every 1,000 samples and at the end.

    Returns:
        The :class:`IKResult`.

    Raises:
        UnreachableError: some samples stay farther than the tolerances (lists the samples and their
            distances [m]; nothing is returned).
        InvalidParameterError: bad shapes or parameters.
    """
    tt = as_time(t)
    if np.shape(positions)[:1] != tt.shape:
        raise InvalidParameterError(f"positions must have {tt.size} rows (one per time stamp)")
    P, R = targets_in_base(robot, positions, rotations, task_frame=task_frame)
    positive = {
        "damping": damping,
        "position_tolerance": position_tolerance,
        "orientation_tolerance": orientation_tolerance,
    }
    for name, v in positive.items():
        if not v > 0:
            raise InvalidParameterError(f"{name} must be > 0, got {v}")
    if max_iterations < 1 or first_iterations < 1:
        raise InvalidParameterError(
            f"max_iterations and first_iterations must be >= 1, got {max_iterations}, "
            f"{first_iterations}"
        )
    q = (
        robot.start_configuration(task_frame)
        if q_start is None
        else np.asarray(q_start, float).copy()
    )
    if q.shape != (robot.nq,) or not np.all(np.isfinite(q)):
        raise InvalidParameterError(
            f"q_start must be {robot.nq} finite joint angles, got {q.shape}"
        )
    solver = PoseSolver(
        robot,
        robot.start_configuration(task_frame) if posture is None else posture,
        damping=damping,
        posture_gain=posture_gain,
    )
    n = tt.size
    # the iteration stops 1000x under the accepted residual
    stop_p, stop_r = 1e-3 * position_tolerance, 1e-3 * orientation_tolerance
    Q = np.empty((n, robot.nq))
    perr, rerr = np.empty(n), np.empty(n)
    iters = np.zeros(n, dtype=np.int64)
    vlim = np.zeros(n, dtype=bool)
    steps = np.vstack([np.zeros(robot.nq), robot.velocity_limit * np.diff(tt)[:, None]])  # (n, nq)
    solve = solver.solve
    q_prev = q.copy()
    dq_prev = np.zeros(robot.nq)
    for k in range(n):
        if k:  # from the constant-velocity prediction, inside the velocity window
            q, perr[k], rerr[k], iters[k], vlim[k] = solve(
                q_prev + dq_prev,
                P[k],
                R[k],
                max_iterations=max_iterations,
                position_tolerance=stop_p,
                orientation_tolerance=stop_r,
                previous=q_prev,
                max_step=steps[k],
            )
            dq_prev = q - q_prev
        else:  # reached from the start configuration without velocity limit
            q, perr[k], rerr[k], iters[k], _ = solve(
                q,
                P[k],
                R[k],
                max_iterations=first_iterations,
                position_tolerance=stop_p,
                orientation_tolerance=stop_r,
                settle=True,
            )
        Q[k] = q
        q_prev = q
        if progress is not None and ((k + 1) % 1000 == 0 or k == n - 1):
            progress(k + 1, n)
    bad = np.flatnonzero((perr > position_tolerance) | (rerr > orientation_tolerance))
    if bad.size:
        limited = int(np.count_nonzero(vlim[bad]))
        raise UnreachableError(
            f"{bad.size} of {n} samples are out of reach "
            f"(position residual > {position_tolerance:g} m "
            f"or orientation residual > {orientation_tolerance:g} rad): samples {_ranges(bad)}; "
            f"largest distance {perr[bad].max():.4f} m, largest angle {rerr[bad].max():.4f} rad"
            + (f"; {limited} of them limited by the joint velocity limits" if limited else "")
            + _limits_hit(robot, Q, steps, bad),
            samples=bad.tolist(),
            distances=perr[bad].tolist(),
            configurations=Q[bad].tolist(),
            velocity_limited=vlim[bad].tolist(),
        )
    trajectory = JointTrajectory(tt, Q, robot.joint_names)
    return IKResult(trajectory, perr, rerr, iters, vlim, P, R)
