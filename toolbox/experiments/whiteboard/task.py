"""What the whiteboard experiment asks of a skill: the new areas of words, the coverage to reach.

Shared with the experiments that wipe the same areas (wrong patterns, capture to robot).
"""

from __future__ import annotations

from ..shared.board_geometry import WordsArea

__all__ = ["DEFAULT_AREAS", "MIN_COVERAGE"]

#: the new areas of words, one per mode, in the whiteboard frame [m]: elsewhere on the board and of
#: another size than the first demonstrations' (mode 1: x 0.10-0.45, y 0.13-0.31; mode 2: x
#: 0.18-0.42, y 0.35-0.12)
DEFAULT_AREAS: dict[int, WordsArea] = {
    1: WordsArea(0.22, 0.24, 0.52, 0.40),
    2: WordsArea(0.08, 0.08, 0.36, 0.30),
}
#: success criterion: the eraser must wipe at least this fraction of the words area in MuJoCo
MIN_COVERAGE = 0.95
