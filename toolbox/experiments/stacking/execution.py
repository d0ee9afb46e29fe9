"""Run a stacking plan on the UR5 with its gripper in MuJoCo's table scene.

The boxes are put at their start positions with :meth:`Scene.place_box` (the placement is kept
through the reset that the check does), the plan's TCP path is mapped through IK and simulated
with its grasp schedule (a weld switched on and off), and each box's final centre is compared
with its place in the stack.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import NamedTuple

import numpy as np

from ...exceptions import InvalidParameterError, UnreachableError
from ...robot import CheckReport, IKResult, Robot, Scene, check_trajectory, solve_ik
from ..shared.progress import Stages
from .plan import StackPlan
from .task import BOX

__all__ = ["StackRun", "execute_stack"]


class StackRun(NamedTuple):
    """A stacking plan run on the UR5 in MuJoCo (see :func:`execute_stack`).

    Attributes:
        scene: the table scene it ran in.
        ik: the IK result, ``None`` if out of reach.
        report: MuJoCo's report, ``None`` if not simulated.
        failure: why it was not simulated, else ``""``.
        errors: box -> (horizontal, vertical) distance of its final centre from its target [m].
    """

    scene: Scene
    ik: IKResult | None
    report: CheckReport | None
    failure: str
    errors: dict[str, tuple[float, float]]


def execute_stack(
    plan: StackPlan,
    positions: Mapping[str, Sequence[float]],
    *,
    n_frames: int = 0,
    stages: Stages | None = None,
) -> StackRun:
    """Solve IK for ``plan`` on the UR5 with its gripper and run it in the table scene.

    Args:
        plan: the stacking plan (TCP path in the table frame and grasp schedule).
        positions: box -> (x, y) where it lies at the start [m].
        n_frames: simulation states to keep for rendering.
        stages: progress stages ``"ik"`` and ``"mujoco"`` to report to.

    Returns:
        The :class:`StackRun`.
    """
    robot = Robot.for_task("ur5", "table")
    scene = Scene(robot, "table")
    _place_boxes(scene, positions)
    stages = stages if stages is not None else Stages((), None)
    try:
        ik = solve_ik(robot, plan.t, plan.tcp, task_frame="table", progress=stages.callback("ik"))
    except UnreachableError as exc:
        return StackRun(scene, None, None, " ".join(str(exc).split()), {})
    report = check_trajectory(
        scene,
        ik.trajectory,
        target_positions=ik.target_positions,
        grasps=plan.grasps,
        n_frames=n_frames,
        progress=stages.callback("mujoco"),
    )
    errors = {}
    for box, target in plan.targets.items():
        d = report.boxes[box] - target
        errors[box] = (float(np.hypot(d[0], d[1])), float(abs(d[2])))
    return StackRun(scene, ik, report, "", errors)


def _place_boxes(scene: Scene, positions: Mapping[str, Sequence[float]]) -> None:
    """Put the boxes, upright and at rest, at (x, y) on the table; every reset starts from there."""
    for box, xy in positions.items():
        if box not in scene.box_names:
            raise InvalidParameterError(f"unknown box {box!r}; valid: {list(scene.box_names)}")
        scene.place_box(box, [float(xy[0]), float(xy[1]), BOX / 2])
