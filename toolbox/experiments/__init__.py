"""The paper's experiments end to end: learn from demonstrations, generalise, run in MuJoCo, report.

- :func:`run_whiteboard`: experiment 1, clean the whiteboard (Sec. III-A, Table II).
- :func:`run_stacking`: experiment 2, stack boxes (Sec. III-B, Table III).
- :func:`run_wrong_patterns`: the wrong-pattern study (Sec. IV-A, Fig. 10-12).
- :func:`run_capture`: the bundled video, captured, learned, generalised and executed.

Each writes a report folder (Markdown page, CSV, JSON, PNG, joint trajectories) and returns a frozen
dataclass with the measured numbers.
"""

from .exceptions import ExperimentError
from .progress import ProgressCallback
from .whiteboard import COVERAGE_BAR, DEFAULT_AREAS, WhiteboardResult, run_whiteboard
from .wipe import WipeOutcome
from .wiping import MODES, WipeRequest, WordsArea, generalize_request, wipe_request

__all__ = [
    "COVERAGE_BAR",
    "DEFAULT_AREAS",
    "MODES",
    "ExperimentError",
    "ProgressCallback",
    "WhiteboardResult",
    "WipeOutcome",
    "WipeRequest",
    "WordsArea",
    "generalize_request",
    "run_whiteboard",
    "wipe_request",
]
