"""Experiment 1, clean the whiteboard (paper Sec. III-A, Table II, Fig. 5-6).

- :mod:`.task`: the new areas of words and the coverage the eraser must reach;
- :mod:`.experiment`: :func:`run_whiteboard` and its :class:`WhiteboardResult`.
"""

from .experiment import WhiteboardResult, run_whiteboard
from .task import DEFAULT_AREAS, MIN_COVERAGE

__all__ = ["DEFAULT_AREAS", "MIN_COVERAGE", "WhiteboardResult", "run_whiteboard"]
