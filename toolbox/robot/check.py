"""Check a joint trajectory in MuJoCo: track it with position actuators and report what happened.

The report gives the tracking error, joint position and velocity limit violations (of the command
and of the simulated motion), collisions (robot contacts that the scene does not allow: the eraser
on the board and the gripper on a box are allowed), the tool path against the Cartesian target and,
per simulation step, the TCP pose and whether the tool touches the scene (the eraser on the board).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidParameterError
from .exceptions import SceneError
from .report import CheckReport, Collision, GraspEvent
from .scene import Scene
from .trajectory import JointTrajectory

__all__ = ["check_trajectory"]


def _interp(
    t_new: NDArray[np.float64], t: NDArray[np.float64], y: NDArray[np.float64]
) -> NDArray[np.float64]:
    return np.stack([np.interp(t_new, t, y[:, j]) for j in range(y.shape[1])], axis=1)


#: MuJoCo's warnings that mean the simulation broke down (it then resets the state silently).
_BROKEN = ("mjWARN_BADQACC", "mjWARN_BADQVEL", "mjWARN_BADQPOS", "mjWARN_BADCTRL")


def _divergence(
    m: mujoco.MjModel,
    d: mujoco.MjData,
    t: NDArray[np.float64],
    QP: NDArray[np.float64],
    QV: NDArray[np.float64],
    SP: NDArray[np.float64],
) -> str | None:
    """Why the simulated state cannot be trusted (NaN, inf, MuJoCo's instability warnings), or None.

    A diverged simulation never passes: every check after it would compare NaN, which is false.
    """
    bad = ~(
        np.isfinite(QP).all(axis=1) & np.isfinite(QV).all(axis=1) & np.isfinite(SP).all(axis=(1, 2))
    )
    if bad.any():
        k = int(np.argmax(bad))
        return (
            f"the simulation diverged: the state is not finite from t = {t[k]:.3f} s "
            "(check the robot configuration's physical parameters)"
        )
    for name in _BROKEN:
        warning = d.warning[int(getattr(mujoco.mjtWarning, name))]
        if warning.number > 0:
            return (
                f"the simulation became unstable ({warning.number} MuJoCo warning(s) "
                f"{name[7:]}, at step {warning.lastinfo}); check the robot configuration's "
                "physical parameters"
            )
    return None


def check_trajectory(
    scene: Scene,
    trajectory: JointTrajectory,
    *,
    target_positions: ArrayLike | None = None,
    target_rotations: ArrayLike | None = None,
    grasps: Sequence[GraspEvent] = (),
    tracking_tolerance: float = 0.02,
    path_tolerance: float = 0.005,
    orientation_tolerance: float = 0.0872664626,
    penetration_tolerance: float = 1e-4,
    max_press_depth: float = 0.005,
    touch_distance: float = 0.002,
    velocity_margin: float = 1.01,
    n_frames: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> CheckReport:
    """Simulate ``trajectory`` in ``scene`` and report (see the module docstring).

    Args:
        scene: the robot in its scene (:class:`Scene`); reset to the trajectory's first sample and
            velocity, with the boxes where :meth:`Scene.place_box` put them (else the scene file's).
        trajectory: joint trajectory; its joint names must be the robot's (any order).
        target_positions: Cartesian TCP target in the base frame, (T, 3) on the trajectory's time
            base [m] (e.g. :attr:`IKResult.target_positions`), or ``None``.
        target_rotations: Cartesian TCP target orientations in the base frame, (T, 3, 3) on the
            trajectory's time base (e.g. :attr:`IKResult.target_rotations`), or ``None``.
        grasps: weld / release events (a box's grasp schedule).
        tracking_tolerance: largest accepted joint tracking error [rad].
        path_tolerance: largest accepted TCP distance from the target [m].
        orientation_tolerance: largest accepted TCP rotation from the target orientation [rad]
            (default 5 degrees).
        penetration_tolerance: contacts deeper than this count as collisions [m].
        max_press_depth: allowed tool contacts (the eraser on the board) deeper than this fail [m].
        touch_distance: an allowed tool contact closer than this counts as touching [m].
        velocity_margin: speeds above ``margin * limit`` are violations.
        n_frames: number of evenly spaced full states to keep in ``frames`` (for rendering).
        progress: called as ``progress(step, n_steps)`` every 1,000 steps.

    Returns:
        The :class:`CheckReport`.

    Raises:
        TrajectoryFileError: the joint names are not the robot's.
        SceneError: a grasp event names an unknown box or lies outside the trajectory.
    """
    robot = scene.robot
    traj = trajectory.reorder(robot.joint_names)
    m, d = scene.model, scene.data
    dt = float(m.opt.timestep)
    n = int(np.floor(traj.duration / dt + 1e-9)) + 1
    t = traj.t[0] + dt * np.arange(n)
    q_cmd = _interp(t, traj.t, traj.q)
    qd_cmd = _interp(t, traj.t, traj.qd)
    ctrl = q_cmd + (scene.kv / scene.kp) * qd_cmd  # position target with velocity feed-forward
    events = sorted(grasps, key=lambda e: e.time)
    for ev in events:
        if not traj.t[0] <= ev.time <= traj.t[-1]:
            raise SceneError(
                f"grasp event at t = {ev.time} s is outside the trajectory "
                f"[{traj.t[0]}, {traj.t[-1]}] s"
            )
        scene._box(ev.box)
    event_steps = [round((ev.time - traj.t[0]) / dt) for ev in events]
    if not 0 <= n_frames <= n:
        raise InvalidParameterError(f"n_frames must be in [0, {n}], got {n_frames}")
    frame_steps = (
        set(np.linspace(0, n - 1, n_frames).round().astype(int).tolist()) if n_frames else set()
    )

    scene.reset(traj.q[0])
    d.qvel[scene.dof_index] = qd_cmd[0]  # already moving along the trajectory: no start transient
    bad_pair = scene.allowed_pairs()
    tool_pair = np.zeros_like(bad_pair)
    if scene.tool_geom >= 0:
        tool_pair[scene.tool_geom, :] = ~bad_pair[scene.tool_geom, :]
        tool_pair[:, scene.tool_geom] = ~bad_pair[:, scene.tool_geom]
    qi, di, ai = scene.qpos_index, scene.dof_index, scene.actuator_index
    C = np.tile(d.ctrl, (n, 1))  # full control rows: locked joints keep their targets
    C[:, ai] = ctrl
    QP, QV = np.empty((n, m.nq)), np.empty((n, m.nv))
    SP, SM = np.empty((n, m.nsite, 3)), np.empty((n, m.nsite, 9))
    contacts: list[tuple[int, NDArray[np.int32], NDArray[np.float64]]] = []
    frames: list[NDArray[np.float64]] = []
    qpos, qvel, dctrl, sxpos, sxmat = d.qpos, d.qvel, d.ctrl, d.site_xpos, d.site_xmat
    ev_i, n_events = 0, len(events)
    next_event = event_steps[0] if events else n
    next_frame = min(frame_steps) if frame_steps else n
    step = mujoco.mj_step
    chunk = 1000 if progress is not None else n
    wall = time.perf_counter()
    for k in range(n):  # the lean loop: copies only; contacts are classified afterwards
        if k >= next_event:
            while ev_i < n_events and event_steps[ev_i] <= k:
                scene.set_grasp(events[ev_i].box, events[ev_i].attach)
                ev_i += 1
            next_event = event_steps[ev_i] if ev_i < n_events else n
        QP[k], QV[k], SP[k], SM[k] = qpos, qvel, sxpos, sxmat
        if d.ncon:
            contacts.append((k, d.contact.geom.copy(), d.contact.dist.copy()))
        if k == next_frame:
            frames.append(qpos.copy())
            later = [f for f in frame_steps if f > k]
            next_frame = min(later) if later else n
        dctrl[:] = C[k]
        step(m, d)
        if (k + 1) % chunk == 0 or k == n - 1:
            if progress is not None:
                progress(k + 1, n)
    wall = time.perf_counter() - wall
    diverged = _divergence(m, d, t, QP, QV, SP)
    Q, QD = QP[:, qi], QV[:, di]
    site, face = scene.tcp_site, scene.tool_face_site
    P, R = SP[:, site], SM[:, site].reshape(n, 3, 3)
    PF, RF = SP[:, face], SM[:, face].reshape(n, 3, 3)
    in_contact = np.zeros(n, dtype=bool)
    hits: dict[tuple[int, int], list[float]] = {}
    press = 0.0
    if contacts:
        ks = np.concatenate([np.full(len(c[2]), c[0]) for c in contacts])
        geom = np.concatenate([c[1] for c in contacts])
        dist = np.concatenate([c[2] for c in contacts])
        g1, g2 = geom[:, 0], geom[:, 1]
        pressed = tool_pair[g1, g2]
        in_contact[ks[pressed]] = True
        press = max(0.0, -float(dist[pressed].min())) if pressed.any() else 0.0
        deep = np.flatnonzero(bad_pair[g1, g2] & (dist < -penetration_tolerance))
        lo_g, hi_g = np.minimum(g1, g2), np.maximum(g1, g2)
        for a, b in sorted({(int(lo_g[j]), int(hi_g[j])) for j in deep}):
            sel = deep[(lo_g[deep] == a) & (hi_g[deep] == b)]
            hits[(a, b)] = [t[ks[sel[0]]], float(np.unique(ks[sel]).size), -float(dist[sel].min())]

    lo, hi, vmax = robot.lower, robot.upper, robot.velocity_limit * velocity_margin
    tracking = float(np.abs(Q - q_cmd).max())
    pos_viol = int(
        np.count_nonzero(
            np.any((q_cmd < lo) | (q_cmd > hi) | (Q < lo - 1e-3) | (Q > hi + 1e-3), axis=1)
        )
    )
    vel_viol = int(np.count_nonzero(np.any((np.abs(qd_cmd) > vmax) | (np.abs(QD) > vmax), axis=1)))
    names = [m.geom(g).name or m.body(m.geom_bodyid[g]).name for g in range(m.ngeom)]
    collisions = tuple(
        Collision(names[a], names[b], float(v[0]), int(v[1]), float(v[2]))
        for (a, b), v in sorted(hits.items())
    )
    path_error = float("nan")
    if target_positions is not None:
        target = np.asarray(target_positions, dtype=float)
        if target.shape != (traj.t.size, 3):
            raise InvalidParameterError(
                f"target_positions must have shape ({traj.t.size}, 3), got {target.shape}"
            )
        path_error = float(np.linalg.norm(P - _interp(t, traj.t, target), axis=1).max())
    orientation_error = float("nan")
    if target_rotations is not None:
        from .transforms import rotation_angle

        goal = np.asarray(target_rotations, dtype=float)
        if goal.shape != (traj.t.size, 3, 3) or not np.all(np.isfinite(goal)):
            raise InvalidParameterError(
                f"target_rotations must be finite, shape ({traj.t.size}, 3, 3), got {goal.shape}"
            )
        nearest = np.clip(np.searchsorted(traj.t, t - 0.5 * dt), 0, traj.t.size - 1)
        orientation_error = float(rotation_angle(R, goal[nearest]).max())
    tilt = float("nan")
    if scene.scene is not None:
        normal = robot.task_frame(scene.scene.task_frame).rotation[:, 2]
        cos = np.clip(np.abs(RF[:, :, 2] @ normal), 0.0, 1.0)
        tilt = float(np.arccos(cos).max())
    reasons = [] if diverged is None else [diverged]
    if not tracking <= tracking_tolerance:  # NaN fails too
        reasons.append(f"tracking error {tracking:.3g} rad > {tracking_tolerance:g} rad")
    if pos_viol:
        reasons.append(f"joint position limits violated in {pos_viol} steps")
    if vel_viol:
        reasons.append(f"joint velocity limits violated in {vel_viol} steps")
    for c in collisions:
        reasons.append(
            f"collision {c.geom1} <-> {c.geom2} at t = {c.first_time:.3f} s "
            f"({c.depth * 1e3:.1f} mm deep)"
        )
    if not press <= max_press_depth:
        reasons.append(
            f"the tool pressed {press * 1e3:.1f} mm into the scene > {max_press_depth * 1e3:g} mm"
        )
    if target_positions is not None and not path_error <= path_tolerance:
        reasons.append(
            f"tool path {path_error * 1e3:.2f} mm from the target > {path_tolerance * 1e3:g} mm"
        )
    if orientation_error > orientation_tolerance:
        reasons.append(
            f"tool orientation {np.degrees(orientation_error):.2f} deg from the target > "
            f"{np.degrees(orientation_tolerance):g} deg"
        )
    boxes = {b: scene.box_position(b) for b in scene.box_names}
    touching = in_contact.copy()
    if scene.scene is not None and scene.tool_geom >= 0:
        frame = robot.task_frame(scene.scene.task_frame)
        height = (PF - frame.translation) @ frame.rotation[:, 2]
        touching |= height < touch_distance
    return CheckReport(
        passed=not reasons,
        reasons=tuple(reasons),
        t=t,
        q=Q,
        q_command=q_cmd,
        tracking_error=tracking,
        position_limit_violations=pos_viol,
        velocity_limit_violations=vel_viol,
        collisions=collisions,
        tcp_positions=P,
        tcp_rotations=R,
        tool_positions=PF,
        tool_rotations=RF,
        in_contact=in_contact,
        touching=touching,
        press_depth=press,
        path_error=path_error,
        orientation_error=orientation_error,
        tool_tilt=tilt,
        boxes=boxes,
        real_time_factor=(t[-1] - t[0]) / wall if wall > 0 else float("inf"),
        frames=tuple(frames),
    )
