"""Full-pose IK from quaternion columns (to-joints) and the tool orientation in the MuJoCo check."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_robot_helpers import board_path

from toolbox.cli import main
from toolbox.robot import Robot, read_joint_csv, solve_ik
from toolbox.robot.transforms import quaternion_matrices, rotation_angle

TOLERANCE = 0.01  # rad, the bar of full-pose IK


def turning_tool(robot, t, task_frame, degrees=12.0, yaw=-30.0):
    """The task frame's tool orientation, tilted +-degrees about x and turning by ``yaw`` degrees.

    (+30 degrees of yaw runs the Panda's joint 6 into its upper limit at the stroke's end, from its
    whiteboard home: a reachability limit, not an IK one.)
    """
    u = t / t[-1]
    tool = Rotation.from_matrix(_rpy(robot.config.task_frame(task_frame)))
    wobble = Rotation.from_euler(
        "zx",
        np.column_stack([math.radians(yaw) * u, math.radians(degrees) * np.sin(2 * np.pi * u)]),
    )
    return (wobble * tool).as_quat(scalar_first=True)


def _rpy(frame):
    from toolbox.robot.transforms import matrix_from_rpy

    return matrix_from_rpy(frame.tool_rpy)


def _write(path, t, P, q=None, names=("x", "y", "z")):
    cols = [t, P] if q is None else [t, P, q]
    header = "t," + ",".join(names + (() if q is None else ("qw", "qx", "qy", "qz")))
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=header, comments="")


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_full_pose_ik_orientation_residual_below_0_01_rad(name):
    robot = Robot.for_task(name, "whiteboard")
    t, P = board_path(duration=4.0, rate=100.0, depth=0.002)
    q = turning_tool(robot, t, "whiteboard")
    result = solve_ik(robot, t, P, quaternion_matrices(q), task_frame="whiteboard")
    assert result.orientation_error.max() <= TOLERANCE
    assert result.position_error.max() <= 1e-3
    # the joints really turn the tool: Pinocchio's forward kinematics against the targets
    _, rot = robot.tcp_path(result.trajectory.q)
    assert rotation_angle(rot, result.target_rotations).max() <= TOLERANCE
    frame = robot.task_frame("whiteboard").rotation
    assert np.allclose(result.target_rotations, frame @ quaternion_matrices(q), atol=1e-12)


def relative_turn(t, degrees=3.0):
    """The tool's rotation from its rest orientation: +-degrees about x, 30 degrees of yaw."""
    u = t / t[-1]
    angles = np.column_stack([math.radians(30) * u, math.radians(degrees) * np.sin(2 * np.pi * u)])
    return Rotation.from_euler("zx", angles).as_quat(scalar_first=True)


def test_to_joints_full_pose_and_check_reports_the_orientation(tmp_path, capsys):
    t, P = board_path(duration=2.0, rate=250.0, depth=0.002)
    q = relative_turn(t)
    q[::5] *= -1.0  # sign flips are fixed
    traj = tmp_path / "wipe.csv"
    _write(traj, t, P, q)
    out = tmp_path / "joints.csv"
    argv = ["to-joints", str(traj), "--robot", "ur5", "--task-frame", "whiteboard", "-o", str(out)]
    assert main([*argv, "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "full pose" in printed and "rad" in printed and "orientation" in printed
    check = ["check", str(out), "--robot", "ur5", "--scene", "whiteboard", "--quiet"]
    code = main([*check, "--target", str(traj)])
    report = capsys.readouterr().out
    assert "tool orientation vs target (max)" in report, report
    assert "tool tilt from the surface normal (max)" in report
    # the target is the rest orientation turned by q, in the board frame
    robot = Robot.for_task("ur5", "whiteboard")
    joints = read_joint_csv(out)
    _, rot = robot.tcp_path(joints.q)
    frame = robot.task_frame("whiteboard").rotation
    rest = _rpy(robot.config.task_frame("whiteboard"))
    want = frame @ quaternion_matrices(q) @ rest
    assert rotation_angle(rot, want).max() <= TOLERANCE
    line = next(x for x in report.splitlines() if x.startswith("tool orientation vs target"))
    assert float(line.split(":")[1].split()[0]) <= 1.0  # degrees, MuJoCo vs target
    tilt = next(x for x in report.splitlines() if x.startswith("tool tilt"))
    assert 1.0 <= float(tilt.split(":")[1].split()[0]) <= 5.0  # the 3-degree wobble, on the spring
    assert code == 0, report


def test_orientation_tolerance_flag(tmp_path, capsys):
    t, P = board_path(duration=0.5, rate=100.0, depth=0.002)
    traj = tmp_path / "wipe.csv"
    _write(traj, t, P, relative_turn(t))
    out = tmp_path / "joints.csv"
    argv = ["to-joints", str(traj), "--task-frame", "whiteboard", "-o", str(out), "--quiet"]
    assert main([*argv, "--orientation-tolerance", "-1"]) == 2
    assert "orientation_tolerance must be > 0" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize(
    ("names", "message"),
    [
        (("x", "y", "z", "qw", "qx"), "found qw, qx but not qy, qz"),
    ],
)
def test_partial_quaternion_group_refused(tmp_path, capsys, names, message):
    t, P = board_path(duration=0.5, rate=100.0)
    traj = tmp_path / "wipe.csv"
    data = np.column_stack([t, P, np.ones_like(t), np.zeros_like(t)])
    np.savetxt(traj, data, delimiter=",", header="t," + ",".join(names), comments="")
    out = tmp_path / "joints.csv"
    assert main(["to-joints", str(traj), "--task-frame", "whiteboard", "-o", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_far_from_unit_quaternions_refused(tmp_path, capsys):
    t, P = board_path(duration=0.5, rate=100.0)
    q = relative_turn(t) * 2.0
    traj = tmp_path / "wipe.csv"
    _write(traj, t, P, q)
    out = tmp_path / "joints.csv"
    assert main(["to-joints", str(traj), "--task-frame", "whiteboard", "-o", str(out)]) == 2
    assert "must be unit quaternions" in capsys.readouterr().err
    assert not out.exists()
