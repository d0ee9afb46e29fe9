"""Write a joint trajectory as a ROS 2 bag (rosbag2, MCAP storage) and read it back, with rosbags.

The bag holds one ``trajectory_msgs/msg/JointTrajectory`` message on one topic, as a ROS 2
controller (``joint_trajectory_controller``) receives it: ``joint_names``, and per point the
``positions`` [rad], ``velocities`` [rad/s] (:attr:`~toolbox.robot.JointTrajectory.qd`) and
``time_from_start`` relative to the first sample. ``ros2 bag play`` replays it. The message is
serialised with the ROS 2 Humble type definitions (unchanged in later releases for this type).

A bag is a directory (``metadata.yaml`` and one ``.mcap`` file). It is written into a temporary
directory beside the target and renamed into place, so that a failure leaves nothing behind.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from .exceptions import TrajectoryFileError
from .trajectory import JointTrajectory

__all__ = ["DEFAULT_TOPIC", "MSGTYPE", "read_joint_bag", "write_joint_bag"]

#: the topic the trajectory is written to (what joint_trajectory_controller subscribes to)
DEFAULT_TOPIC = "/joint_trajectory_controller/joint_trajectory"
#: the message type
MSGTYPE = "trajectory_msgs/msg/JointTrajectory"


def _typestore() -> Any:
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_HUMBLE)


def _duration(ts: Any, seconds: float) -> Any:
    sec = math.floor(seconds)
    nanosec = round((seconds - sec) * 1e9)
    if nanosec >= 1_000_000_000:
        sec, nanosec = sec + 1, nanosec - 1_000_000_000
    return ts.types["builtin_interfaces/msg/Duration"](sec=int(sec), nanosec=int(nanosec))


def _message(ts: Any, trajectory: JointTrajectory, frame_id: str) -> Any:
    types = ts.types
    qd = trajectory.qd
    empty = np.zeros(0)
    points = [
        types["trajectory_msgs/msg/JointTrajectoryPoint"](
            positions=trajectory.q[k].copy(),
            velocities=qd[k].copy(),
            accelerations=empty,
            effort=empty,
            time_from_start=_duration(ts, float(tk)),
        )
        for k, tk in enumerate(trajectory.t - trajectory.t[0])
    ]
    header = types["std_msgs/msg/Header"](
        stamp=types["builtin_interfaces/msg/Time"](sec=0, nanosec=0), frame_id=frame_id
    )
    return types[MSGTYPE](header=header, joint_names=list(trajectory.joint_names), points=points)


def write_joint_bag(
    trajectory: JointTrajectory,
    path: str | os.PathLike[str],
    *,
    topic: str = DEFAULT_TOPIC,
    frame_id: str = "",
) -> None:
    """Write ``trajectory`` as a rosbag2 directory with MCAP storage.

    Args:
        trajectory: the joint trajectory.
        path: the bag directory to create (it must not exist).
        topic: the topic name.
        frame_id: the message header's frame.

    Raises:
        TrajectoryFileError: ``path`` exists already, its parent folder is missing, or the bag
            cannot be written.
    """
    from rosbags.rosbag2 import StoragePlugin, Writer

    target = Path(path)
    if target.exists():
        raise TrajectoryFileError(f"{target} exists already; a bag is written to a new directory")
    if not target.parent.is_dir():
        raise TrajectoryFileError(f"{target}: the folder {target.parent} does not exist")
    ts = _typestore()
    work = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    bag = work / target.name
    try:
        with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
            conn = writer.add_connection(topic, MSGTYPE, typestore=ts)
            data = ts.serialize_cdr(_message(ts, trajectory, frame_id), MSGTYPE)
            writer.write(conn, 0, data)
        os.replace(bag, target)
    except Exception as exc:
        raise TrajectoryFileError(f"{target}: cannot write the bag: {exc}") from exc
    finally:
        shutil.rmtree(work, ignore_errors=True)


def read_joint_bag(path: str | os.PathLike[str], *, topic: str = DEFAULT_TOPIC) -> JointTrajectory:
    """Read the first JointTrajectory message of ``topic`` in a rosbag2 (:func:`write_joint_bag`).

    Returns:
        The trajectory: times from ``time_from_start`` [s], positions [rad], the joint names.

    Raises:
        TrajectoryFileError: not a readable bag, or no JointTrajectory on ``topic``.
    """
    from rosbags.rosbag2 import Reader

    p = Path(path)
    ts = _typestore()
    try:
        with Reader(p) as reader:
            conns = [c for c in reader.connections if c.topic == topic and c.msgtype == MSGTYPE]
            if not conns:
                found = sorted(f"{c.topic} ({c.msgtype})" for c in reader.connections)
                raise TrajectoryFileError(
                    f"{p}: no {MSGTYPE} on topic {topic}; the bag has {found}"
                )
            for _, _, raw in reader.messages(connections=conns):
                msg = ts.deserialize_cdr(raw, MSGTYPE)
                break
    except TrajectoryFileError:
        raise
    except Exception as exc:
        raise TrajectoryFileError(f"{p}: not a readable rosbag2: {exc}") from None
    t = np.array([pt.time_from_start.sec + 1e-9 * pt.time_from_start.nanosec for pt in msg.points])
    q = np.array([np.asarray(pt.positions, dtype=float) for pt in msg.points])
    return JointTrajectory(t, q, tuple(str(n) for n in msg.joint_names))
