"""Stacking: the choice of skill per move, the plan, and four boxes stacked in MuJoCo.

The skills here are stand-ins with a known path (minimum-jerk x, y; z lifted over 0.16 m and set
down one box higher), so the robot side is tested without learning.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

import toolbox as tb
from toolbox.exceptions import InvalidParameterError
from toolbox.experiments.stacking import run_stacking
from toolbox.experiments.stacking.execution import execute_stack
from toolbox.experiments.stacking.plan import choose_skill, clearances, plan_stack
from toolbox.experiments.stacking.task import (
    BOX,
    DEFAULT_ORDER,
    DEFAULT_POSITIONS,
    TOLERANCE_XY,
)


@dataclass
class End:
    start: float
    goal: float


class Carry:
    """A box-moving skill stand-in: start -> goal with a lift, goal scaling on z like a DMP."""

    def __init__(self, delta: tuple[float, float]) -> None:
        self.delta = delta

    def __getitem__(self, name: str) -> End:
        d = {"x": self.delta[0], "y": self.delta[1], "z": BOX}[name]
        return End(0.0, d)

    def generalize(self, *, start: dict[str, float], goal: dict[str, float]) -> tb.Demonstration:
        t = np.linspace(0.0, 3.0, 301)
        u = np.clip((t - 0.5) / 2.0, 0.0, 1.0)
        s = u**3 * (10 - 15 * u + 6 * u**2)
        xy = [start[n] + (goal[n] - start[n]) * s for n in ("x", "y")]
        rise = np.sin(np.pi * s) * 0.135 * (goal["z"] - start["z"]) / BOX  # scales with the goal
        z = start["z"] + (goal["z"] - start["z"]) * s + rise
        return tb.Demonstration(t, np.column_stack([*xy, z]), ("x", "y", "z"))


def test_choose_skill_takes_the_most_similar_move() -> None:
    skills = {1: Carry((0.25, 0.22)), 2: Carry((-0.22, 0.23)), 3: Carry((0.33, -0.20))}
    start, goal = np.array([-0.15, -0.12, 0.025]), np.array([0.05, 0.02, 0.075])
    assert choose_skill(skills, start, goal) == 1  # (+0.20, +0.14): like demonstration 1
    assert choose_skill(skills, goal, start) == 2  # (-0.20, -0.14): one direction reversed, as 3
    start2, goal2 = np.array([-0.12, 0.16, 0.025]), np.array([0.05, 0.02, 0.075])
    assert choose_skill(skills, start2, goal2) == 3  # (+0.17, -0.14): same directions as 3


def test_plan_is_continuous_and_grasps_at_the_boxes() -> None:
    skills = {1: Carry((0.2, 0.2)), 2: Carry((-0.2, 0.2)), 3: Carry((0.2, -0.2))}
    plan = plan_stack(skills, DEFAULT_POSITIONS, DEFAULT_ORDER)
    assert np.all(np.diff(plan.t) > 0)
    step = np.linalg.norm(np.diff(plan.tcp, axis=0), axis=1)
    assert step.max() < 0.01  # no jump: at most 1 cm per 4 ms sample
    assert [g.attach for g in plan.grasps] == [True, False] * 3
    for g, box in zip(plan.grasps[::2], DEFAULT_ORDER[1:], strict=True):
        k = int(np.argmin(np.abs(plan.t - g.time)))
        np.testing.assert_allclose(plan.tcp[k, :2], DEFAULT_POSITIONS[box], atol=1e-6)
        assert plan.tcp[k, 2] == pytest.approx(BOX, abs=1e-6)  # on the box's top face
    for level, box in enumerate(DEFAULT_ORDER):
        assert plan.targets[box][2] == pytest.approx(BOX / 2 + BOX * level)
    with pytest.raises(InvalidParameterError, match="at least two"):
        plan_stack(skills, DEFAULT_POSITIONS, ["box_0"])
    with pytest.raises(InvalidParameterError, match="no position"):
        plan_stack(skills, {"box_0": (0, 0)}, ["box_0", "box_1"])


def test_four_boxes_are_stacked_in_mujoco() -> None:
    skills = {1: Carry((0.2, 0.2)), 2: Carry((-0.2, 0.2)), 3: Carry((0.2, -0.2))}
    plan = plan_stack(skills, DEFAULT_POSITIONS, DEFAULT_ORDER)
    run = execute_stack(plan, DEFAULT_POSITIONS)
    assert run.report is not None, run.failure
    assert run.report.passed, run.report.summary()
    assert not run.report.collisions
    for box, (horizontal, vertical) in run.errors.items():
        assert horizontal < TOLERANCE_XY and vertical < 0.005, (box, horizontal, vertical)
    base = np.array(DEFAULT_POSITIONS[DEFAULT_ORDER[0]])
    top = run.report.boxes[DEFAULT_ORDER[-1]]
    np.testing.assert_allclose(top[:2], base, atol=0.01)
    assert top[2] == pytest.approx(3.5 * BOX, abs=0.005)  # three boxes below it


def test_boxes_left_where_they_were_are_not_stacked() -> None:
    """Without the carries (grasps never switched on) the boxes stay: the check must see it."""
    skills = {1: Carry((0.2, 0.2)), 2: Carry((-0.2, 0.2)), 3: Carry((0.2, -0.2))}
    plan = plan_stack(skills, DEFAULT_POSITIONS, DEFAULT_ORDER)
    no_grasp = type(plan)(plan.t, plan.tcp, (), plan.moves, plan.targets)
    run = execute_stack(no_grasp, DEFAULT_POSITIONS)
    assert run.report is not None
    moved = [b for b, (h, _) in run.errors.items() if h > TOLERANCE_XY]
    assert set(moved) == set(DEFAULT_ORDER[1:]), run.errors
    for box in DEFAULT_ORDER[1:]:
        np.testing.assert_allclose(run.report.boxes[box][:2], DEFAULT_POSITIONS[box], atol=0.01)


def test_run_stacking_refuses_a_bad_task_before_learning(tmp_path: Path) -> None:
    with pytest.raises(InvalidParameterError, match="unknown boxes"):
        run_stacking(tmp_path / "s", positions={**DEFAULT_POSITIONS, "box_9": (0.0, 0.0)})
    with pytest.raises(InvalidParameterError, match="at least two"):
        run_stacking(tmp_path / "s", order=("box_0",))
    with pytest.raises(InvalidParameterError, match=r"\(x, y\)"):
        run_stacking(tmp_path / "s", positions={**DEFAULT_POSITIONS, "box_0": ("a", 0.0)})
    assert not (tmp_path / "s").exists()


def test_clearances_see_a_box_in_the_way() -> None:
    skills = {1: Carry((0.2, 0.2)), 2: Carry((-0.2, 0.2)), 3: Carry((0.2, -0.2))}
    plan = plan_stack(skills, DEFAULT_POSITIONS, DEFAULT_ORDER)
    gaps = clearances(plan, DEFAULT_POSITIONS)
    assert set(gaps) == set(DEFAULT_ORDER[1:])
    for gap in gaps.values():
        assert gap.others > 0.02  # at least 2 cm from every box it does not land on
        assert gap.landing == pytest.approx(0.0, abs=1e-9)  # sets down exactly on the box below
    crowded = {**DEFAULT_POSITIONS, "box_3": (-0.12, -0.10)}  # 3 cm beside box_0's start
    plan = plan_stack(skills, crowded, DEFAULT_ORDER)
    assert clearances(plan, crowded)["box_0"].others < 0.0  # box_0 would hit box_3 on the way
