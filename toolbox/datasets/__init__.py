"""Synthetic, human-like demonstrations (the paper's recordings are not public).

- :func:`whiteboard_demo` (mode 1 or 2, index 0-4) and :func:`stacking_demo` (index 0-7): the
  paper's two tasks, as :class:`~toolbox.demonstration.Demonstration` objects in the task frame
  [m]. ``scripts/make_demonstrations.py`` writes them to ``data/demonstrations/`` as CSV.
- :func:`rhythmic_signal`, :func:`reach_signal`, :func:`lift_signal`, :func:`still_signal`,
  :func:`coupled_reach_signal`: one-dimensional signals with known ground truth
  (:class:`SyntheticSignal`), and :func:`pattern_family` / :func:`rhythmic_family`, seeded families
  of them for tests and benchmarks.

Human-like means: minimum-jerk reaches, strokes that start from rest, period jitter and amplitude
drift of a few percent, a slow wobble, sampled at 30 Hz with millimetre noise.
"""

from .family import CASES, pattern_family, rhythmic_family
from .signals import (
    SyntheticSignal,
    coupled_reach_signal,
    lift_signal,
    reach_signal,
    rhythmic_signal,
    still_signal,
)
from .stacking import BOX_SIZE, stacking_demo
from .whiteboard import BOARD_X, BOARD_Y, whiteboard_demo

__all__ = [
    "BOARD_X",
    "BOARD_Y",
    "BOX_SIZE",
    "CASES",
    "SyntheticSignal",
    "coupled_reach_signal",
    "lift_signal",
    "pattern_family",
    "reach_signal",
    "rhythmic_family",
    "rhythmic_signal",
    "stacking_demo",
    "still_signal",
    "whiteboard_demo",
]
