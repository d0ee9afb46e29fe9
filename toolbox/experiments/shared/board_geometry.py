"""The whiteboard and the wiping task on it: the board, the area of words, the two wiping modes.

The paper's two demonstration modes (its Table I), in the whiteboard task frame (x right, y up,
z out of the board; ``robots/scenes/whiteboard.xml``):

- mode 1: x moves across the board (discrete) while y wipes up and down (rhythmic);
- mode 2: x wipes left and right (rhythmic) while y moves down the board (discrete).

A new area of words is a rectangle on the board (:class:`WordsArea`). The eraser faces the board
with its long side along the dimension that moves (:data:`MODE_YAW`, :func:`board_rotation`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ...exceptions import InvalidParameterError

__all__ = ["BOARD_AREA", "MODES", "MODE_YAW", "WordsArea", "board_rotation", "check_mode"]

#: the board's working area in the whiteboard frame, (x_min, y_min, x_max, y_max) [m]
BOARD_AREA = (0.0, 0.0, 0.6, 0.45)

#: pattern of each dimension in each demonstration mode (the paper's Table I)
MODES: dict[int, dict[str, str]] = {
    1: {"x": "discrete", "y": "rhythmic"},
    2: {"x": "rhythmic", "y": "discrete"},
}

#: the eraser's long side along the dimension that moves: x in mode 1, y in mode 2 [rad]
MODE_YAW = {1: 0.0, 2: float(np.pi / 2)}


def check_mode(mode: int) -> dict[str, str]:
    """The patterns of wiping ``mode`` (1 or 2).

    Raises:
        InvalidParameterError: ``mode`` is not 1 or 2.
    """
    if mode not in MODES:
        raise InvalidParameterError(f"mode must be 1 or 2 (the paper's Table I), got {mode!r}")
    return MODES[mode]


def board_rotation(yaw: float) -> NDArray[np.float64]:
    """Tool orientation in the whiteboard frame: facing the board, long side at ``yaw`` from x.

    The configuration's tool orientation (``tool_rpy`` = rotation by pi about x: the tool's z axis
    into the board) turned by ``yaw`` [rad] about the board's normal.

    Returns:
        The rotation matrix (3, 3).
    """
    c, s = np.cos(yaw), np.sin(yaw)
    face = np.diag([1.0, -1.0, -1.0])  # rotation by pi about x
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ face


@dataclass(frozen=True)
class WordsArea:
    """A rectangle of words on the board, in the whiteboard task frame [m].

    Attributes:
        x_min, y_min, x_max, y_max: the rectangle's edges [m].
    """

    x_min: float
    y_min: float
    x_max: float
    y_max: float

    def __post_init__(self) -> None:
        values = (self.x_min, self.y_min, self.x_max, self.y_max)
        if not all(np.isfinite(v) for v in values) or not (
            self.x_max > self.x_min and self.y_max > self.y_min
        ):
            raise InvalidParameterError(
                "a words area is (x_min, y_min, x_max, y_max) in metres with max > min, "
                f"got {values}"
            )

    @property
    def rectangle(self) -> tuple[float, float, float, float]:
        """``(x_min, y_min, x_max, y_max)`` [m]."""
        return (self.x_min, self.y_min, self.x_max, self.y_max)

    def span(self, name: str) -> tuple[float, float]:
        """``(min, max)`` of the area along ``"x"`` or ``"y"`` [m]."""
        return (self.x_min, self.x_max) if name == "x" else (self.y_min, self.y_max)
