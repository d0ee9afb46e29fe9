"""learn() with an orientation group (qw..qz): one quaternion DMP, generalisation, skill files."""

import json
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_analysis_orientation import turn, wrist

import toolbox as tb
from toolbox.dmp.quaternion import angle_between
from toolbox.dmp.quaternion_errors import NotARotationError, OrientationFlipError, QuaternionError
from toolbox.exceptions import InvalidParameterError, NamesMismatchError, SkillFileError
from toolbox.learning.preprocessing import Preprocessing

FAST = Preprocessing(rate_hz=200.0)  # the paper's filter, resampled to 200 Hz: small tests
NAMES = ("x", "qw", "qx", "qy", "qz")


def _demo(t, q):
    x = 0.1 + 0.2 * t / t[-1]
    return tb.Demonstration(t, np.column_stack([x, q]), NAMES)


@pytest.fixture(scope="module")
def turn_skill():
    t, q = turn(seconds=3.0)
    return t, q, tb.learn(_demo(t, q), budget=5, seed=0, preprocess=FAST, n_jobs=1)


def _rms_degrees(skill, t, q):
    rep = skill.reproduce()
    ref = np.column_stack([np.interp(rep.t, t, q[:, i]) for i in range(4)])
    ref /= np.linalg.norm(ref, axis=1, keepdims=True)
    return math.degrees(float(np.sqrt(np.mean(angle_between(rep.Y[:, 1:], ref) ** 2)))), rep


def test_a_turn_is_learned_as_one_discrete_orientation(turn_skill):
    t, q, skill = turn_skill
    assert [d.name for d in skill.dimensions] == ["x"]
    assert skill.names == NAMES
    o = skill.orientation
    assert o is not None and o.pattern == "discrete" and o.verified
    assert o.weights.shape == (o.nfs, 3)
    rms, rep = _rms_degrees(skill, t, q)
    assert rms <= 1.0  # against the noisy 30 Hz recording (0.5 degree noise)
    assert rep.names == NAMES
    assert np.abs(np.linalg.norm(rep.Y[:, 1:], axis=1) - 1.0).max() <= 1e-9
    assert "orientation (qw..qz): discrete(" in skill.describe()


def test_new_goal_orientation_within_half_a_degree(turn_skill):
    _, _, skill = turn_skill
    for euler in ([0, 0, 150], [20, -10, 60]):
        g = Rotation.from_euler("xyz", euler, degrees=True).as_quat(scalar_first=True)
        out = skill.generalize(goal={"x": 0.5, "q": tuple(g)}, duration=4.0)
        assert math.degrees(float(angle_between(out.Y[-1, 1:], g))) <= 0.5
        assert abs(out.Y[-1, 0] - 0.5) < 1e-3
        assert np.abs(np.linalg.norm(out.Y[:, 1:], axis=1) - 1.0).max() <= 1e-9
        assert out.t[-1] - out.t[0] == pytest.approx(4.0)


def test_skill_file_round_trip_and_schema(turn_skill, tmp_path):
    _, _, skill = turn_skill
    path = tmp_path / "turn.json"
    skill.save(path)
    data = json.loads(path.read_text())
    assert data["schema_version"] == 4 and data["orientation"]["dmp"]["pattern"] == "discrete"
    back = tb.load_skill(path)
    assert back.orientation is not None and back.orientation.verified
    np.testing.assert_array_equal(back.reproduce().Y, skill.reproduce().Y)
    # a hostile orientation state is refused with the field's path
    bad = json.loads(path.read_text())
    bad["orientation"]["dmp"]["weights"][0] = [1e300, 0.0, 0.0]
    path.write_text(json.dumps(bad))
    with pytest.raises(SkillFileError, match=r"orientation\.dmp: .*'weights' must lie within"):
        tb.load_skill(path)
    bad["orientation"]["dmp"]["goal"] = [3.0, 0.0, 0.0, 0.0]
    bad["orientation"]["dmp"]["weights"][0] = [0.0, 0.0, 0.0]
    path.write_text(json.dumps(bad))
    with pytest.raises(SkillFileError, match="'goal' must be a unit quaternion"):
        tb.load_skill(path)


def test_schema_2_files_without_orientation_still_load(tmp_path):
    t = np.linspace(0, 1, 101)
    skill = tb.learn(
        tb.Demonstration(t, np.sin(t), ("x",)), budget=5, seed=0, preprocess=False, n_jobs=1
    )
    data = skill.to_dict()
    assert data["orientation"] is None
    del data["orientation"]
    for d in data["dimensions"]:  # schema 4's members and votes, unknown to schema 2
        del d["members"], d["votes"]
    data["schema_version"] = 2
    (tmp_path / "v2.json").write_text(json.dumps(data))
    back = tb.load_skill(tmp_path / "v2.json")
    assert back.orientation is None and back.names == ("x",)
    with pytest.raises(NamesMismatchError, match="has none"):
        back.generalize(goal={"q": (1.0, 0.0, 0.0, 0.0)})


def test_a_wrist_oscillation_is_learned_as_a_rhythmic_orientation():
    t, q = wrist(seconds=8.0)  # 5 periods: a rhythmic demonstration shows 4 whole cycles or more
    skill = tb.learn(_demo(t, q), budget=5, seed=0, preprocess=FAST, n_jobs=1)
    o = skill.orientation
    assert o is not None and o.pattern == "rhythmic", skill.describe()
    assert o.period == pytest.approx(1.6, abs=0.05)
    rms, _ = _rms_degrees(skill, t, q)
    assert rms <= 1.0
    full, half = skill.reproduce(), skill.generalize(amplitude={"q": 0.5})
    late = full.t > 1.0  # after the start transient
    reach_full = np.degrees(angle_between(full.Y[late, 1:], o.goal)).max()
    reach_half = np.degrees(angle_between(half.Y[late, 1:], o.goal)).max()
    assert reach_full == pytest.approx(20.0, abs=1.5)  # +-20 degrees about the anchor
    assert reach_half / reach_full == pytest.approx(0.5, abs=0.03)


# --- bad input ----------------------------------------------------------------------------------
def test_bad_orientation_input_is_refused_before_learning():
    t, q = turn(seconds=2.0)
    partial = tb.Demonstration(t, q[:, :3], ("qw", "qx", "qy"))
    with pytest.raises(QuaternionError, match="found qw, qx, qy but not qz"):
        tb.learn(partial, budget=5)
    flipped = q.copy()
    flipped[20:] = (
        Rotation.from_euler("y", 180, degrees=True) * Rotation.from_quat(q[20:], scalar_first=True)
    ).as_quat(scalar_first=True)
    with pytest.raises(OrientationFlipError, match="between samples 19 and 20"):
        tb.learn(_demo(t, flipped), budget=5)
    with pytest.raises(QuaternionError, match=r"more than 0\.1 from 1"):
        tb.learn(_demo(t, q * 1.5), budget=5)
    with pytest.raises(InvalidParameterError, match="part of the orientation"):
        tb.learn(_demo(t, q), budget=5, patterns={"qw": "discrete"})
    with pytest.raises(InvalidParameterError, match="orientation 'q' must be one of"):
        tb.learn(_demo(t, q), budget=5, patterns={"q": "circular"})


def test_generalize_refuses_a_goal_that_is_not_a_rotation(turn_skill):
    _, _, skill = turn_skill
    for goal in ((1.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0), (np.nan, 0.0, 0.0, 1.0), "up"):
        with pytest.raises(NotARotationError, match="goal orientation"):
            skill.generalize(goal={"q": goal})
    with pytest.raises(InvalidParameterError, match="rhythmic orientation only"):
        skill.generalize(amplitude={"q": 2.0})
    with pytest.raises(NamesMismatchError, match="the orientation is 'q'"):
        skill.generalize(goal={"qw": 1.0})


def test_cli_generalize_goal_q(turn_skill, tmp_path, capsys):
    from toolbox.cli import main

    _, _, skill = turn_skill
    skill.save(tmp_path / "s.json")
    g = Rotation.from_euler("z", 120, degrees=True).as_quat(scalar_first=True)
    out = tmp_path / "g.csv"
    text = ",".join(f"{v:.6f}" for v in g)
    assert (
        main(["generalize", str(tmp_path / "s.json"), "-o", str(out), "--goal", f"q={text}"]) == 0
    )
    traj = tb.Demonstration.from_csv(out)
    assert traj.names == NAMES
    assert math.degrees(float(angle_between(traj.Y[-1, 1:], g))) <= 0.5
    bad = tmp_path / "bad.csv"
    assert main(["generalize", str(tmp_path / "s.json"), "-o", str(bad), "--goal", "q=1,0"]) == 2
    assert "q=W,X,Y,Z, four finite numbers" in capsys.readouterr().err
    assert not bad.exists()


def test_executor_steps_the_orientation_like_the_rollout(turn_skill):
    _, _, skill = turn_skill
    ref = skill.reproduce()
    ex = skill.executor()
    assert ex.names == NAMES
    dt = float(ref.t[1] - ref.t[0])
    rows = [ex.step(dt) for _ in range(ref.t.size - 1)]
    got = np.array(rows)
    # the rollout integrates 5 ms samples in 3 substeps, the executor in one step: 1e-4 rad
    assert np.max(angle_between(got[:, 1:], ref.Y[1:, 1:])) <= 1e-4
    assert np.abs(np.linalg.norm(got[:, 1:], axis=1) - 1.0).max() <= 1e-9
    g = Rotation.from_euler("z", 150, degrees=True).as_quat(scalar_first=True)
    ex = skill.executor(goal={"q": tuple(g)})
    while not ex.done:
        y = ex.step(0.01)
    assert math.degrees(float(angle_between(y[1:], g))) <= 0.5


def test_library_recognizes_the_orientation(turn_skill, tmp_path):
    t, q, skill = turn_skill
    lib = tb.SkillLibrary(tmp_path / "lib")
    lib.add("turn", skill)
    same = lib.recognize(_demo(t, q))[0]
    assert same.name == "turn" and set(same.similarities) == {"x", "q"}
    assert same.similarities["q"] > 0.9
    _, wq = wrist(seconds=3.0)
    other = lib.recognize(_demo(t, wq[: t.size]))[0]
    assert other.similarities["q"] < same.similarities["q"] - 0.3  # a wrist wobble is no turn
