"""The rotated stack: carries with a yaw turn learned with orientation, boxes placed turned.

One quick run (two demonstrations, budget 5, no rendering) is shared by the tests; a plan whose
gripper never turns shows that the placed yaw is really measured in MuJoCo.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from toolbox.exceptions import InvalidParameterError
from toolbox.experiments.settings import ExperimentSettings
from toolbox.experiments.shared.orientation_errors import quaternions_of
from toolbox.experiments.stacking.execution import execute_stack
from toolbox.experiments.stacking.plan import plan_stack
from toolbox.experiments.stacking.rotated import rotated_demonstration, run_stacking_rotated
from toolbox.experiments.stacking.task import DEFAULT_ORDER, DEFAULT_POSITIONS, DEFAULT_YAWS_DEG
from toolbox.experiments.stacking.yaw import cube_yaw_error, turn_between, yaw_of, yaw_quaternion

#: the turns written by scripts/make_demonstrations.py (YAW_TURNS_DEG)
TURNS_DEG = (40.0, -35.0, 60.0, -50.0, 30.0, -45.0, 55.0, -25.0)


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    out = tmp_path_factory.mktemp("rotated") / "report"
    settings = ExperimentSettings(budget=5, demonstrations=2, render=False)
    return run_stacking_rotated(out, settings)


def test_the_bundled_carries_turn_the_box() -> None:
    for number, turn in enumerate(TURNS_DEG, start=1):
        demo = rotated_demonstration(number)
        assert demo.names == ("x", "y", "z", "qw", "qx", "qy", "qz")
        q = quaternions_of(demo)
        assert np.abs(np.linalg.norm(q, axis=1) - 1.0).max() < 1e-8
        yaw = np.degrees(yaw_of(q))
        assert abs(yaw[0]) < 1.5 and abs(yaw[-1] - turn) < 1.5, (number, yaw[0], yaw[-1])


def test_yaw_helpers() -> None:
    for yaw in (-1.2, -0.3, 0.0, 0.7, 1.5):
        assert float(yaw_of(yaw_quaternion(yaw))) == pytest.approx(yaw, abs=1e-12)
    assert math.degrees(cube_yaw_error(math.radians(31.0), math.radians(30.0))) == pytest.approx(1)
    assert math.degrees(cube_yaw_error(math.radians(-59.0), math.radians(30.0))) == pytest.approx(1)
    assert math.degrees(cube_yaw_error(math.radians(70.0), math.radians(30.0))) == pytest.approx(40)
    path = turn_between(yaw_quaternion(0.2), yaw_quaternion(-0.4), np.linspace(0.0, 1.0, 5))
    np.testing.assert_allclose(yaw_of(path), np.linspace(0.2, -0.4, 5), atol=1e-12)


def test_rotated_stack_meets_its_criteria(result) -> None:
    assert result.passed, result.criteria
    assert result.discrete == len(result.rows) == 8  # x, y, z and q of both demonstrations
    assert max(result.reproduction_deg.values()) <= 1.0
    assert max(result.goal_errors_deg.values()) <= 0.5
    assert result.norm_error <= 1e-9
    assert result.ik_orientation_error <= 0.01
    assert result.panda is not None, result.panda_failure  # full-pose IK on the Panda too
    assert result.panda.ik.orientation_error.max() <= 0.01
    assert result.panda.ik.position_error.max() <= 1e-3
    assert result.report is not None and result.report.passed, result.report.summary()
    assert set(result.yaw_errors_deg) == set(DEFAULT_ORDER)
    for box, error in result.yaw_errors_deg.items():
        assert abs(error) <= 3.0, (box, error)
    for box, (horizontal, vertical) in result.errors.items():
        assert horizontal <= 0.01 and vertical <= 0.005, (box, horizontal, vertical)
    for move in result.plan.moves:  # the carry ends turned as asked
        end = math.degrees(float(yaw_of(quaternions_of(move.path)[-1])))
        assert end == pytest.approx(DEFAULT_YAWS_DEG[move.box], abs=0.5)
    folder = result.out_dir
    for name in ("report.md", "report.html", "moves.csv", "yaw.png", "success_criteria.csv"):
        assert (folder / name).is_file(), name
    assert "placed boxes' yaw against the plan" in (folder / "report.md").read_text()


def test_a_gripper_that_never_turns_is_seen(result) -> None:
    """The same plan with the gripper held at rest: the boxes end unturned, and MuJoCo shows it."""
    yaws = {b: math.radians(v) for b, v in DEFAULT_YAWS_DEG.items()}
    plan = plan_stack(result.skills, DEFAULT_POSITIONS, DEFAULT_ORDER, yaws=yaws)
    still = np.tile(yaw_quaternion(0.0), (plan.t.size, 1))
    unturned = type(plan)(plan.t, plan.tcp, plan.grasps, plan.moves, plan.targets, still, plan.yaws)
    run = execute_stack(unturned, DEFAULT_POSITIONS)
    assert run.report is not None
    for box, yaw in DEFAULT_YAWS_DEG.items():
        assert math.degrees(run.yaw_errors[box]) == pytest.approx(-yaw, abs=3.0), box


def test_bad_task_is_refused_before_learning(tmp_path: Path) -> None:
    out = tmp_path / "s"
    with pytest.raises(InvalidParameterError, match=r"yaw of 'box_1'"):
        run_stacking_rotated(out, yaws_deg={"box_0": 10.0, "box_3": 20.0, "box_1": 120.0})
    with pytest.raises(InvalidParameterError, match=r"yaw of 'box_3'"):
        run_stacking_rotated(out, yaws_deg={"box_0": 10.0, "box_1": 20.0})
    with pytest.raises(InvalidParameterError, match=r"yaw of 'box_0'"):
        run_stacking_rotated(out, yaws_deg={"box_0": "a", "box_3": 0.0, "box_1": 0.0})
    plain = rotated_demonstration(1).select(("x", "y", "z"))
    with pytest.raises(InvalidParameterError, match="no orientation"):
        run_stacking_rotated(out, demonstrations={1: plain})
    with pytest.raises(InvalidParameterError, match="1 to 8"):
        rotated_demonstration(9)
    assert not out.exists()
