"""Online execution in MuJoCo: a carry whose target moves, a wipe whose area moves, an obstacle.

:mod:`.closed_loop` runs an executor against the simulated robot (IK each control step, the
measured tool fed back to phase stopping); :mod:`.experiment` holds the three demonstrations.
"""

from .closed_loop import ClosedLoopRun, Event, run_closed_loop
from .experiment import (
    MovedGoalResult,
    ObstacleResult,
    moved_area_wipe,
    moved_target_carry,
    obstacle_on_board,
)

__all__ = [
    "ClosedLoopRun",
    "Event",
    "MovedGoalResult",
    "ObstacleResult",
    "moved_area_wipe",
    "moved_target_carry",
    "obstacle_on_board",
    "run_closed_loop",
]
