r"""Online execution: fitted DMPs stepped in a control loop, with goals and timing that change.

The batch ``rollout`` integrates a whole movement at once; a robot's control loop needs the next
set point now, and the goal may move while the robot moves (the box was put elsewhere), the robot
may lag, an obstacle may appear. :class:`Executor` steps fitted
:class:`~toolbox.dmp.DiscreteDMP` / :class:`~toolbox.dmp.RhythmicDMP` models one control step
at a time with the same exact discretisation as the rollout (so that stepping with nothing
changed reproduces it), and lets goal, amplitude and duration change at any time without a jump
in position or velocity (the goal is filtered, Ijspeert et al. 2013). Phase stopping slows the
movement while the tracking error is large. Coupling terms add to the acceleration; obstacle
avoidance (Hoffmann et al. 2009) is one (:mod:`toolbox.execution.obstacles`).

Modules: :mod:`.executor` (the executor), :mod:`.transition` (the per-step matrices),
:mod:`.forcing` (the forcing terms at any phase), :mod:`.obstacles` (point and sphere
obstacles), :mod:`.orientation` (the plug for a quaternion DMP's stepper, the qw..qz columns),
:mod:`.exceptions`.
"""

from .exceptions import CouplingError, ExecutionError, InvalidStepError
from .executor import Coupling, Executor
from .obstacles import (
    AvoidanceGains,
    ObstacleAvoidance,
    PointObstacle,
    SphereObstacle,
    choose_gains,
    clearance_of,
)
from .orientation import QUATERNION_COLUMNS, OrientationStepper, quaternion_rates

__all__ = [
    "QUATERNION_COLUMNS",
    "AvoidanceGains",
    "Coupling",
    "CouplingError",
    "ExecutionError",
    "Executor",
    "InvalidStepError",
    "ObstacleAvoidance",
    "OrientationStepper",
    "PointObstacle",
    "SphereObstacle",
    "choose_gains",
    "clearance_of",
    "quaternion_rates",
]
