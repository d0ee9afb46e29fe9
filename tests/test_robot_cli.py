import os

import numpy as np
import pytest
from test_robot_helpers import board_path

from toolbox.cli import main
from toolbox.robot import read_joint_csv, read_joint_json
from toolbox.robot.export import read_joint_setup


def _write(path, t, P, names=("x", "y", "z")):
    header = "t," + ",".join(names)
    np.savetxt(path, np.column_stack([t, P]), delimiter=",", header=header, comments="")


def test_to_joints_and_check_pass(tmp_path, capsys):
    t, P = board_path(duration=1.0, rate=250.0, depth=0.002)
    traj = tmp_path / "wipe.csv"
    _write(traj, t, P)
    out = tmp_path / "joints.csv"
    argv = ["to-joints", str(traj), "--robot", "ur5", "--task-frame", "whiteboard", "-o", str(out)]
    assert main([*argv, "--quiet"]) == 0
    joints = read_joint_csv(out)
    assert len(joints) == t.size and joints.joint_names[0] == "shoulder_pan_joint"
    check = ["check", str(out), "--robot", "ur5", "--scene", "whiteboard", "--quiet"]
    assert main([*check, "--target", str(traj)]) == 0
    report = capsys.readouterr().out
    assert "verdict: PASS" in report and "tool path vs target" in report
    js = tmp_path / "joints.json"
    assert main([*argv[:-1], str(js), "--quiet"]) == 0
    np.testing.assert_allclose(read_joint_json(js).q, joints.q, atol=1e-12)
    # the JSON records what it was made for, and check takes its scene from there
    setup = read_joint_setup(js)
    assert setup == {
        "robot": "ur5",
        "tool_frame": setup["tool_frame"],
        "task_frame": "whiteboard",
        "scene": "whiteboard",
    }
    assert setup["tool_frame"]
    capsys.readouterr()
    assert main(["check", str(js), "--quiet"]) == 0
    printed = capsys.readouterr()
    assert "scene: whiteboard (recorded in joints.json" in printed.out
    assert "warning" not in printed.err


def test_to_joints_unreachable_exit_2_and_nothing_written(tmp_path, capsys):
    t = np.linspace(0.0, 1.0, 101)
    P = np.column_stack([np.full_like(t, 2.0), np.zeros_like(t), np.full_like(t, 0.3)])  # 2 m away
    traj = tmp_path / "far.csv"
    _write(traj, t, P)
    out = tmp_path / "joints.csv"
    assert main(["to-joints", str(traj), "--robot", "ur5", "-o", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "out of reach" in err and err.count("\n") == 1
    assert "--task-frame" in err and "whiteboard" in err  # the flag that may fix it
    assert not out.exists() and not list(tmp_path.glob(".joints*"))


@pytest.mark.parametrize(
    "args,message",
    [
        (["--robot", "r2d2"], "unknown robot"),
        (["--task-frame", "ceiling"], "unknown task frame"),
        (["--names", "a,b"], "needs columns"),
        (["-o", "joints.txt"], "must end in .csv or .json"),
    ],
)
def test_to_joints_bad_input_exit_2(tmp_path, capsys, args, message):
    t, P = board_path(duration=0.5, rate=50.0)
    names = ("x", "y", "z")
    if args[0] == "--names":
        names, args = ("a", "b", "c"), []
    traj = tmp_path / "in.csv"
    _write(traj, t, P, names)
    argv = ["to-joints", str(traj), "-o", str(tmp_path / "joints.csv"), "--quiet", *args]
    if "-o" in args:
        argv = ["to-joints", str(traj), "--quiet", "-o", str(tmp_path / args[1])]
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_check_fails_with_exit_1_on_a_planted_violation(tmp_path, capsys):
    from test_robot_helpers import robot

    r = robot("ur5", None)
    t = np.linspace(0.0, 0.4, 201)
    q = np.tile(r.home, (t.size, 1))
    q[100:, 0] += 0.5  # a jump: velocity limit violation
    path = tmp_path / "jump.csv"
    _write(path, t, q, r.joint_names)
    assert main(["check", str(path), "--robot", "ur5", "--quiet"]) == 1
    printed = capsys.readouterr()
    assert "verdict: FAIL" in printed.out and "velocity" in printed.out
    assert "warning: no --scene" in printed.err and "whiteboard" in printed.err


def test_check_bad_input_exit_2(tmp_path, capsys):
    path = tmp_path / "wrong.csv"
    _write(path, np.array([0.0, 1.0]), np.zeros((2, 2)), ("a", "b"))
    assert main(["check", str(path), "--robot", "ur5", "--quiet"]) == 2
    assert "are not the robot's" in capsys.readouterr().err
    assert main(["check", str(path), "--robot", "ur5", "--scene", "moon", "--quiet"]) == 2


@pytest.mark.skipif(os.environ.get("MUJOCO_GL") not in ("egl", "osmesa"), reason="needs MUJOCO_GL")
def test_check_renders_frames(tmp_path):
    from test_robot_helpers import robot

    r = robot("ur5", None)
    t = np.linspace(0.0, 0.2, 101)
    path = tmp_path / "still.csv"
    _write(path, t, np.tile(r.home, (t.size, 1)), r.joint_names)
    frames = tmp_path / "new" / "frames"  # created by the command
    argv = ["check", str(path), "--frames", str(frames), "--n-frames", "2", "--quiet"]
    assert main(argv) == 0
    pngs = sorted(frames.glob("*.png"))
    assert len(pngs) == 2 and pngs[0].read_bytes()[:4] == b"\x89PNG"


def test_csv_joint_file_records_its_setup_beside_it(tmp_path, capsys):
    import csv
    import json
    import warnings

    from toolbox.robot import JointTrajectory, write_joint_csv
    from toolbox.robot.export import StaleSetupWarning, setup_path

    t, P = board_path(duration=1.0, rate=100.0, depth=0.002)
    traj = tmp_path / "wipe.csv"
    _write(traj, t, P)
    out = tmp_path / "joints.csv"
    argv = ["to-joints", str(traj), "--robot", "ur5", "--task-frame", "whiteboard", "-o", str(out)]
    assert main([*argv, "--quiet"]) == 0
    side = tmp_path / "joints.setup.json"
    assert setup_path(out) == side and "joints.setup.json" in capsys.readouterr().out
    setup = read_joint_setup(out)
    assert setup == {
        "robot": "ur5",
        "tool_frame": "eraser_tcp",
        "task_frame": "whiteboard",
        "scene": "whiteboard",
    }
    # the CSV is still a plain table: a header row and numbers
    table = np.loadtxt(out, delimiter=",", skiprows=1)
    assert table.shape == (t.size, 7) and np.allclose(table[:, 0], t, atol=1e-12)
    with out.open(newline="") as fh:
        assert next(csv.reader(fh))[:2] == ["t", "shoulder_pan_joint"]
    # check takes the recorded robot and scene; no warning about an empty world
    assert main(["check", str(out), "--quiet"]) == 0
    printed = capsys.readouterr()
    assert "scene: whiteboard (recorded in joints.setup.json" in printed.out
    assert "warning" not in printed.err
    # a CSV rewritten after its set-up file: the stale set-up is ignored, with a warning
    joints = read_joint_csv(out)
    write_joint_csv(JointTrajectory(joints.t, joints.q * 1.0001, joints.joint_names), out)
    with pytest.warns(StaleSetupWarning, match="joints.setup.json does not describe joints.csv"):
        assert read_joint_setup(out) == {}
    assert main(["check", str(out), "--quiet"]) in (0, 1)
    err = capsys.readouterr().err
    assert "does not describe joints.csv" in err and "no --scene" in err
    # a set-up file that is not one is refused with what it should hold
    side.write_text(json.dumps({"robot": "ur5"}))
    assert main(["check", str(out), "--quiet"]) == 2
    assert "not a joint set-up file" in capsys.readouterr().err
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        side.unlink()
        assert read_joint_setup(out) == {}
