"""Robot configurations: physical values, names and scene files checked at load."""

from __future__ import annotations

import json
import os
import shutil
import warnings
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from toolbox.exceptions import ToolboxError
from toolbox.robot import load_config
from toolbox.robot.config import ROBOTS_DIR
from toolbox.robot.exceptions import RobotConfigError

UR5 = json.loads((ROBOTS_DIR / "ur5" / "config.json").read_text())


def _robot_copy(tmp_path: Path, raw: dict[str, Any] | str) -> Path:
    """A copy of the robots folder layout: <tmp>/robots/ur5/config.json and robots/scenes."""
    root = tmp_path / "robots"
    if not (root / "scenes").is_dir():
        shutil.copytree(ROBOTS_DIR / "scenes", root / "scenes")
    (root / "ur5").mkdir(parents=True, exist_ok=True)
    path = root / "ur5" / "config.json"
    path.write_text(raw if isinstance(raw, str) else json.dumps(raw))
    return path


def test_the_copy_loads(tmp_path: Path) -> None:
    config = load_config(_robot_copy(tmp_path, UR5))
    assert config.tool("eraser").stiffness == 1000.0
    assert config.scene("whiteboard").file == (tmp_path / "robots/scenes/whiteboard.xml").resolve()


@pytest.mark.parametrize(
    ("key", "value", "words"),
    [
        ("stiffness", -1000.0, "stiffness: must be positive"),
        ("stiffness", 0.0, "stiffness: must be positive"),
        ("mass", 0.0, "mass: must be positive"),
        ("travel", -0.01, "travel: must be positive"),
        ("mass", 1e300, "magnitude at most"),
    ],
)
def test_bad_physical_values_are_refused(
    tmp_path: Path, key: str, value: float, words: str
) -> None:
    raw = json.loads(json.dumps(UR5))
    raw["tools"]["eraser"][key] = value
    with pytest.raises(RobotConfigError, match=words):
        load_config(_robot_copy(tmp_path, raw))


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity", "1" + "0" * 400])
def test_nan_and_huge_literals_are_refused(tmp_path: Path, literal: str) -> None:
    text = json.dumps(UR5).replace('"stiffness": 1000.0', f'"stiffness": {literal}')
    with pytest.raises(RobotConfigError):
        load_config(_robot_copy(tmp_path, text))


def test_robot_names_cannot_leave_the_robots_folder() -> None:
    for name in ("../ur5", "ur5/../panda", "..", "/etc/passwd", "ur5/", "a\\b"):
        with pytest.raises(RobotConfigError, match="not a plain name"):
            load_config(name)


def test_scene_files_and_includes_stay_in_the_robots_folder(tmp_path: Path) -> None:
    outside = tmp_path / "secret.xml"
    outside.write_text("<mujoco/>")
    raw = json.loads(json.dumps(UR5))
    raw["scenes"]["whiteboard"]["file"] = str(outside)
    with pytest.raises(RobotConfigError, match="outside the robot's folder"):
        load_config(_robot_copy(tmp_path, raw))
    raw["scenes"]["whiteboard"]["file"] = "../../secret.xml"
    with pytest.raises(RobotConfigError, match="outside the robot's folder"):
        load_config(_robot_copy(tmp_path, raw))
    scene = tmp_path / "robots" / "scenes" / "evil.xml"
    scene.write_text('<mujoco><include file="../../secret.xml"/></mujoco>')
    raw["scenes"]["whiteboard"]["file"] = "../scenes/evil.xml"
    with pytest.raises(RobotConfigError, match=r"names file='\.\./\.\./secret\.xml' outside"):
        load_config(_robot_copy(tmp_path, raw))
    scene.write_text('<mujoco><asset><mesh file="/etc/hostname"/></asset></mujoco>')
    with pytest.raises(RobotConfigError, match="outside the robot's folder"):
        load_config(_robot_copy(tmp_path, raw))


def test_a_negative_stiffness_cannot_reach_the_simulation(tmp_path: Path) -> None:
    """The false PASS: a negative eraser stiffness made MuJoCo go NaN and `check` pass."""
    from toolbox.cli import main

    raw = json.loads(json.dumps(UR5))
    raw["tools"]["eraser"]["stiffness"] = -5000.0
    path = _robot_copy(tmp_path, raw)
    joints = tmp_path / "q.csv"
    home = raw["task_frames"]["whiteboard"]["home"]
    names = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
             "wrist_2_joint", "wrist_3_joint"]  # fmt: skip
    rows = [f"{t},{','.join(map(str, home))}" for t in (0.0, 0.1)]
    joints.write_text("t," + ",".join(names) + "\n" + "\n".join(rows) + "\n")
    assert main(["check", str(joints), "--robot", str(path), "--scene", "whiteboard"]) == 2


_VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**400), max_value=10**400),
    st.text(max_size=5),
    st.none(),
    st.booleans(),
    st.lists(st.floats(), max_size=4),
)
_PLACES = [
    ("tools", "eraser", "stiffness"),
    ("tools", "eraser", "mass"),
    ("tools", "eraser", "travel"),
    ("tools", "eraser", "size"),
    ("tools", "gripper", "rgba"),
    ("task_frames", "whiteboard", "xyz"),
    ("task_frames", "table", "home"),
    ("home",),
    ("velocity_limits",),
    ("locked_joints",),
    ("scenes", "table", "file"),
]


@settings(
    max_examples=int(os.environ.get("DMP_TOOLBOX_FUZZ_EXAMPLES", "40")),  # bench/fuzz.py: more
    deadline=None,
    derandomize=os.environ.get("DMP_TOOLBOX_FUZZ_RANDOM") != "1",
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(place=st.sampled_from(_PLACES), value=_VALUES)
def test_mutated_configs_load_or_raise_a_toolbox_error(
    tmp_path: Path, place: tuple[str, ...], value: Any
) -> None:
    raw = json.loads(json.dumps(UR5))
    node = raw
    for key in place[:-1]:
        node = node[key]
    node[place[-1]] = value
    try:
        config = load_config(_robot_copy(tmp_path, json.dumps(raw)))
    except ToolboxError as exc:
        event(f"refused: {type(exc).__name__}")
        return
    event("accepted")
    for tool in config.tools.values():  # what loads is physical
        assert tool.mass > 0 and tool.travel > 0 and all(s > 0 for s in tool.size)
        assert tool.stiffness is None or 0 < tool.stiffness <= 1e6


@pytest.mark.parametrize("stiffness", [-5000.0, float("nan")])
def test_check_never_passes_a_diverged_simulation(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    stiffness: float,
) -> None:
    """With the load check bypassed, the simulation goes NaN: the verdict must be FAIL."""
    import numpy as np

    import toolbox.robot.config as config_module
    from toolbox.cli import main

    monkeypatch.setattr(config_module, "check_physical", lambda *args: None)
    raw = json.loads(json.dumps(UR5))
    raw["tools"]["eraser"]["stiffness"] = stiffness
    path = _robot_copy(tmp_path, json.dumps(raw))
    home = np.array(raw["task_frames"]["whiteboard"]["home"])
    t = np.linspace(0.0, 0.5, 11)
    q = np.tile(home, (t.size, 1))
    q[:, 0] += 0.05 * np.sin(2 * t)
    names = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
             "wrist_2_joint", "wrist_3_joint"]  # fmt: skip
    joints = tmp_path / "q.csv"
    rows = "\n".join(
        ",".join(str(float(v)) for v in (tk, *qk)) for tk, qk in zip(t, q, strict=True)
    )
    joints.write_text("t," + ",".join(names) + "\n" + rows + "\n")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # numpy's sqrt of the bad stiffness
        code = main(
            ["check", str(joints), "--robot", str(path), "--scene", "whiteboard", "--quiet"]
        )
    out = capsys.readouterr().out
    assert code == 1
    assert "verdict: FAIL" in out and "PASS" not in out
    assert "diverged" in out or "unstable" in out
