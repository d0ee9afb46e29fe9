"""Online execution in MuJoCo (closed loop): a carry and a wipe whose goals move, an obstacle."""

from __future__ import annotations

import numpy as np
import pytest

from toolbox.datasets import stacking_demo, whiteboard_demo
from toolbox.dmp import DiscreteDMP, RhythmicDMP
from toolbox.execution import SphereObstacle
from toolbox.experiments.online import moved_area_wipe, moved_target_carry, obstacle_on_board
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
