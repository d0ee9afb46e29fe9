"""The bundled sample recording: a video of an eraser wiping, its camera file and its true path.

``data/samples/wipe_mode1.mp4`` shows an eraser with an AprilTag wiping a whiteboard in mode 1,
rendered from a known path (``wipe_mode1_truth.csv``) with the camera of ``wipe_camera.json``.
"""

from __future__ import annotations

import numpy as np

from ..._resources import data_dir
from ...demonstration import Demonstration

__all__ = ["SAMPLES", "SAMPLE_SETTINGS", "capture_error"]

#: the bundled sample: video, camera file and the path the video was rendered from
SAMPLES = data_dir("samples")
#: the sample's tags: tool tag 8 cm; reference tag id 1, 10 cm, task origin at (0.1, 0.08, 0) in it
SAMPLE_SETTINGS = {
    "tag_size": 0.08,
    "reference_tag_id": 1,
    "reference_tag_size": 0.1,
    "reference_origin": (0.1, 0.08, 0.0),
}


def capture_error(demo: Demonstration) -> dict[str, float]:
    """RMS error [m] of a capture of the sample (x, y) against the path the video was rendered from.

    Returns:
        ``{"x": ..., "y": ...}``, or ``{}`` when the truth file is not there.
    """
    truth_file = SAMPLES / "wipe_mode1_truth.csv"
    if not truth_file.is_file():
        return {}
    truth = Demonstration.from_csv(truth_file)
    return {
        name: float(
            np.sqrt(
                np.mean((demo.column(name) - np.interp(demo.t, truth.t, truth.column(name))) ** 2)
            )
        )
        for name in ("x", "y")
    }
