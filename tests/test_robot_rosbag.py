"""ROS 2 bag export: the trajectory written as rosbag2 (MCAP) reads back with the same samples."""

from __future__ import annotations

import numpy as np
import pytest
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

from toolbox.robot import JointTrajectory
from toolbox.robot.exceptions import TrajectoryFileError
from toolbox.robot.rosbag import DEFAULT_TOPIC, MSGTYPE, read_joint_bag, write_joint_bag


@pytest.fixture
def trajectory() -> JointTrajectory:
    t = 0.25 + np.arange(301) * 0.01
    q = np.column_stack([np.sin(t + k) for k in range(6)])
    return JointTrajectory(t, q, tuple(f"joint_{k}" for k in range(6)))


def test_the_bag_reads_back_with_the_same_samples(tmp_path, trajectory) -> None:
    path = tmp_path / "wipe_bag"
    write_joint_bag(trajectory, path)
    assert sorted(p.suffix for p in path.iterdir()) == [".mcap", ".yaml"]
    back = read_joint_bag(path)
    assert back.joint_names == trajectory.joint_names
    np.testing.assert_allclose(back.t, trajectory.t - trajectory.t[0], atol=1e-9)
    np.testing.assert_array_equal(back.q, trajectory.q)  # float64 in CDR: bit for bit
    # read with rosbags directly, as a ROS 2 tool would: one message, velocities included
    ts = get_typestore(Stores.ROS2_HUMBLE)
    with Reader(path) as reader:
        assert [(c.topic, c.msgtype) for c in reader.connections] == [(DEFAULT_TOPIC, MSGTYPE)]
        raws = [raw for _, _, raw in reader.messages()]
    assert len(raws) == 1
    msg = ts.deserialize_cdr(raws[0], MSGTYPE)
    np.testing.assert_array_equal(np.array([p.velocities for p in msg.points]), trajectory.qd)


def test_an_existing_path_is_refused_and_nothing_is_left(tmp_path, trajectory) -> None:
    path = tmp_path / "bag"
    path.mkdir()
    with pytest.raises(TrajectoryFileError, match="exists already"):
        write_joint_bag(trajectory, path)
    with pytest.raises(TrajectoryFileError, match="does not exist"):
        write_joint_bag(trajectory, tmp_path / "missing" / "bag")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bag"]


def test_reading_a_wrong_topic_or_a_non_bag_is_refused(tmp_path, trajectory) -> None:
    write_joint_bag(trajectory, tmp_path / "b", topic="/other")
    with pytest.raises(
        TrajectoryFileError, match=r"no trajectory_msgs/msg/JointTrajectory.*/other"
    ):
        read_joint_bag(tmp_path / "b")
    with pytest.raises(TrajectoryFileError, match="not a readable rosbag2"):
        read_joint_bag(tmp_path)
