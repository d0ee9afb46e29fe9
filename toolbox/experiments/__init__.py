"""The paper's experiments end to end: an application of the library, never imported by it.

One subpackage per experiment, each with an ``experiment.py`` holding its ``run_*`` function and
result, and ``shared/`` for what several of them use:

- :func:`run_whiteboard` (:mod:`.whiteboard`): experiment 1, clean the whiteboard (Sec. III-A,
  Table II).
- :func:`run_stacking` (:mod:`.stacking`): experiment 2, stack boxes (Sec. III-B, Table III);
  :func:`run_stacking_rotated`: the same with each box carried with a yaw turn and placed rotated
  (position + orientation skills, full-pose IK).
- :func:`run_wrong_patterns` (:mod:`.wrong_patterns`): the wrong-pattern study (Sec. IV-A,
  Fig. 10-12).
- :func:`run_capture` (:mod:`.capture_to_robot`): the bundled video, captured, learned,
  generalised and executed; :func:`run_capture_orientation`: the same with the eraser's
  orientation learned from the video and kept flat on the board.
- :mod:`.shared`: the board and its wiping task (geometry, the request, the run with its
  coverage), the report folder, the parameter tables, the figures, progress.

Each takes the report folder and an :class:`ExperimentSettings` (budget, seed, how many
demonstrations, rendering), writes the report folder (Markdown page, CSV, JSON, PNG, joint
trajectories) and returns a frozen dataclass with the measured numbers.
"""

from .capture_to_robot import (
    CaptureRunResult,
    OrientedCaptureResult,
    run_capture,
    run_capture_orientation,
)
from .exceptions import ExperimentError
from .settings import ExperimentSettings
from .shared.board_geometry import MODES, WordsArea
from .shared.board_run import BoardRun, run_on_board
from .shared.demonstrations import stacking_demonstration, whiteboard_demonstration
from .shared.report_folder import Report, staged_folder
from .shared.wipe_new_area import WipeOutcome, wipe_new_area
from .shared.wipe_request import WipeRequest, generalize_request, wipe_request
from .stacking import (
    DEFAULT_ORDER,
    DEFAULT_POSITIONS,
    RotatedStackingResult,
    StackingResult,
    run_stacking,
    run_stacking_rotated,
)
from .whiteboard import DEFAULT_AREAS, MIN_COVERAGE, WhiteboardResult, run_whiteboard
from .wrong_patterns import WrongPatternCase, WrongPatternResult, run_wrong_patterns

__all__ = [
    "DEFAULT_AREAS",
    "DEFAULT_ORDER",
    "DEFAULT_POSITIONS",
    "MIN_COVERAGE",
    "MODES",
    "BoardRun",
    "CaptureRunResult",
    "ExperimentError",
    "ExperimentSettings",
    "OrientedCaptureResult",
    "Report",
    "RotatedStackingResult",
    "StackingResult",
    "WhiteboardResult",
    "WipeOutcome",
    "WipeRequest",
    "WordsArea",
    "WrongPatternCase",
    "WrongPatternResult",
    "generalize_request",
    "run_capture",
    "run_capture_orientation",
    "run_on_board",
    "run_stacking",
    "run_stacking_rotated",
    "run_whiteboard",
    "run_wrong_patterns",
    "stacking_demonstration",
    "staged_folder",
    "whiteboard_demonstration",
    "wipe_new_area",
    "wipe_request",
]
