"""The docs page "Use your own robot", step by step: a copied URDF named by path, own folder."""

from __future__ import annotations

import runpy
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from toolbox.cli import main
from toolbox.robot import Robot, load_config
from toolbox.robot.urdf import urdf_for_mujoco

DOCS = Path(__file__).resolve().parents[1] / "docs" / "own_robot"


@pytest.fixture
def my_robots(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    folder = tmp_path / "my_robots" / "my_xarm"
    monkeypatch.setattr(sys, "argv", ["copy_description.py", str(folder)])
    runpy.run_path(str(DOCS / "copy_description.py"), run_name="__main__")
    shutil.copy(DOCS / "config.json", folder / "config.json")
    monkeypatch.setenv("DMP_TOOLBOX_ROBOTS", str(tmp_path / "my_robots"))
    return folder


def test_config_names_its_urdf_and_meshes_resolve_to_the_copy(my_robots: Path) -> None:
    config = load_config("my_xarm")
    assert config.model == "xarm_description/urdf/xarm7.urdf" and config.folder == my_robots
    robot = Robot(config)
    assert robot.urdf == my_robots / "xarm_description" / "urdf" / "xarm7.urdf"
    text = urdf_for_mujoco(robot.urdf)
    assert "package://" not in text and f'filename="{my_robots}/xarm_description/meshes/' in text
    # the same kinematics as the bundled xarm7 (example-robot-data's file) at random configurations
    bundled = Robot.load("xarm7")
    q = np.random.default_rng(0).uniform(-1.0, 1.0, size=(5, 7))
    np.testing.assert_allclose(robot.tcp_path(q)[0], bundled.tcp_path(q)[0], atol=1e-12)


def test_to_joints_and_check_from_the_users_folder(my_robots: Path, tmp_path: Path, capsys) -> None:
    t = np.arange(1001) / 250.0  # a 4 s wipe across the board, 2 mm into it [s], [m]
    P = np.column_stack(
        [0.3 + 0.2 * np.sin(np.pi * t / 2), 0.2 + 0.1 * np.sin(np.pi * t), np.full_like(t, -0.002)]
    )
    traj = tmp_path / "wipe.csv"
    np.savetxt(traj, np.column_stack([t, P]), delimiter=",", header="t,x,y,z", comments="")
    joints = tmp_path / "joints.csv"
    robot = ["--robot", "my_xarm", "--quiet"]
    frame = ["--task-frame", "whiteboard"]
    assert main(["to-joints", str(traj), *robot, *frame, "-o", str(joints)]) == 0
    assert main(["check", str(joints), *robot, "--scene", "whiteboard", "--target", str(traj)]) == 0
    assert "verdict: PASS" in capsys.readouterr().out
