import json

import numpy as np
import pytest
from test_robot_helpers import board_path, robot

from toolbox.exceptions import DemonstrationError
from toolbox.robot import (
    JointTrajectory,
    TrajectoryFileError,
    read_joint_csv,
    read_joint_json,
    solve_ik,
    to_ros_dict,
    write_joint_csv,
    write_joint_json,
)


@pytest.fixture(scope="module")
def trajectory():
    t, P = board_path(duration=1.0, rate=100.0)
    return solve_ik(robot(), t, P, task_frame="whiteboard").trajectory


def test_csv_round_trip_is_exact(tmp_path, trajectory):
    path = tmp_path / "joints.csv"
    write_joint_csv(trajectory, path)
    header = path.read_text().splitlines()[0]
    assert header == "t," + ",".join(robot().joint_names)
    back = read_joint_csv(path)
    assert back.joint_names == trajectory.joint_names
    np.testing.assert_array_equal(back.q, trajectory.q)
    np.testing.assert_array_equal(back.t, trajectory.t)


def test_json_has_the_shape_of_a_ros_joint_trajectory(tmp_path, trajectory):
    path = tmp_path / "joints.json"
    write_joint_json(trajectory, path)
    msg = json.loads(path.read_text())
    assert msg["joint_names"] == list(robot().joint_names)
    assert len(msg["points"]) == len(trajectory)
    p = msg["points"][37]
    assert set(p) >= {"positions", "velocities", "time_from_start"}
    assert p["time_from_start"] == {"sec": 0, "nanosec": 370_000_000}
    assert all(0 <= q["time_from_start"]["nanosec"] < 10**9 for q in msg["points"])
    np.testing.assert_allclose(p["velocities"], trajectory.qd[37])
    back = read_joint_json(path)
    np.testing.assert_allclose(back.q, trajectory.q, rtol=0, atol=1e-15)
    np.testing.assert_allclose(back.t, trajectory.t - trajectory.t[0], atol=1e-9)


def test_time_from_start_carries_into_seconds():
    traj = JointTrajectory(np.array([0.0, 0.9999999999, 2.5]), np.zeros((3, 1)), ("j",))
    stamps = [p["time_from_start"] for p in to_ros_dict(traj)["points"]]
    assert stamps == [
        {"sec": 0, "nanosec": 0},
        {"sec": 1, "nanosec": 0},
        {"sec": 2, "nanosec": 500_000_000},
    ]


def test_bad_files(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"joint_names": ["a"]}')
    with pytest.raises(TrajectoryFileError, match="not a JointTrajectory JSON"):
        read_joint_json(bad)
    csv = tmp_path / "nan.csv"
    csv.write_text("t,a\n0,1\n1,nan\n")
    with pytest.raises(DemonstrationError):
        read_joint_csv(csv)


def test_reorder_checks_joint_names(trajectory):
    names = tuple(reversed(trajectory.joint_names))
    again = trajectory.reorder(names)
    np.testing.assert_array_equal(again.q[:, 0], trajectory.q[:, -1])
    with pytest.raises(TrajectoryFileError, match="are not"):
        trajectory.reorder(("a", "b"))
