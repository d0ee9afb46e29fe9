"""Experiment 1 from the bundled video: captured, learned, generalised, executed on the UR5.

- :mod:`.sample`: the bundled video, its camera file, its tags and its true path;
- :mod:`.experiment`: :func:`run_capture` and its :class:`CaptureRunResult`.
"""

from .experiment import CaptureRunResult, run_capture

__all__ = ["CaptureRunResult", "run_capture"]
