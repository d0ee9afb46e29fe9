"""Camera calibration from chessboard images (OpenCV does the work).

Print a chessboard, photograph it 10-20 times from different angles with the camera (and resolution)
that will film the demonstration, then::

    result = calibrate(sorted(Path("calib").glob("*.jpg")), board=(9, 6), square_size=0.025)
    result.camera.save("camera.json")
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from typing import NamedTuple

import cv2
import numpy as np
from numpy.typing import NDArray

from .camera import CameraModel
from .exceptions import CaptureParameterError, VideoReadError

__all__ = ["CalibrationResult", "calibrate"]

#: Fewest chessboard views accepted.
MIN_VIEWS = 3
#: Flags of :func:`cv2.findChessboardCorners` (the fast check skips images without a board quickly).
FIND_FLAGS = cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE | cv2.CALIB_CB_FAST_CHECK


class CalibrationResult(NamedTuple):
    """A calibration.

    Attributes:
        camera: the intrinsics and distortion (k1, k2, p1, p2, k3).
        rms: RMS reprojection error over all corners [px]; below about 0.5 px is good.
        used: the images in which the whole board was found.
        skipped: the images without the whole board.
    """

    camera: CameraModel
    rms: float
    used: tuple[str, ...]
    skipped: tuple[str, ...]


def calibrate(
    images: Sequence[str | os.PathLike[str]],
    *,
    board: tuple[int, int] = (9, 6),
    square_size: float = 0.025,
) -> CalibrationResult:
    """Calibrate a camera from photographs of a chessboard.

    Args:
        images: image files, all of one size.
        board: inner corners per row and per column (a board of 10 x 7 squares has (9, 6)).
        square_size: edge of one square [m] (scales nothing in the intrinsics, but is kept exact).

    Returns:
        The camera model and how well it fits.

    Raises:
        CaptureParameterError: a bad board or square size, or fewer than :data:`MIN_VIEWS` images
            with the whole board.
        VideoReadError: an image cannot be read, or images differ in size.
    """
    cols, rows = board
    if not all(isinstance(v, int) and v >= 2 for v in board):
        raise CaptureParameterError(f"board must be 2 integers >= 2 (inner corners), got {board!r}")
    if not math.isfinite(square_size) or square_size <= 0:
        raise CaptureParameterError(f"square_size must be positive [m], got {square_size!r}")
    grid = np.zeros((rows * cols, 3), np.float32)
    grid[:, :2] = np.mgrid[0:cols, 0:rows].T.reshape(-1, 2) * square_size
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)
    obj_points: list[NDArray[np.float32]] = []
    img_points: list[NDArray[np.float32]] = []
    used: list[str] = []
    skipped: list[str] = []
    size: tuple[int, int] | None = None
    for item in images:
        name = os.fspath(item)
        gray = cv2.imread(name, cv2.IMREAD_GRAYSCALE)
        if gray is None:
            raise VideoReadError(f"{name}: not an image OpenCV can read")
        if size is None:
            size = (gray.shape[1], gray.shape[0])
        elif size != (gray.shape[1], gray.shape[0]):
            raise VideoReadError(
                f"{name}: {gray.shape[1]}x{gray.shape[0]}, the others {size[0]}x{size[1]}"
            )
        found, corners = cv2.findChessboardCorners(gray, (cols, rows), flags=FIND_FLAGS)
        if not found:
            skipped.append(name)
            continue
        corners = cv2.cornerSubPix(gray, corners, (11, 11), (-1, -1), criteria)
        obj_points.append(grid)
        img_points.append(np.asarray(corners, dtype=np.float32))
        used.append(name)
    if len(used) < MIN_VIEWS or size is None:
        raise CaptureParameterError(
            f"the whole {cols}x{rows} chessboard was found in {len(used)} of {len(images)} "
            f"image(s); need at least {MIN_VIEWS} (check the board's inner-corner count)"
        )
    rms, K, dist, _, _ = cv2.calibrateCamera(obj_points, img_points, size, None, None)
    camera = CameraModel(
        fx=float(K[0, 0]),
        fy=float(K[1, 1]),
        cx=float(K[0, 2]),
        cy=float(K[1, 2]),
        dist=tuple(float(d) for d in np.ravel(dist)[:5]),
        width=size[0],
        height=size[1],
    )
    return CalibrationResult(camera, float(rms), tuple(used), tuple(skipped))
