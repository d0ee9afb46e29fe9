"""The task frame of a fixed reference tag: poses in the camera frame -> poses in the task frame.

The reference tag (on the whiteboard or the table) defines the task frame: x to the right and y up
as the tag is printed, z out of its face, origin at the tag's centre moved by ``origin`` (the task
frame's origin given in the reference tag's frame). With a static camera its pose is averaged over
every frame that sees it: translations by their mean, rotations by the chordal L2 mean
(:meth:`scipy.spatial.transform.Rotation.mean`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

__all__ = ["ReferencePose", "average_pose", "to_task_frame"]


class ReferencePose(NamedTuple):
    """The averaged pose of the reference tag in the camera frame.

    Attributes:
        rotation: reference-to-camera rotation, shape (3, 3).
        translation: reference tag centre in the camera frame, shape (3,) [m].
        n_frames: number of frames it was seen in.
        spread: RMS distance of the per-frame positions from their mean [m]; large values mean the
            camera (or the tag) moved.
    """

    rotation: NDArray[np.float64]
    translation: NDArray[np.float64]
    n_frames: int
    spread: float


def average_pose(
    rotations: NDArray[np.float64], translations: NDArray[np.float64]
) -> ReferencePose:
    """Average per-frame poses of a fixed tag.

    Args:
        rotations: shape (N, 3, 3), N >= 1.
        translations: shape (N, 3) [m].
    """
    mean_t = translations.mean(axis=0)
    mean_r = Rotation.from_matrix(rotations).mean().as_matrix()
    spread = float(np.sqrt(np.mean(np.sum((translations - mean_t) ** 2, axis=1))))
    return ReferencePose(np.asarray(mean_r, dtype=float), mean_t, len(translations), spread)


def to_task_frame(
    reference: ReferencePose,
    rotations: NDArray[np.float64],
    translations: NDArray[np.float64],
    origin: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    r"""Express camera-frame poses in the task frame.

    :math:`p_{task} = R_{ref}^T (p - t_{ref}) - o`, :math:`R_{task} = R_{ref}^T R`.

    Args:
        reference: the reference tag's pose.
        rotations: tool rotations in the camera frame, shape (N, 3, 3).
        translations: tool positions in the camera frame, shape (N, 3) [m].
        origin: the task frame's origin in the reference tag's frame, shape (3,) [m].

    Returns:
        ``(rotations, positions)`` in the task frame, shapes (N, 3, 3) and (N, 3).
    """
    Rt = reference.rotation.T
    positions = (translations - reference.translation) @ Rt.T - origin
    return np.einsum("ij,njk->nik", Rt, rotations), positions
