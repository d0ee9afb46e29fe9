"""AprilTag detection with :mod:`cv2.aruco`: marker corners to sub-pixel accuracy.

Corners come in OpenCV's order for a marker seen upright: top-left, top-right, bottom-right,
bottom-left, which is the order :func:`toolbox.capture.pose.tag_pose_candidates` expects, in
OpenCV's pixel convention (pixel centres at integer coordinates). The AprilTag refinement inherits
the AprilTag library's convention (centres at +0.5, see AprilRobotics/apriltag issue 121): measured
here on rendered frames its corners sit (0.48, 0.45) px off, so :data:`APRILTAG_PIXEL_OFFSET` is
taken off them (without it the pose is biased by about 1 mm at 1 m).
"""

from __future__ import annotations

from typing import Literal

import cv2
import numpy as np
from numpy.typing import NDArray

from .exceptions import CaptureParameterError

__all__ = ["APRILTAG_PIXEL_OFFSET", "DICTIONARIES", "REFINEMENTS", "Refinement", "TagDetector"]

#: Shift of the AprilTag-refined corners from OpenCV's pixel convention [px], removed by detect.
APRILTAG_PIXEL_OFFSET = 0.5

#: Tag families accepted by name -> OpenCV dictionary id.
DICTIONARIES: dict[str, int] = {
    "36h11": cv2.aruco.DICT_APRILTAG_36h11,
    "25h9": cv2.aruco.DICT_APRILTAG_25h9,
    "16h5": cv2.aruco.DICT_APRILTAG_16h5,
    "36h10": cv2.aruco.DICT_APRILTAG_36h10,
}

Refinement = Literal["apriltag", "subpix", "contour", "none"]

#: Corner refinement methods accepted by name -> OpenCV constant.
REFINEMENTS: dict[str, int] = {
    "apriltag": cv2.aruco.CORNER_REFINE_APRILTAG,
    "subpix": cv2.aruco.CORNER_REFINE_SUBPIX,
    "contour": cv2.aruco.CORNER_REFINE_CONTOUR,
    "none": cv2.aruco.CORNER_REFINE_NONE,
}


class TagDetector:
    """Find AprilTag markers in grey images.

    Args:
        family: tag family, one of :data:`DICTIONARIES` (default AprilTag 36h11).
        refinement: corner refinement, one of :data:`REFINEMENTS`; ``"apriltag"`` (the default)
            fits the tag's edges as the AprilTag library does and is the accurate choice.
        quad_sigma: Gaussian blur [px] of the AprilTag quad search (``aprilTagQuadSigma``). Sensor
            noise makes that search slow (80 ms a frame on an uncompressed noisy 640 x 480 frame
            without blur, 8 ms with 0.8 px) at little cost in accuracy; 0 turns it off.

    Raises:
        CaptureParameterError: unknown family or refinement.
    """

    def __init__(
        self, *, family: str = "36h11", refinement: Refinement = "apriltag", quad_sigma: float = 0.8
    ) -> None:
        if family not in DICTIONARIES:
            raise CaptureParameterError(
                f"unknown tag family {family!r}; accepted: {', '.join(DICTIONARIES)}"
            )
        if refinement not in REFINEMENTS:
            raise CaptureParameterError(
                f"unknown corner refinement {refinement!r}; accepted: {', '.join(REFINEMENTS)}"
            )
        if not 0 <= quad_sigma <= 10:
            raise CaptureParameterError(f"quad_sigma must be in [0, 10] px, got {quad_sigma!r}")
        self.family = family
        self.refinement = refinement
        params = cv2.aruco.DetectorParameters()
        params.cornerRefinementMethod = REFINEMENTS[refinement]
        params.aprilTagQuadSigma = float(quad_sigma)
        dictionary = cv2.aruco.getPredefinedDictionary(DICTIONARIES[family])
        self._detector = cv2.aruco.ArucoDetector(dictionary, params)
        self._offset = APRILTAG_PIXEL_OFFSET if refinement == "apriltag" else 0.0

    def detect(self, image: NDArray[np.uint8]) -> dict[int, NDArray[np.float64]]:
        """Detect the tags in one frame.

        Args:
            image: grey (H, W) or BGR (H, W, 3) 8-bit image.

        Returns:
            Tag id -> its four corners, shape (4, 2) [px]. When an id appears more than once, the
            largest instance (by image area) is kept.
        """
        if image.ndim == 3:
            image = np.asarray(cv2.cvtColor(image, cv2.COLOR_BGR2GRAY), dtype=np.uint8)
        corners, ids, _ = self._detector.detectMarkers(image)
        found: dict[int, NDArray[np.float64]] = {}
        if ids is None:
            return found
        for quad, tag in zip(corners, ids.ravel(), strict=True):
            pts = np.asarray(quad, dtype=float).reshape(4, 2) - self._offset
            key = int(tag)
            if key in found and _area(found[key]) >= _area(pts):
                continue
            found[key] = pts
        return found


def _area(quad: NDArray[np.float64]) -> float:
    x, y = quad[:, 0], quad[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1))))
