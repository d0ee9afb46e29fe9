"""Skills run online in MuJoCo while the task changes: moved targets and an obstacle.

Three demonstrations of online execution (:mod:`toolbox.execution`), each in closed loop
(:mod:`.closed_loop`: executor -> IK -> actuators -> measured tool -> phase stopping):

- :func:`moved_target_carry`: a box is carried on the table; mid-carry its target moves. The
  executor's goal follows (filtered), the box is put down at the new place.
- :func:`moved_area_wipe`: the whiteboard is wiped; mid-wipe the words area moves and grows. The
  moving dimension's goal and the wiping dimension's anchor and amplitude follow.
- :func:`obstacle_on_board`: an obstacle (a sphere) sits on the board in the wiping path; the
  avoidance gains are chosen by the toolbox's optimiser for a clearance
  (:func:`toolbox.execution.choose_gains`), and the clearance is measured on MuJoCo's tool.

Each takes fitted DMPs (one per dimension, e.g. a learned skill's) and reports what the success
criteria of online execution ask: position continuous and the velocity change per step within what
the acceleration allows (``velocity_jump_ratio <= 1``), the moved goal reached (the measured tool,
in metres), the clearance kept.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from ...demonstration import Demonstration
from ...dmp.primitive import Primitive
from ...execution import (
    AvoidanceGains,
    Executor,
    ObstacleAvoidance,
    SphereObstacle,
    choose_gains,
    clearance_of,
)
from ...robot import Scene
from ..shared.board_geometry import MODE_YAW, WordsArea, board_rotation
from ..shared.wipe_request import wipe_request
from ..stacking.task import BOX
from .closed_loop import ClosedLoopRun, run_closed_loop

__all__ = [
    "MovedGoalResult",
    "ObstacleResult",
    "moved_area_wipe",
    "moved_target_carry",
    "obstacle_on_board",
]

#: how far the eraser is pressed into the board [m]
DEPTH = 0.002
#: the gripper's TCP sits on the top face of the carried box: half an edge above its centre
GRIP = np.array([0.0, 0.0, 0.5 * BOX])
#: the table's tool orientation: the gripper pointing down (rotation by pi about x)
DOWN = np.diag([1.0, -1.0, -1.0])


@dataclass(frozen=True, eq=False)
class MovedGoalResult:
    """A run whose goal moved while it ran.

    Attributes:
        run: the closed-loop run.
        goal: the moved goal, per dimension that has one (discrete dimensions) [m].
        goal_error: distance of the measured tool from the moved goal at the end, over those
            dimensions [m].
        box_error: for a carry, the carried box's centre from the centre of the (moved) box it
            was put on, horizontally, once released and at rest [m] (else None).
    """

    run: ClosedLoopRun
    goal: dict[str, float]
    goal_error: float
    box_error: float | None = None


@dataclass(frozen=True, eq=False)
class ObstacleResult:
    """A wipe around an obstacle.

    Attributes:
        run: the closed-loop run with the avoidance term.
        gains: the gains :func:`~toolbox.execution.choose_gains` chose.
        clearance: the clearance asked for [m].
        planned: the clearance of the executor's own path, stepped alone [m].
        measured: the clearance of MuJoCo's tool (TCP) [m].
        without: the clearance of the same wipe without avoidance [m] (negative: through it).
    """

    run: ClosedLoopRun
    gains: AvoidanceGains
    clearance: float
    planned: float
    measured: float
    without: float


def moved_target_carry(
    models: Sequence[Primitive],
    scene: Scene,
    *,
    target: tuple[float, float],
    moved: tuple[float, float],
    when: float = 0.4,
    box: str = "box_0",
    onto: str = "box_1",
    settle: float = 3.0,
) -> MovedGoalResult:
    """Carry ``box`` onto the box ``onto``, which is moved from ``target`` to ``moved`` mid-carry.

    Args:
        models: fitted DMPs of the carried box's centre x, y, z in the table frame (a stacking
            demonstration, e.g. :func:`toolbox.datasets.stacking_demo`).
        scene: the UR5 with its gripper in the table scene.
        target: where the box below stands first (x, y) [m].
        moved: where it is put at ``when`` (x, y) [m]; the carry follows it.
        when: the fraction of the duration at which it is moved.
        box: the box carried (placed at the demonstration's start, gripped from the start).
        onto: the box it is put on (the other boxes are put aside).
        settle: seconds run after the executor is done.

    Returns:
        The result; ``box_error`` is the carried box's horizontal distance from the moved box
        below, after it is released and has come to rest.
    """
    ex = Executor(models, goal={"x": target[0], "y": target[1]})
    for i, other in enumerate(b for b in scene.box_names if b not in (box, onto)):
        scene.place_box(other, (0.25, -0.25 + 0.1 * i, 0.5 * BOX))
    scene.place_box(box, ex.position)
    scene.place_box(onto, (*target, 0.5 * BOX))
    goal = {"x": float(moved[0]), "y": float(moved[1])}

    def move(e: Executor) -> None:
        scene.place_box(onto, (*moved, 0.5 * BOX))
        e.set_goal(goal)

    events = [(0.0, lambda e: scene.set_grasp(box, True)), (when * ex.duration, move)]
    run = run_closed_loop(
        scene, ex, task_frame="table", rotation=DOWN, offset=GRIP, events=events, settle=settle
    )
    scene.set_grasp(box, False)
    for _ in range(round(0.5 / float(scene.model.opt.timestep))):
        mujoco.mj_step(scene.model, scene.data)
    placed = scene.box_position(box)[:2] - scene.box_position(onto)[:2]
    err = float(np.linalg.norm(run.tool[-1, :2] - np.array(moved)))
    return MovedGoalResult(run, goal, err, float(np.linalg.norm(placed)))


def moved_area_wipe(
    models: Sequence[Primitive],
    demo: Demonstration,
    scene: Scene,
    *,
    first: WordsArea,
    second: WordsArea,
    when: float = 0.4,
    mode: int = 1,
    settle: float = 3.0,
) -> MovedGoalResult:
    """Wipe ``first``; at ``when`` of the duration the words area becomes ``second``.

    Args:
        models: fitted DMPs of x and y on the board (the patterns of ``mode``).
        demo: the demonstration they were fitted to (read by the wiping request).
        scene: the UR5 with the eraser in the whiteboard scene.
        first: the words area at the start.
        second: the words area from ``when`` on.
        when: the fraction of the duration at which the area moves.
        mode: the wiping mode (1: x moves, y wipes; 2: the other way round).
        settle: seconds run after the executor is done.
    """
    a, b = wipe_request(mode, first, demo), wipe_request(mode, second, demo)
    ex = Executor(models, **a.kwargs())

    def move(e: Executor) -> None:
        e.set_goal(b.goal)
        e.set_amplitude(b.amplitude)

    run = run_closed_loop(
        scene, ex, task_frame="whiteboard", rotation=board_rotation(MODE_YAW[mode]),
        offset=(0.0, 0.0, -DEPTH), events=[(when * ex.duration, move)], settle=settle,
    )  # fmt: skip
    moving = [n for n in b.goal if n not in b.amplitude]  # the discrete dimension's goal
    goal = {n: b.goal[n] for n in moving}
    idx = [("x", "y").index(n) for n in moving]
    err = float(np.linalg.norm(run.tool[-1, idx] - np.array(list(goal.values()))))
    return MovedGoalResult(run, goal, err)


def obstacle_on_board(
    models: Sequence[Primitive],
    demo: Demonstration,
    scene: Scene,
    *,
    area: WordsArea,
    obstacle: SphereObstacle,
    clearance: float,
    mode: int = 1,
    budget: int = 12,
    seed: int = 0,
) -> ObstacleResult:
    """Wipe ``area`` around ``obstacle`` (centre on the board, x, y [m]) keeping ``clearance``.

    The gains are chosen by :func:`~toolbox.execution.choose_gains` on the executor alone
    (``budget`` evaluations), then the wipe runs in MuJoCo with them.
    """
    request = wipe_request(mode, area, demo)

    def make() -> Executor:
        return Executor(models, **request.kwargs())

    gains, planned = choose_gains(
        make, [obstacle], clearance, dt=0.004, axes=("x", "y"), budget=budget, seed=seed
    )
    without = clearance_of(make().run(0.004), [obstacle])
    ex = make()
    ex.coupling = ObstacleAvoidance([obstacle], gains, ex.scalar_names, axes=("x", "y"))
    run = run_closed_loop(
        scene, ex, task_frame="whiteboard", rotation=board_rotation(MODE_YAW[mode]),
        offset=(0.0, 0.0, -DEPTH), duration=ex.duration,
    )  # fmt: skip
    measured = clearance_of(run.tool[:, :2], [obstacle])
    return ObstacleResult(run, gains, clearance, planned, measured, without)
