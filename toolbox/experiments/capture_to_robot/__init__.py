"""Experiment 1 from the bundled video: captured, learned, generalised, executed on the UR5.

- :mod:`.sample`: the bundled video, its camera file, its tags and its true path;
- :mod:`.experiment`: :func:`run_capture` and its :class:`CaptureRunResult`;
- :mod:`.orientation`: :func:`run_capture_orientation`, the same video captured with the eraser's
  orientation, learned as position + orientation and wiped with it, and its
  :class:`OrientedCaptureResult`.
"""

from .experiment import CaptureRunResult, run_capture
from .orientation import OrientedCaptureResult, run_capture_orientation

__all__ = ["CaptureRunResult", "OrientedCaptureResult", "run_capture", "run_capture_orientation"]
