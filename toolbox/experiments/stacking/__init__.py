"""Experiment 2, stack boxes (paper Sec. III-B, Table III, Fig. 9).

- :mod:`.task`: the boxes, their new positions, the stack's order, the tolerances;
- :mod:`.plan`: which learned skill carries each box, and the robot's whole TCP path;
- :mod:`.execution`: the plan on the UR5 with its gripper in MuJoCo;
- :mod:`.figure`: the carried boxes' paths;
- :mod:`.experiment`: :func:`run_stacking` and its :class:`StackingResult`;
- :mod:`.yaw`: turns about the vertical, a cube's yaw error, a box's yaw in MuJoCo;
- :mod:`.rotated`: :func:`run_stacking_rotated`, each box carried with a yaw turn (learned with
  its orientation) and placed rotated, and its :class:`RotatedStackingResult`.
"""

from .experiment import StackingResult, run_stacking
from .rotated import RotatedStackingResult, run_stacking_rotated
from .task import DEFAULT_ORDER, DEFAULT_POSITIONS, DEFAULT_YAWS_DEG

__all__ = [
    "DEFAULT_ORDER",
    "DEFAULT_POSITIONS",
    "DEFAULT_YAWS_DEG",
    "RotatedStackingResult",
    "StackingResult",
    "run_stacking",
    "run_stacking_rotated",
]
