"""The user path on real recordings (``data/real``): learn, then generalise to a new goal.

A discrete motion that returns to its start (``"range"`` scaling) is moved to a new goal by the
spring alone, so ``learn`` searches alpha_z from :data:`ALPHA_Z_FLOOR` up
(:mod:`toolbox.learning.goal_reach`); before, the search picked alpha_z = 0.01 on the GunPoint
recording below and the generalised hand ended where the demonstration did.

Also: the search box given (``alpha_bounds``, ``nfs_bounds``; ``--alpha-min`` ... in the CLI)
reaches every search, of several recordings and of an orientation too.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from test_analysis_orientation import turn

import toolbox as tb
from toolbox.cli import main
from toolbox.dmp import DiscreteDMP
from toolbox.exceptions import PatternAmbiguityWarning, ToolboxWarning
from toolbox.learning.goal_reach import ALPHA_Z_FLOOR, END_MISS, end_miss

REAL = Path(__file__).resolve().parents[1] / "data" / "real"
#: a hand tracked in video (30 Hz, 5 s): it rises, points for a second and comes back
GUNPOINT = REAL / "gunpoint" / "point_32.csv"


def test_floor_is_where_the_end_misses_one_percent_of_a_goal_change() -> None:
    assert end_miss(ALPHA_Z_FLOOR) == pytest.approx(END_MISS, rel=1e-9)
    assert end_miss(0.99 * ALPHA_Z_FLOOR) > END_MISS > end_miss(1.01 * ALPHA_Z_FLOOR)


@pytest.mark.parametrize("alpha_z", [0.01, 2.0, ALPHA_Z_FLOOR, 30.0])
def test_end_miss_is_what_the_integrator_gives(alpha_z: float) -> None:
    """The formula against the DMP's exact integrator, on a bump that ends where it started."""
    t = np.linspace(0.0, 2.0, 401)
    y = 0.3 + 0.2 * np.sin(np.pi * t / 2.0) ** 2
    dmp = DiscreteDMP(alpha_z=alpha_z, nfs=20).fit(t, y)
    assert dmp.scaling_ == "range"
    shift = 0.25
    moved = dmp.rollout(goal=dmp.goal_ + shift).y[-1] - dmp.rollout().y[-1]
    assert (shift - moved) / shift == pytest.approx(end_miss(alpha_z), abs=2e-4)


def test_cli_skill_of_a_return_motion_reaches_a_new_goal(tmp_path: Path) -> None:
    skill_path, traj_path = tmp_path / "skill.json", tmp_path / "traj.csv"
    argv = ["learn", str(GUNPOINT), "-o", str(skill_path), "--budget", "6", "--jobs", "1"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        assert main([*argv, "--quiet"]) == 0
    skill = tb.load_skill(skill_path)
    (d,) = skill.dimensions
    assert d.pattern == "discrete" and d.scaling == "range"
    assert d.alpha_z >= ALPHA_Z_FLOOR * (1 - 1e-9)
    demo = tb.Demonstration.from_csv(GUNPOINT)
    shift = 0.3 * float(np.ptp(demo.Y))
    goal = d.goal + shift
    assert main(["generalize", str(skill_path), "-o", str(traj_path), f"--goal=hand_x={goal}"]) == 0
    end = tb.Demonstration.from_csv(traj_path).column("hand_x")[-1]
    assert abs(end - goal) <= 1.5 * END_MISS * shift  # the reproduction itself ends on its goal


def test_a_box_below_the_floor_is_kept_with_a_warning() -> None:
    demo = tb.Demonstration.from_csv(GUNPOINT)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        skill = tb.learn(demo, budget=6, n_jobs=1, alpha_bounds=(0.01, 5.0))
    assert skill.dimensions[0].alpha_z <= 5.0
    texts = [str(w.message) for w in caught if issubclass(w.category, ToolboxWarning)]
    miss = [m for m in texts if "ends where it started" in m]
    assert len(miss) == 1 and "--alpha-max" in miss[0] and f"{end_miss(5.0):.0%}" in miss[0]


def test_skill_of_several_return_motions_reaches_a_new_goal() -> None:
    demos = [
        tb.Demonstration.from_csv(GUNPOINT.with_name(f)) for f in ("point_32.csv", "point_39.csv")
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        skill = tb.learn(demos, budget=6)
    (d,) = skill.dimensions
    assert d.pattern == "discrete" and d.scaling == "range"
    assert d.alpha_z >= ALPHA_Z_FLOOR * (1 - 1e-9)
    shift = 0.3 * float(np.ptp(skill.reproduce().Y))
    end = skill.generalize(goal={"hand_x": d.goal + shift}).column("hand_x")[-1]
    assert abs(end - (d.goal + shift)) <= 1.5 * END_MISS * shift


def test_several_recordings_are_searched_in_the_box_given() -> None:
    """The box reached only the one-recording search before; the skill recorded it all the same."""
    t = np.linspace(0.0, 2.0, 201)
    demos = [
        tb.Demonstration(t, np.column_stack([a * t**2, np.sin(np.pi * t) ** 2]), ("x", "y"))
        for a in (1.0, 1.1, 0.9)
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ToolboxWarning)
        skill = tb.learn(demos, budget=6, alpha_bounds=(2.0, 4.0), nfs_bounds=(5, 9))
    for d in skill.dimensions:
        assert 2.0 <= d.alpha_z <= 4.0 and 5 <= d.nfs <= 9, (d.name, d.alpha_z, d.nfs)


@pytest.mark.parametrize("several", [False, True])
def test_the_orientation_is_searched_in_the_box_given(several: bool) -> None:
    """The orientation's search used the paper's box whatever was given, one recording or more."""
    demos = []
    for seed in (0, 1) if several else (0,):
        t, q = turn(seconds=2.0, seed=seed)
        x = 0.1 + 0.2 * t / t[-1]
        demos.append(tb.Demonstration(t, np.column_stack([x, q]), ("x", "qw", "qx", "qy", "qz")))
    fast = tb.learning.Preprocessing(rate_hz=200.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ToolboxWarning)
        skill = tb.learn(
            demos if several else demos[0],
            budget=5,
            preprocess=fast,
            n_jobs=1,
            alpha_bounds=(2.0, 4.0),
            nfs_bounds=(5, 9),
        )
    o = skill.orientation
    assert o is not None and 2.0 <= o.alpha_z <= 4.0 and 5 <= o.nfs <= 9, (o.alpha_z, o.nfs)


#: ankle, thigh and trunk accelerometers of a walk (64 Hz, 10 s, milli-g); the thigh's vertical
DAPHNET = REAL / "daphnet" / "walk_00.csv"


@pytest.fixture(scope="module")
def thigh() -> tb.Demonstration:
    return tb.Demonstration.from_csv(DAPHNET).select(["leg_vert"])


def test_a_real_walk_is_verified_rhythmic(thigh: tb.Demonstration) -> None:
    """Its reproduction drifts out of phase with the walk and the 5 Hz filter removes more than
    it keeps: with that put back at the walk's phase beside the generalised runs, the runs read
    as noise and the right pattern was reported as not verified."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        skill = tb.learn(thigh, budget=6, n_jobs=1)
    (d,) = skill.dimensions
    assert d.pattern == "rhythmic"
    assert d.verification.generalized_patterns == ("rhythmic", "rhythmic")
    assert d.verified


@pytest.mark.parametrize("case", ["walk as discrete", "stroke as rhythmic"])
def test_a_wrong_pattern_on_a_real_recording_is_not_verified(
    case: str, thigh: tb.Demonstration
) -> None:
    demo = thigh if case == "walk as discrete" else tb.Demonstration.from_csv(GUNPOINT)
    wrong = "discrete" if case == "walk as discrete" else "rhythmic"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ToolboxWarning)
        skill = tb.learn(demo, budget=6, n_jobs=1, patterns={demo.names[0]: wrong})
    (d,) = skill.dimensions
    assert d.pattern == wrong
    assert not d.verification.pattern_kept and not d.verified
