"""Export a joint trajectory: CSV (``t,<joint names>``, radians), ROS ``JointTrajectory`` JSON."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from .._files import atomic_write, loads_json, read_text
from ..demonstration import Demonstration
from ..demonstration.files import write_csv
from .exceptions import TrajectoryFileError
from .trajectory import JointTrajectory

#: the key of a JointTrajectory JSON that records the set-up it was made for (robot, tool frame,
#: task frame, scene); ROS readers ignore it
SETUP_KEY = "dmp_toolbox_setup"

__all__ = [
    "SETUP_KEY",
    "read_joint_csv",
    "read_joint_json",
    "read_joint_setup",
    "to_ros_dict",
    "write_joint_csv",
    "write_joint_json",
]


#: Largest joint trajectory JSON read [bytes].
MAX_JOINT_FILE_BYTES = 256 * 1024**2


def write_joint_csv(trajectory: JointTrajectory, path: str | os.PathLike[str]) -> None:
    """Write ``t,<joint names>`` rows [s, rad] at full precision, atomically."""
    write_csv(path, trajectory.t, trajectory.q, trajectory.joint_names)


def read_joint_csv(path: str | os.PathLike[str]) -> JointTrajectory:
    """Read a file written by :func:`write_joint_csv` (any ``t,<joint>...`` CSV).

    Raises:
        FileFormatError: missing or malformed file. DemonstrationError: bad values.
    """
    demo = Demonstration.from_csv(path)
    return JointTrajectory(demo.t, demo.Y, demo.names)


def to_ros_dict(trajectory: JointTrajectory) -> dict[str, Any]:
    """The trajectory as a ``trajectory_msgs/JointTrajectory`` message (a plain dict).

    ``points[i]`` holds ``positions`` [rad], ``velocities`` [rad/s] and ``time_from_start``
    ``{sec, nanosec}`` relative to the first sample, so it drops into a ROS 2 / ros_control
    pipeline.
    """
    qd = trajectory.qd
    points = []
    for k, tk in enumerate(trajectory.t - trajectory.t[0]):
        sec = math.floor(tk)
        nanosec = round((tk - sec) * 1e9)
        if nanosec >= 1_000_000_000:
            sec, nanosec = sec + 1, nanosec - 1_000_000_000
        points.append(
            {
                "positions": trajectory.q[k].tolist(),
                "velocities": qd[k].tolist(),
                "accelerations": [],
                "effort": [],
                "time_from_start": {"sec": int(sec), "nanosec": int(nanosec)},
            }
        )
    return {
        "header": {"frame_id": ""},
        "joint_names": list(trajectory.joint_names),
        "points": points,
    }


def write_joint_json(
    trajectory: JointTrajectory,
    path: str | os.PathLike[str],
    *,
    setup: dict[str, str | None] | None = None,
) -> None:
    """Write :func:`to_ros_dict` as JSON, atomically.

    Args:
        trajectory: the joint trajectory.
        path: the file.
        setup: what the trajectory was made for, e.g. ``{"robot": "ur5", "tool_frame": ...,
            "task_frame": "whiteboard", "scene": "whiteboard"}``, stored under
            :data:`SETUP_KEY` (read back by :func:`read_joint_setup`).
    """
    message = to_ros_dict(trajectory)
    if setup is not None:
        message[SETUP_KEY] = {str(k): (None if v is None else str(v)) for k, v in setup.items()}
    text = json.dumps(message, separators=(",", ":"))
    with atomic_write(path) as fh:
        fh.write(text)


def read_joint_json(path: str | os.PathLike[str]) -> JointTrajectory:
    """Read a file written by :func:`write_joint_json` (time stamps from ``time_from_start``).

    Raises:
        TrajectoryFileError: the file is not a JointTrajectory JSON.
    """
    p = Path(path)
    text = read_text(
        p, "joint trajectory", max_bytes=MAX_JOINT_FILE_BYTES, error=TrajectoryFileError
    )
    raw = loads_json(text, str(p), error=TrajectoryFileError)
    try:
        names = [str(n) for n in raw["joint_names"]]
        t = np.array(
            [
                pt["time_from_start"]["sec"] + 1e-9 * pt["time_from_start"]["nanosec"]
                for pt in raw["points"]
            ]
        )
        q = np.array([[float(v) for v in pt["positions"]] for pt in raw["points"]])
    except (
        OSError,
        UnicodeDecodeError,
        json.JSONDecodeError,
        KeyError,
        TypeError,
        ValueError,
    ) as exc:
        raise TrajectoryFileError(
            f"{p}: not a JointTrajectory JSON "
            f"(joint_names, points[positions, time_from_start]): {exc}"
        ) from None
    return JointTrajectory(t, q, tuple(names))


def read_joint_setup(path: str | os.PathLike[str]) -> dict[str, str | None]:
    """The set-up a joint trajectory JSON records (see :func:`write_joint_json`); ``{}`` if none.

    Raises:
        TrajectoryFileError: the file is not JSON, or its set-up is not a mapping of names.
    """
    p = Path(path)
    try:
        raw = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise TrajectoryFileError(f"{p}: not a JointTrajectory JSON: {exc}") from None
    setup = raw.get(SETUP_KEY, {}) if isinstance(raw, dict) else {}
    if not isinstance(setup, dict) or not all(isinstance(v, str | None) for v in setup.values()):
        raise TrajectoryFileError(f"{p}: {SETUP_KEY} must map names to strings, got {setup!r}")
    return {str(k): v for k, v in setup.items()}
