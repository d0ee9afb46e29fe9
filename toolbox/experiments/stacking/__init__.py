"""Experiment 2, stack boxes (paper Sec. III-B, Table III, Fig. 9).

- :mod:`.task`: the boxes, their new positions, the stack's order, the tolerances;
- :mod:`.plan`: which learned skill carries each box, and the robot's whole TCP path;
- :mod:`.execution`: the plan on the UR5 with its gripper in MuJoCo;
- :mod:`.figure`: the carried boxes' paths;
- :mod:`.experiment`: :func:`run_stacking` and its :class:`StackingResult`.
"""

from .experiment import StackingResult, run_stacking
from .task import DEFAULT_ORDER, DEFAULT_POSITIONS

__all__ = ["DEFAULT_ORDER", "DEFAULT_POSITIONS", "StackingResult", "run_stacking"]
