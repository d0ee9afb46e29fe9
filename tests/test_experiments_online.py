"""Online execution in MuJoCo (closed loop): a carry and a wipe whose goals move, an obstacle."""

from __future__ import annotations

import numpy as np
import pytest

from toolbox.datasets import stacking_demo, whiteboard_demo
from toolbox.dmp import DiscreteDMP, RhythmicDMP
from toolbox.exceptions import InvalidParameterError
from toolbox.execution import Executor, SphereObstacle
from toolbox.experiments.online import (
    moved_area_wipe,
    moved_target_carry,
    obstacle_on_board,
    run_closed_loop,
)
from toolbox.experiments.shared.board_geometry import WordsArea
from toolbox.robot import Robot, Scene

AREA = WordsArea(0.15, 0.15, 0.40, 0.30)


@pytest.fixture(scope="module")
def wipe():
    demo = whiteboard_demo(1, 0, noise_m=0.0)
    models = [
        DiscreteDMP(20.0, 40).fit(demo.t, demo.column("x"), name="x"),
        RhythmicDMP(20.0, 40).fit(demo.t, demo.column("y"), name="y"),
    ]
    return demo, models, Scene(Robot.for_task("ur5", "whiteboard"), "whiteboard")


def test_the_box_follows_its_moved_target() -> None:
    demo = stacking_demo(0, noise_m=0.0)
    models = [DiscreteDMP(20.0, 30).fit(demo.t, demo.column(n), name=n) for n in "xyz"]
    scene = Scene(Robot.for_task("ur5", "table"), "table")
    res = moved_target_carry(models, scene, target=(0.10, 0.12), moved=(0.04, 0.16))
    assert res.goal_error < 1e-3  # the measured tool reaches the moved target within 1 mm
    assert res.box_error is not None and res.box_error < 0.01  # the box rests on the other
    assert res.run.velocity_jump_ratio <= 1.01  # no jump when the target moved
    assert res.run.largest_position_step < 2e-3  # [m] per 4 ms step
    assert res.run.tracking_error < 5e-3


def test_the_wipe_follows_its_moved_area(wipe) -> None:
    demo, models, scene = wipe
    second = WordsArea(0.20, 0.10, 0.50, 0.30)
    res = moved_area_wipe(models, demo, scene, first=AREA, second=second)
    assert res.goal == {"x": 0.5}
    assert res.goal_error < 1e-3
    assert res.run.velocity_jump_ratio <= 1.01
    late = res.run.set_points[res.run.t > 0.6 * demo.t[-1], 1]
    assert np.abs(late - 0.2).max() > 0.085  # strokes wider than the first area's (0.075)


def test_the_obstacle_is_avoided_with_the_chosen_clearance(wipe) -> None:
    demo, models, scene = wipe
    obstacle = SphereObstacle((0.30, 0.31, 0.0), 0.01)
    res = obstacle_on_board(
        models, demo, scene, area=AREA, obstacle=obstacle, clearance=0.03, budget=8
    )
    assert res.without < 0.03  # the plain wipe comes closer than asked
    assert res.planned >= 0.03
    assert res.measured >= 0.03  # MuJoCo's tool keeps the clearance too


PERIOD, CYCLES = 1.0, 5  # [s]: a board stroke repeated 5 times


@pytest.fixture(scope="module")
def panda_stroke():
    """The Panda (7 joints) wiping one closed stroke over and over, in closed loop."""
    robot = Robot.for_task("panda", "whiteboard")
    t = np.arange(251) / 250.0 * PERIOD
    x = 0.3 + 0.15 * np.sin(2 * np.pi * t / PERIOD)  # across the board [m]
    y = 0.2 + 0.08 * np.sin(4 * np.pi * t / PERIOD)  # up and down twice a cycle [m]
    models = [
        RhythmicDMP(20.0, 30, period=PERIOD).fit(t, x, name="x"),
        RhythmicDMP(20.0, 30, period=PERIOD / 2).fit(t, y, name="y"),
    ]
    tool = robot.task_frame("whiteboard").rotation.T @ robot.tool_rotation("whiteboard")
    return robot, models, Scene(robot, "whiteboard"), tool


def _cycle_starts(run) -> np.ndarray:
    """The commanded configurations at the start of cycles 2 .. CYCLES (CYCLES - 1, nq) [rad]."""
    at = [int(np.flatnonzero(np.isclose(run.t, c * PERIOD))[0]) for c in range(1, CYCLES)]
    assert np.abs(np.diff(run.set_points[at], axis=0)).max() < 1e-9  # the same set point
    return run.q[at]


def test_the_closed_loop_holds_a_seven_joint_arm_on_its_posture(panda_stroke) -> None:
    robot, models, scene, tool = panda_stroke
    drift = {}
    for gain in (0.05, 0.0):  # the default posture gain, and without the null-space term
        run = run_closed_loop(
            scene, Executor(models), task_frame="whiteboard", rotation=tool,
            duration=CYCLES * PERIOD, phase_stopping=False, posture_gain=gain,
        )  # fmt: skip
        q = _cycle_starts(run)
        drift[gain] = np.abs(q - q[0]).max(axis=1)  # after 1, 2, 3 cycles [rad]
        tcp, _ = robot.tcp_path(q)  # the drift is self-motion: the tool stays where it is
        assert np.linalg.norm(tcp - tcp[0], axis=1).max() < 1e-6  # [m]
    assert drift[0.05][-1] < 1e-6, drift  # 1e-14 rad measured: the arm repeats its cycle
    # without the term the arm slides along its self-motion, 0.6 mrad more every cycle
    assert np.all(np.diff(drift[0.0]) > 3e-4), drift
    assert drift[0.0][-1] > 1e-3, drift


def test_the_closed_loop_refuses_a_bad_posture_gain(panda_stroke) -> None:
    _, models, scene, tool = panda_stroke
    with pytest.raises(InvalidParameterError, match=r"posture_gain must lie in \[0, 1\)"):
        run_closed_loop(
            scene, Executor(models), task_frame="whiteboard", rotation=tool, posture_gain=1.5
        )
