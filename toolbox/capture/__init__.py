"""Demonstrations from video: an AprilTag on the tool, a calibrated camera, OpenCV.

The paper records its demonstrations with a camera watching an AprilTag fixed to the eraser
(its Sec. III-A). This subpackage turns such a video into a :class:`toolbox.Demonstration`:

1. frames from a video file or an image folder (:func:`open_frames`);
2. AprilTag 36h11 corners with :mod:`cv2.aruco`, refined to sub-pixel accuracy by the AprilTag edge
   fit (:class:`TagDetector`);
3. the tag's pose from its printed size with :func:`cv2.solvePnPGeneric` (``SOLVEPNP_IPPE_SQUARE``),
   the two-fold ambiguity resolved by continuity (:func:`resolve_flips`);
4. positions in the camera frame (x right, y down, z forward) or in the task frame of a fixed
   reference tag; short gaps filled by a cubic spline, longer ones split or refused
   (:func:`capture_video`, :class:`CaptureResult`).

Units: metres, seconds, pixels. Tag size is the edge of the black square.
"""

from .calibration import CalibrationResult, calibrate
from .camera import CameraModel, load_camera
from .capture import CaptureResult, capture_video
from .detection import TagDetector
from .exceptions import (
    CameraFileError,
    CaptureParameterError,
    GapTooLongError,
    TagNotFoundError,
    VideoReadError,
)
from .gaps import Gap, GapFilledWarning
from .pose import PoseCandidates, resolve_flips, tag_pose_candidates
from .reference import ReferencePose
from .source import Frame, FrameSource, open_frames

__all__ = [
    "CalibrationResult",
    "CameraFileError",
    "CameraModel",
    "CaptureParameterError",
    "CaptureResult",
    "Frame",
    "FrameSource",
    "Gap",
    "GapFilledWarning",
    "GapTooLongError",
    "PoseCandidates",
    "ReferencePose",
    "TagDetector",
    "TagNotFoundError",
    "VideoReadError",
    "calibrate",
    "capture_video",
    "load_camera",
    "open_frames",
    "resolve_flips",
    "tag_pose_candidates",
]
