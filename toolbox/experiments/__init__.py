"""The paper's experiments end to end: learn from demonstrations, generalise, run in MuJoCo, report.

- :func:`run_whiteboard`: experiment 1, clean the whiteboard (Sec. III-A, Table II).
- :func:`run_stacking`: experiment 2, stack boxes (Sec. III-B, Table III).
- :func:`run_wrong_patterns`: the wrong-pattern study (Sec. IV-A, Fig. 10-12).
- :func:`run_capture`: the bundled video, captured, learned, generalised and executed.

Each writes a report folder (Markdown page, CSV, JSON, PNG, joint trajectories) and returns a frozen
dataclass with the measured numbers.
"""

from .board import BoardRun, run_on_board
from .capture_robot import CaptureRunResult, run_capture
from .exceptions import ExperimentError
from .progress import ProgressCallback
from .report import Report, staged_folder
from .stacking import DEFAULT_ORDER, DEFAULT_POSITIONS, StackingResult, run_stacking
from .whiteboard import COVERAGE_BAR, DEFAULT_AREAS, WhiteboardResult, run_whiteboard
from .wipe import WipeOutcome, wipe_new_area
from .wiping import MODES, WipeRequest, WordsArea, generalize_request, wipe_request
from .wrong_patterns import WrongPatternCase, WrongPatternResult, run_wrong_patterns

__all__ = [
    "COVERAGE_BAR",
    "DEFAULT_AREAS",
    "DEFAULT_ORDER",
    "DEFAULT_POSITIONS",
    "MODES",
    "BoardRun",
    "CaptureRunResult",
    "ExperimentError",
    "ProgressCallback",
    "Report",
    "StackingResult",
    "WhiteboardResult",
    "WipeOutcome",
    "WipeRequest",
    "WordsArea",
    "WrongPatternCase",
    "WrongPatternResult",
    "generalize_request",
    "run_capture",
    "run_on_board",
    "run_stacking",
    "run_whiteboard",
    "run_wrong_patterns",
    "staged_folder",
    "wipe_new_area",
    "wipe_request",
]
