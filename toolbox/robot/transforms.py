"""Rotations and poses: the one place where quaternion conventions are converted.

MuJoCo orders quaternions (w, x, y, z); Pinocchio's XYZQUAT is (x, y, z, w). Every conversion in
the toolbox goes through :func:`mujoco_quat` (matrix -> (w, x, y, z)) and
:func:`quaternion_matrices` ((w, x, y, z), the order of the qw..qz columns -> matrices).
Roll-pitch-yaw angles are the URDF's: fixed axes X, then Y, then Z,
``R = Rz(yaw) Ry(pitch) Rx(roll)`` [rad].
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

__all__ = ["matrix_from_rpy", "mujoco_quat", "pose", "quaternion_matrices", "rotation_angle"]


def matrix_from_rpy(rpy: Sequence[float]) -> NDArray[np.float64]:
    """Rotation matrix (3, 3) of URDF roll-pitch-yaw angles (3,) [rad]."""
    r, p, y = (float(v) for v in rpy)
    return np.asarray(pin.rpy.rpyToMatrix(r, p, y), dtype=float)


def pose(xyz: Sequence[float], rpy: Sequence[float]) -> pin.SE3:
    """A rigid transform from a translation (3,) [m] and roll-pitch-yaw angles (3,) [rad]."""
    return pin.SE3(matrix_from_rpy(rpy), np.asarray(xyz, dtype=float).reshape(3))


def mujoco_quat(rotation: NDArray[np.float64]) -> NDArray[np.float64]:
    """MuJoCo quaternion (w, x, y, z), shape (4,), of a rotation matrix (3, 3)."""
    x, y, z, w = pin.Quaternion(np.asarray(rotation, dtype=float)).coeffs()
    return np.array([w, x, y, z])


def quaternion_matrices(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotation matrices (T, 3, 3) of unit quaternions (T, 4) ordered (w, x, y, z)."""
    from scipy.spatial.transform import Rotation

    quats = np.asarray(q, dtype=float).reshape(-1, 4)
    return np.asarray(Rotation.from_quat(quats, scalar_first=True).as_matrix())


def rotation_angle(
    rotations: NDArray[np.float64], targets: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Angle of ``R_target R^T`` for stacks of rotations, shapes (T, 3, 3) -> (T,) [rad]."""
    rel = np.einsum("tij,tkj->tik", targets, rotations)
    cos = (np.trace(rel, axis1=1, axis2=2) - 1.0) / 2.0
    return np.arccos(np.clip(cos, -1.0, 1.0))
