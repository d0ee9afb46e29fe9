"""Run a stacking plan on the UR5 with its gripper in MuJoCo's table scene.

The boxes are put at their start positions with :meth:`Scene.place_box` (the placement is kept
through the reset that the check does), the plan's TCP path is mapped through IK and simulated
with its grasp schedule (a weld switched on and off), and each box's final centre is compared
with its place in the stack. A plan with a yaw plan (:attr:`StackPlan.rotations`) is solved as
full-pose IK (position and orientation, ``R_tcp = R(q) R_rest`` with ``R_rest`` the table frame's
tool orientation) and each placed box's yaw is compared with its planned yaw too.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import NamedTuple

import numpy as np

from ...exceptions import InvalidParameterError, UnreachableError
from ...robot import CheckReport, IKResult, Robot, Scene, check_trajectory, solve_ik
from ...robot.transforms import matrix_from_rpy, quaternion_matrices
from ..shared.progress import Stages
from .plan import StackPlan
from .task import BOX
from .yaw import box_yaw, cube_yaw_error

__all__ = ["StackRun", "execute_stack"]


class StackRun(NamedTuple):
    """A stacking plan run on the UR5 in MuJoCo (see :func:`execute_stack`).

    Attributes:
        scene: the table scene it ran in.
        ik: the IK result, ``None`` if out of reach.
        report: MuJoCo's report, ``None`` if not simulated.
        failure: why it was not simulated, else ``""``.
        errors: box -> (horizontal, vertical) distance of its final centre from its target [m].
        yaw_errors: with a yaw plan, box -> its final yaw minus its planned yaw, modulo a cube's
            quarter turn [rad]; else empty.
    """

    scene: Scene
    ik: IKResult | None
    report: CheckReport | None
    failure: str
    errors: dict[str, tuple[float, float]]
    yaw_errors: dict[str, float] = {}  # noqa: RUF012 (a NamedTuple default, never mutated)


def execute_stack(
    plan: StackPlan,
    positions: Mapping[str, Sequence[float]],
    *,
    n_frames: int = 0,
    stages: Stages | None = None,
    orientation_tolerance: float = 0.01,
) -> StackRun:
    """Solve IK for ``plan`` on the UR5 with its gripper and run it in the table scene.

    Args:
        plan: the stacking plan (TCP path in the table frame and grasp schedule).
        positions: box -> (x, y) where it lies at the start [m].
        n_frames: simulation states to keep for rendering.
        stages: progress stages ``"ik"`` and ``"mujoco"`` to report to.
        orientation_tolerance: the full-pose IK's accepted orientation residual [rad] (with a yaw
            plan).

    Returns:
        The :class:`StackRun`.
    """
    robot = Robot.for_task("ur5", "table")
    scene = Scene(robot, "table")
    _place_boxes(scene, positions)
    stages = stages if stages is not None else Stages((), None)
    rotations = None
    if plan.rotations is not None:
        rest = matrix_from_rpy(robot.config.task_frame("table").tool_rpy)
        rotations = quaternion_matrices(plan.rotations) @ rest
    try:
        ik = solve_ik(
            robot,
            plan.t,
            plan.tcp,
            rotations,
            task_frame="table",
            orientation_tolerance=orientation_tolerance,
            progress=stages.callback("ik"),
        )
    except UnreachableError as exc:
        return StackRun(scene, None, None, " ".join(str(exc).split()), {})
    report = check_trajectory(
        scene,
        ik.trajectory,
        target_positions=ik.target_positions,
        target_rotations=ik.target_rotations if rotations is not None else None,
        grasps=plan.grasps,
        n_frames=n_frames,
        progress=stages.callback("mujoco"),
    )
    errors = {}
    for box, target in plan.targets.items():
        d = report.boxes[box] - target
        errors[box] = (float(np.hypot(d[0], d[1])), float(abs(d[2])))
    yaw_errors = {}
    if plan.yaws is not None:  # the scene holds the run's last state
        yaw_errors = {b: cube_yaw_error(box_yaw(scene, b), y) for b, y in plan.yaws.items()}
    return StackRun(scene, ik, report, "", errors, yaw_errors)


def _place_boxes(scene: Scene, positions: Mapping[str, Sequence[float]]) -> None:
    """Put the boxes, upright and at rest, at (x, y) on the table; every reset starts from there."""
    for box, xy in positions.items():
        if box not in scene.box_names:
            raise InvalidParameterError(f"unknown box {box!r}; valid: {list(scene.box_names)}")
        scene.place_box(box, [float(xy[0]), float(xy[1]), BOX / 2])
