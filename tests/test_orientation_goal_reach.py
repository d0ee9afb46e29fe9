"""A turn of the tool that returns to its start must still reach a new goal orientation.

The discrete quaternion DMP of such a turn (``"range"`` scaling: the angle from start to goal
below 0.1 of the angular range) keeps its forcing term for a new goal, so only the spring turns
its end there, and the end misses ``end_miss(alpha_z)`` of the goal change as a position does
(:mod:`toolbox.learning.goal_reach`). Before the floor, ``learn`` picked alpha_z 8.9 to 12.4 on
the turns below (budget 8, seeds 0-2) and their ends missed 1.4 % to 6.4 % of a 30 degree change.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_analysis_orientation import turn

import toolbox as tb
from toolbox.dmp import DiscreteQuaternionDMP
from toolbox.dmp.orientation_primitive import log_error
from toolbox.dmp.quaternion import angle_between
from toolbox.exceptions import ToolboxWarning
from toolbox.learning.goal_reach import ALPHA_Z_FLOOR, END_MISS, end_miss
from toolbox.learning.preprocessing import Preprocessing

FAST = Preprocessing(rate_hz=200.0)
NAMES = ("qw", "qx", "qy", "qz")
CHANGE = 30.0  # the new goal's angle from the demonstrated one [degrees]


def out_and_back(seed: int = 0, seconds: float = 3.0, degrees: float = 60.0):
    """A 30 Hz turn of ``degrees`` about a tilted axis, held a while and back, 0.5 degree noise."""
    t = np.arange(0.0, seconds, 1.0 / 30.0)
    bump = np.clip(1.6 * np.sin(np.pi * t / seconds) ** 2, 0.0, 1.0)
    axis = np.array([0.2, 0.3, 1.0]) / math.sqrt(1.13)
    rot = Rotation.from_rotvec(np.outer(bump * math.radians(degrees), axis))
    noise = Rotation.from_rotvec(
        np.random.default_rng(seed).normal(0.0, math.radians(0.5), (t.size, 3))
    )
    q = (noise * rot * Rotation.from_euler("x", 10, degrees=True)).as_quat(scalar_first=True)
    return t, q


def _new_goal(goal: np.ndarray, degrees: float = CHANGE) -> np.ndarray:
    turned = Rotation.from_euler("y", degrees, degrees=True) * Rotation.from_quat(
        goal, scalar_first=True
    )
    return np.asarray(turned.as_quat(scalar_first=True))


def _end_miss_degrees(skill: tb.Skill) -> float:
    o = skill.orientation
    assert o is not None
    goal = _new_goal(o.dmp.goal_)
    end = skill.generalize(goal={"q": tuple(goal)}).Y[-1, -4:]
    return math.degrees(float(angle_between(end, goal)))


@pytest.mark.parametrize("alpha_z", [0.5, 4.0, ALPHA_Z_FLOOR, 30.0])
def test_a_turn_out_and_back_misses_what_the_spring_leaves(alpha_z: float) -> None:
    """The formula against the quaternion DMP's integrator: the end's log error to the new goal
    minus the reproduction's to the old one is end_miss(alpha_z) of the change of e(0)."""
    t = np.linspace(0.0, 2.0, 401)
    bump = np.sin(np.pi * t / 2.0) ** 2
    rot = Rotation.from_rotvec(np.outer(bump, [0.3, -0.2, 0.8]))
    q = rot.as_quat(scalar_first=True)
    dmp = DiscreteQuaternionDMP(alpha_z, 20).fit(t, q)
    assert dmp.scaling_ == "range"
    goal = _new_goal(dmp.goal_)
    e_gen = log_error(goal, dmp.rollout(goal=goal).y[-1:])[0]
    e_rep = log_error(dmp.goal_, dmp.rollout().y[-1:])[0]
    change = log_error(goal, dmp.start_[None, :])[0] - log_error(dmp.goal_, dmp.start_[None, :])[0]
    share = float(np.linalg.norm(e_gen - e_rep) / np.linalg.norm(change))
    assert share == pytest.approx(end_miss(alpha_z), abs=2e-4)


def test_a_learned_turn_out_and_back_reaches_a_new_goal() -> None:
    """Without the floor: alpha_z 9.3, the end 1.6 degrees (5.3 %) from a goal 30 degrees away."""
    t, q = out_and_back(seed=0)
    skill = tb.learn(tb.Demonstration(t, q, NAMES), budget=6, seed=0, preprocess=FAST, n_jobs=1)
    o = skill.orientation
    assert o is not None and o.pattern == "discrete" and o.dmp.scaling_ == "range" and o.verified
    assert o.dmp.alpha_z >= ALPHA_Z_FLOOR * (1 - 1e-9)
    # the reproduction ends on its goal (0.01 degree), so the miss is the spring's 1 %
    assert _end_miss_degrees(skill) <= 1.5 * END_MISS * CHANGE


def test_several_turns_out_and_back_are_searched_from_the_floor() -> None:
    demos = [tb.Demonstration(*out_and_back(seed=s), NAMES) for s in (1, 2)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ToolboxWarning)
        skill = tb.learn(demos, budget=6, seed=0, preprocess=FAST, n_jobs=1)
    o = skill.orientation
    assert o is not None and o.pattern == "discrete" and o.dmp.scaling_ == "range"
    assert o.dmp.alpha_z >= ALPHA_Z_FLOOR * (1 - 1e-9)
    assert _end_miss_degrees(skill) <= 1.5 * END_MISS * CHANGE


def _learn_in_a_low_box(t: np.ndarray, q: np.ndarray) -> tuple[tb.Skill, list[str]]:
    """The skill learned with alpha_z in [0.01, 5], and the messages of the warnings it gave."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        skill = tb.learn(
            tb.Demonstration(t, q, NAMES),
            budget=5,
            preprocess=FAST,
            n_jobs=1,
            alpha_bounds=(0.01, 5.0),
        )
    return skill, [str(w.message) for w in caught if issubclass(w.category, ToolboxWarning)]


def test_a_box_below_the_floor_is_kept_with_a_warning() -> None:
    skill, texts = _learn_in_a_low_box(*out_and_back(seed=0))
    o = skill.orientation
    assert o is not None and o.dmp.alpha_z <= 5.0
    miss = [m for m in texts if "ends where it started" in m]
    assert len(miss) == 1, texts
    assert miss[0].startswith("the orientation (qw, qx, qy, qz) ends where it started")
    assert "--alpha-max" in miss[0] and f"{end_miss(5.0):.0%}" in miss[0]
    # and the skill does miss that share of a new goal, as the warning says
    assert _end_miss_degrees(skill) >= 0.9 * end_miss(5.0) * CHANGE


def test_a_turn_to_another_orientation_keeps_the_box() -> None:
    """A turn from one orientation to another (``"goal"`` scaling) reaches every new goal."""
    skill, texts = _learn_in_a_low_box(*turn(seconds=3.0))
    o = skill.orientation
    assert o is not None and o.dmp.scaling_ == "goal" and o.dmp.alpha_z <= 5.0
    assert not [m for m in texts if "ends where it started" in m]
    assert _end_miss_degrees(skill) <= 0.5
