"""Export a joint trajectory: CSV (``t,<joint names>``, radians), ROS ``JointTrajectory`` JSON.

Both record the set-up they were made for (robot, tool frame, task frame, scene), so that
``dmp-toolbox check`` knows it. A JSON file holds it under :data:`SETUP_KEY`. A CSV file stays a
plain table (``t,<joint names>`` and numbers only, as numpy's ``loadtxt`` and pandas'
``read_csv`` read it without options), and its set-up goes into a small JSON file beside it,
``<name>.setup.json`` (:func:`setup_path`), that also holds the CSV's SHA-256: a CSV changed after
it was written (edited, or rewritten without a set-up) no longer matches, and its stale set-up is
ignored with a warning.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import warnings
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

#: what a CSV's set-up file says it is (its ``"format"``)
SETUP_FORMAT = "dmp-toolbox joint set-up"
#: largest set-up file read [bytes]
MAX_SETUP_FILE_BYTES = 64 * 1024

__all__ = [
    "SETUP_FORMAT",
    "SETUP_KEY",
    "StaleSetupWarning",
    "read_joint_csv",
    "read_joint_json",
    "read_joint_setup",
    "setup_path",
    "to_ros_dict",
    "write_joint_csv",
    "write_joint_json",
]


#: Largest joint trajectory JSON read [bytes].
MAX_JOINT_FILE_BYTES = 256 * 1024**2


class StaleSetupWarning(UserWarning):
    """A CSV's set-up file does not describe the CSV beside it (ignored)."""


def setup_path(path: str | os.PathLike[str]) -> Path:
    """The set-up file of the joint CSV ``path``: ``joints.csv`` -> ``joints.setup.json``."""
    p = Path(path)
    return p.with_name(f"{p.stem}.setup.json")


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _setup_entries(setup: dict[str, str | None]) -> dict[str, str | None]:
    return {str(k): (None if v is None else str(v)) for k, v in setup.items()}


def write_joint_csv(
    trajectory: JointTrajectory,
    path: str | os.PathLike[str],
    *,
    setup: dict[str, str | None] | None = None,
) -> None:
    """Write ``t,<joint names>`` rows [s, rad] at full precision, atomically.

    Args:
        trajectory: the joint trajectory.
        path: the CSV file.
        setup: what the trajectory was made for, e.g. ``{"robot": "ur5", "tool_frame": ...,
            "task_frame": "whiteboard", "scene": "whiteboard"}``: written (atomically, after the
            CSV) to :func:`setup_path` with the CSV's SHA-256, read back by
            :func:`read_joint_setup`. ``None``: no set-up file is written (one left from an
            earlier CSV of that name no longer matches and is ignored).
    """
    write_csv(path, trajectory.t, trajectory.q, trajectory.joint_names)
    if setup is None:
        return
    record = {
        "format": SETUP_FORMAT,
        "joint_file": Path(path).name,
        "sha256": _sha256(Path(path)),
        "setup": _setup_entries(setup),
    }
    with atomic_write(setup_path(path)) as fh:
        fh.write(json.dumps(record, indent=1) + "\n")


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
        message[SETUP_KEY] = _setup_entries(setup)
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


def _checked_setup(setup: object, where: str) -> dict[str, str | None]:
    if not isinstance(setup, dict) or not all(isinstance(v, str | None) for v in setup.values()):
        raise TrajectoryFileError(f"{where} must map names to strings, got {setup!r}")
    return {str(k): v for k, v in setup.items()}


def read_joint_setup(path: str | os.PathLike[str]) -> dict[str, str | None]:
    """The set-up a joint file records (see :func:`write_joint_json`, :func:`write_joint_csv`).

    Args:
        path: a joint trajectory JSON, or a joint CSV (its set-up is read from
            :func:`setup_path`).

    Returns:
        ``{"robot": ..., "tool_frame": ..., "task_frame": ..., "scene": ...}``; ``{}`` if the file
        records none (a CSV without a set-up file, or whose set-up file describes another content:
        then a :class:`StaleSetupWarning` says so).

    Raises:
        TrajectoryFileError: the JSON (or the CSV's set-up file) is not JSON, or its set-up is not
            a mapping of names.
    """
    p = Path(path)
    if p.suffix.lower() == ".csv":
        return _read_csv_setup(p)
    try:
        raw = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise TrajectoryFileError(f"{p}: not a JointTrajectory JSON: {exc}") from None
    setup = raw.get(SETUP_KEY, {}) if isinstance(raw, dict) else {}
    return _checked_setup(setup, f"{p}: {SETUP_KEY}")


def _read_csv_setup(csv: Path) -> dict[str, str | None]:
    side = setup_path(csv)
    if not side.is_file():
        return {}
    text = read_text(
        side, "joint set-up", max_bytes=MAX_SETUP_FILE_BYTES, error=TrajectoryFileError
    )
    raw = loads_json(text, str(side), error=TrajectoryFileError)
    if not isinstance(raw, dict) or raw.get("format") != SETUP_FORMAT:
        raise TrajectoryFileError(
            f"{side}: not a joint set-up file (a JSON object with format {SETUP_FORMAT!r}, "
            "sha256 and setup, as dmp-toolbox to-joints writes beside a joint CSV); move it "
            f"away or delete it to check {csv.name} without a recorded set-up"
        )
    if raw.get("sha256") != _sha256(csv):
        warnings.warn(
            f"{side.name} does not describe {csv.name} (the CSV changed after it was written); "
            "its robot and scene are ignored",
            StaleSetupWarning,
            stacklevel=3,
        )
        return {}
    return _checked_setup(raw.get("setup"), f"{side}: setup")
