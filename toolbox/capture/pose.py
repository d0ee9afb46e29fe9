r"""Tag pose from its corners, and the square-tag ambiguity resolved by continuity.

The tag frame has its origin at the centre of the black square, x to the right and y up as the tag
is printed, z out of the printed face (towards a camera that sees it). :func:`cv2.solvePnPGeneric`
with ``SOLVEPNP_IPPE_SQUARE`` returns both poses that explain four coplanar corners; for a small or
nearly frontal tag they reproject almost equally well and the solver's ranking can flip from frame
to frame (the two-fold ambiguity). :func:`resolve_flips` picks one candidate per frame by
minimising, with the Viterbi algorithm over the whole sequence,

.. math::

    \sum_k \frac{e_{k, i_k}^2}{2 \sigma_{px}^2}
    + \sum_k \frac{\angle(R_{k-1, i_{k-1}}, R_{k, i_k})^2}{2 \sigma_{rot}^2 \, n_k}

where :math:`e_{k,i}` is the RMS reprojection error of candidate :math:`i` in frame :math:`k` [px],
:math:`\angle` the rotation angle between two orientations [rad] and :math:`n_k` the number of frame
steps since the previous detection.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import cv2
import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from .camera import CameraModel

__all__ = [
    "SIGMA_PX",
    "SIGMA_ROT",
    "PoseCandidates",
    "quaternions_wxyz",
    "resolve_flips",
    "rotation_angle",
    "tag_object_points",
    "tag_pose_candidates",
]

#: Reprojection error scale of the continuity cost [px].
SIGMA_PX = 0.3
#: Rotation change per frame step accepted as continuous motion [rad].
SIGMA_ROT = 0.15


class PoseCandidates(NamedTuple):
    """The square-tag solver's poses of one tag in one frame, best reprojection first.

    Attributes:
        rotations: tag-to-camera rotations, shape (N, 3, 3), N = 1 or 2.
        translations: tag centre in the camera frame, shape (N, 3) [m].
        errors: RMS reprojection errors, shape (N,) [px].
    """

    rotations: NDArray[np.float64]
    translations: NDArray[np.float64]
    errors: NDArray[np.float64]


def tag_object_points(tag_size: float) -> NDArray[np.float64]:
    """Corners of a tag in its own frame, in the solver's order, shape (4, 3) [m].

    Args:
        tag_size: edge of the black square [m].
    """
    h = tag_size / 2.0
    return np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])


def tag_pose_candidates(
    corners: NDArray[np.float64], camera: CameraModel, tag_size: float
) -> PoseCandidates | None:
    """Both poses of a square tag that explain its corners.

    Args:
        corners: image corners, shape (4, 2) [px], top-left, top-right, bottom-right, bottom-left.
        camera: the intrinsics.
        tag_size: edge of the black square [m].

    Returns:
        The candidates sorted by reprojection error, or ``None`` if the solver found none.
    """
    obj = tag_object_points(tag_size)
    img = np.ascontiguousarray(corners, dtype=np.float64).reshape(4, 1, 2)
    try:
        n, rvecs, tvecs, errors = cv2.solvePnPGeneric(
            obj, img, camera.matrix, camera.dist_coeffs, flags=cv2.SOLVEPNP_IPPE_SQUARE
        )
    except cv2.error:
        return None
    if not n:
        return None
    rotations = np.stack([cv2.Rodrigues(np.asarray(r, dtype=float))[0] for r in rvecs[:n]])
    translations = np.stack([np.asarray(t, dtype=float).reshape(3) for t in tvecs[:n]])
    errs = np.asarray(errors, dtype=float).reshape(-1)[:n]
    order = np.argsort(errs, kind="stable")
    return PoseCandidates(
        np.asarray(rotations[order], dtype=float),
        np.asarray(translations[order], dtype=float),
        np.asarray(errs[order], dtype=float),
    )


def rotation_angle(Ra: NDArray[np.float64], Rb: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angle of the rotation between orientations, broadcasting over leading axes [rad].

    Args:
        Ra: rotations, shape (..., 3, 3).
        Rb: rotations, shape (..., 3, 3).
    """
    trace = np.einsum("...ij,...ij->...", Ra, Rb)  # trace(Ra^T Rb)
    return np.arccos(np.clip((trace - 1.0) / 2.0, -1.0, 1.0))


def resolve_flips(
    frames: Sequence[PoseCandidates | None],
    *,
    sigma_px: float = SIGMA_PX,
    sigma_rot: float = SIGMA_ROT,
) -> NDArray[np.int64]:
    """Choose one candidate per frame so that the orientation moves continuously.

    Args:
        frames: per frame, the candidates or ``None`` where the tag was not seen; length T.
        sigma_px: reprojection error scale [px].
        sigma_rot: rotation change accepted per frame step [rad].

    Returns:
        Index of the chosen candidate per frame, shape (T,); -1 where the tag was not seen.
        A 1 marks a frame where continuity overruled the solver's ranking (a resolved flip).
    """
    seen = [(k, c) for k, c in enumerate(frames) if c is not None]
    choice = np.full(len(frames), -1, dtype=np.int64)
    if not seen:
        return choice
    prev_k, prev = seen[0]
    cost = prev.errors**2 / (2 * sigma_px**2)
    back: list[NDArray[np.int64]] = []
    for k, cur in seen[1:]:
        angles = rotation_angle(prev.rotations[:, None], cur.rotations[None, :])  # (Np, Nc)
        total = cost[:, None] + angles**2 / (2 * sigma_rot**2 * (k - prev_k))
        best = np.argmin(total, axis=0)
        back.append(best)
        cost = total[best, np.arange(best.size)] + cur.errors**2 / (2 * sigma_px**2)
        prev_k, prev = k, cur
    state = int(np.argmin(cost))
    choice[seen[-1][0]] = state
    for (k, _), pointers in zip(reversed(seen[:-1]), reversed(back), strict=True):
        state = int(pointers[state])
        choice[k] = state
    return choice


def quaternions_wxyz(rotations: NDArray[np.float64]) -> NDArray[np.float64]:
    """Unit quaternions (w, x, y, z) of rotations, signs kept continuous along the sequence.

    Args:
        rotations: shape (T, 3, 3).

    Returns:
        Shape (T, 4); the first has w >= 0 and each next one lies in the same hemisphere as its
        predecessor, so that interpolating the components is meaningful.
    """
    q = Rotation.from_matrix(rotations).as_quat(scalar_first=True)
    if q[0, 0] < 0:
        q[0] = -q[0]
    for k in range(1, len(q)):
        if np.dot(q[k], q[k - 1]) < 0:
            q[k] = -q[k]
    return np.asarray(q, dtype=float)
