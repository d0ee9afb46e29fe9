"""A skill run online in MuJoCo: executor -> IK -> actuators -> measured tool -> executor.

Every control step the executor (:class:`toolbox.execution.Executor`) gives the next TCP set
point in the task frame; the IK update of :func:`toolbox.robot.solve_ik`
(:class:`toolbox.robot.ik.PoseSolver`: damped least squares, the null-space posture term of an arm
with seven joints, the joint position limits), iterated from the last commanded configuration,
maps it to joint targets; the position actuators track them
with velocity feed-forward (as :func:`toolbox.robot.check_trajectory` drives them) for the
control step; the tool's measured position, read back from MuJoCo, gives the tracking error that
slows the executor's phase (phase stopping). Events change the executor while it runs (a goal
that moves), at the control step where their time falls.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...execution import Executor
from ...robot import Scene, targets_in_base
from ...robot.ik import POSTURE_GAIN, PoseSolver

__all__ = ["ClosedLoopRun", "Event", "run_closed_loop"]

# an event: (when [s], action); ``action(executor)`` is called before the step starting then
Event = tuple[float, Callable[[Executor], None]]

#: IK updates at most for the first set point (the robot starts there) and for each later one.
FIRST_ITERATIONS, STEP_ITERATIONS = 300, 30
#: The IK iteration of a control step stops under this position [m] and orientation [rad] residual.
STOP_RESIDUAL = 1e-7


@dataclass(frozen=True, eq=False)
class ClosedLoopRun:
    """What happened in a closed-loop run; arrays over the N control steps.

    Attributes:
        t: the end time of each control step (N,) [s].
        set_points: the executor's TCP set points in the task frame (N, 3) [m].
        set_velocity: their velocity, the executor's (N, 3) [m/s].
        set_acceleration: their acceleration, the executor's (N, 3) [m/s^2].
        tool: the TCP measured in MuJoCo, task frame (N, 3) [m].
        q: the commanded joint positions (N, nq) [rad].
        phase: the executor's phase after each step (N,).
        dt: the control step [s].
    """

    t: NDArray[np.float64]
    set_points: NDArray[np.float64]
    set_velocity: NDArray[np.float64]
    set_acceleration: NDArray[np.float64]
    tool: NDArray[np.float64]
    q: NDArray[np.float64]
    phase: NDArray[np.float64]
    dt: float

    @property
    def tracking_error(self) -> float:
        """Largest distance between set point and measured TCP [m]."""
        return float(np.linalg.norm(self.set_points - self.tool, axis=1).max())

    @property
    def largest_position_step(self) -> float:
        """Largest change of a set point coordinate in one control step [m]."""
        return float(np.abs(np.diff(self.set_points, axis=0)).max())

    @property
    def velocity_jump_ratio(self) -> float:
        """Largest velocity change per step over ``dt`` times the largest acceleration.

        At most 1: no jump (the velocity changes by no more than the acceleration allows); over
        the coordinates that move (largest acceleration above 1e-9 m/s^2).
        """
        dv = np.abs(np.diff(self.set_velocity, axis=0)).max(axis=0)
        a = np.abs(self.set_acceleration).max(axis=0)
        moving = a > 1e-9  # a coordinate that stays put has rounding noise only
        return float((dv[moving] / (a[moving] * self.dt)).max()) if moving.any() else 0.0


def run_closed_loop(
    scene: Scene,
    executor: Executor,
    *,
    task_frame: str,
    rotation: NDArray[np.float64],
    duration: float | None = None,
    settle: float = 1.0,
    dt: float = 0.004,
    events: Sequence[Event] = (),
    offset: ArrayLike = (0.0, 0.0, 0.0),
    axes: Sequence[str] = ("x", "y", "z"),
    phase_stopping: bool = True,
    posture_gain: float = POSTURE_GAIN,
) -> ClosedLoopRun:
    """Run ``executor`` on the robot of ``scene`` for ``duration`` [s] in closed loop.

    Args:
        scene: the robot in its scene (reset to the executor's start).
        executor: the executor; its columns among ``axes`` plus ``offset`` are the TCP
            position in the task frame (a missing ``z`` column is 0).
        task_frame: the task frame's name.
        rotation: the tool orientation in the task frame (3, 3), held.
        duration: how long to run [s]; None: until the executor is done, then ``settle``
            seconds more (at most five times the executor's duration in all).
        settle: see ``duration`` [s].
        dt: the control step [s], a multiple of MuJoCo's time step.
        events: ``(when, action)`` pairs: ``action(executor)`` is called before the control
            step that starts at ``when`` [s].
        offset: added to the executor's position (3,) [m] (``(0, 0, -depth)`` presses a tool
            into a surface; a gripper holds a box half its height above the box's centre).
        axes: the executor's columns for x, y, z (z may be absent).
        phase_stopping: feed the measured tracking error back to the executor's phase.
        posture_gain: the IK's null-space posture gain for an arm of seven joints (towards the
            task frame's home, as :func:`toolbox.robot.solve_ik`), in [0, 1); 0 turns it off.

    Returns:
        The :class:`ClosedLoopRun`.

    Raises:
        InvalidParameterError: a posture gain outside [0, 1).
    """
    robot = scene.robot
    frame = robot.task_frame(task_frame)
    R0, p0_frame = frame.rotation, frame.translation
    cols = [executor.names.index(a) if a in executor.names else -1 for a in axes]

    shift = np.asarray(offset, dtype=float).reshape(3)

    def task_point(y: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.array([y[c] if c >= 0 else 0.0 for c in cols]) + shift

    def measured() -> NDArray[np.float64]:
        return R0.T @ (scene.data.site_xpos[scene.tcp_site] - p0_frame)

    solver = PoseSolver(robot, robot.start_configuration(task_frame), posture_gain=posture_gain)

    def ik(target: NDArray[np.float64], q_start: NDArray[np.float64]) -> NDArray[np.float64]:
        p_base, R_base = targets_in_base(robot, target[None, :], rotation, task_frame=task_frame)
        first = k_step == 0  # a redundant arm settles in its posture before it starts
        return solver.solve(
            q_start,
            p_base[0],
            R_base[0],
            max_iterations=FIRST_ITERATIONS if first else STEP_ITERATIONS,
            position_tolerance=STOP_RESIDUAL,
            orientation_tolerance=STOP_RESIDUAL,
            settle=first,
        ).q

    m, d = scene.model, scene.data
    sub = max(1, round(dt / float(m.opt.timestep)))
    target = task_point(executor.position)
    k_step = 0
    q_cmd = ik(target, robot.start_configuration(task_frame))
    scene.reset(q_cmd)
    ai = scene.actuator_index
    gain = scene.kv / scene.kp
    limit = 5.0 * executor.duration + settle if duration is None else duration
    n = int(np.ceil(limit / dt - 1e-9))
    stop_at = n
    pending = sorted(events, key=lambda e: e[0])
    T, P, V, A, M, Q, F = (
        np.empty(n), np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3)),
        np.empty((n, 3)), np.empty((n, robot.nq)), np.empty(n),
    )  # fmt: skip
    vel_cols = [c for c in cols if c >= 0]
    out_cols = [i for i, c in enumerate(cols) if c >= 0]
    for k in range(n):
        if k >= stop_at:
            break
        k_step = k + 1
        while pending and pending[0][0] <= k * dt + 1e-9:
            pending.pop(0)[1](executor)
        error = float(np.linalg.norm(target - measured())) if phase_stopping else None
        target = task_point(executor.step(dt, error=error))
        q_new = ik(target, q_cmd)
        d.ctrl[ai] = q_new + gain * (q_new - q_cmd) / dt
        for _ in range(sub):
            mujoco.mj_step(m, d)
        q_cmd = q_new
        T[k], P[k], M[k], Q[k], F[k] = (k + 1) * dt, target, measured(), q_new, executor.phase
        V[k] = A[k] = 0.0
        V[k, out_cols] = executor.velocity[vel_cols]
        A[k, out_cols] = executor.acceleration[vel_cols]
        if duration is None and stop_at == n and executor.done:
            stop_at = min(n, k + 1 + int(np.ceil(settle / dt - 1e-9)))
    k = min(n, stop_at)
    return ClosedLoopRun(T[:k], P[:k], V[:k], A[:k], M[:k], Q[:k], F[:k], dt)
