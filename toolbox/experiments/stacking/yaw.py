"""Yaw about the table's vertical: turns as quaternions, a cube's yaw error, a box's yaw in MuJoCo.

The quaternion columns of a carry (qw, qx, qy, qz, scalar first) are the box's (and the gripper's)
rotation from its orientation at rest, in the table frame (z up), as ``dmp-toolbox to-joints``
reads them: ``R_tcp = R(q) R_rest``. A pure yaw turn by ``psi`` is ``(cos(psi/2), 0, 0,
sin(psi/2))``. A cube looks the same every 90 degrees about its vertical, so a placed box's yaw
error is taken modulo 90 degrees, in [-45, 45).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...dmp.quaternion import conjugate, exp_map, log_map, multiply
from ...exceptions import InvalidParameterError
from ...robot import Scene
from ...robot.transforms import quaternion_matrices

__all__ = ["box_yaw", "cube_yaw_error", "turn_between", "yaw_of", "yaw_quaternion"]


def yaw_quaternion(yaw: float) -> NDArray[np.float64]:
    """The unit quaternion (4,) (w, x, y, z) of a turn by ``yaw`` [rad] about the table's z axis."""
    return np.array([np.cos(yaw / 2.0), 0.0, 0.0, np.sin(yaw / 2.0)])


def yaw_of(q: ArrayLike) -> NDArray[np.float64]:
    """Heading of rotations ``q`` (..., 4): the turned x axis' angle about z [rad], in (-pi, pi]."""
    R = quaternion_matrices(np.asarray(q, dtype=float).reshape(-1, 4))
    yaw = np.arctan2(R[:, 1, 0], R[:, 0, 0])
    return yaw.reshape(np.shape(q)[:-1])


def cube_yaw_error(measured: float, planned: float) -> float:
    """``measured - planned`` [rad] modulo a cube's quarter turn, in [-pi/4, pi/4)."""
    quarter = np.pi / 2.0
    return float((measured - planned + quarter / 2.0) % quarter - quarter / 2.0)


def turn_between(q0: ArrayLike, q1: ArrayLike, progress: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternions (T, 4) along the shortest turn from ``q0`` to ``q1`` at ``progress`` (T,).

    ``q(s) = q0 Exp(s Log(q0* q1))``: ``s = 0`` is ``q0``, ``s = 1`` is ``q1`` (slerp).
    """
    a, b = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    rel = multiply(conjugate(a), b)
    rel = rel if rel[0] >= 0 else -rel  # the shorter way round
    s = np.asarray(progress, dtype=float)[:, None]
    return multiply(np.broadcast_to(a, (s.shape[0], 4)), exp_map(s * log_map(rel)))


def box_yaw(scene: Scene, box: str) -> float:
    """A box's yaw about the vertical of the scene's task frame, as it is now in MuJoCo [rad]."""
    if box not in scene.box_names:
        raise InvalidParameterError(f"unknown box {box!r}; valid: {list(scene.box_names)}")
    body = scene.model.body(scene.prefix + box)
    R = np.asarray(scene.data.xmat[body.id], dtype=float).reshape(3, 3)
    if scene.scene is not None:
        R = scene.robot.task_frame(scene.scene.task_frame).rotation.T @ R
    return float(np.arctan2(R[1, 0], R[0, 0]))
