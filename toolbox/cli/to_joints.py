"""``dmp-toolbox to-joints``: Cartesian trajectory CSV -> joint trajectory (Pinocchio IK)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from ._common import check_output, progress_bar

__all__ = ["add_parser", "cartesian_positions", "run"]


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "to-joints",
        help="map a Cartesian trajectory (t,x,y,z) to joints by inverse kinematics",
        description=(
            "Read a Cartesian TCP trajectory (CSV with columns t,x,y,z in metres; base frame, "
            "or the task frame named by --task-frame, where a missing z column means z = 0, on "
            "the surface) and write the joint trajectory: CSV (t,<joint names>, radians) or, "
            "for a .json output, a ROS JointTrajectory message. The tool keeps the task frame's "
            "orientation."
        ),
    )
    p.add_argument("trajectory", type=Path, help="Cartesian trajectory CSV (t,x,y,z)")
    p.add_argument(
        "--robot", default="ur5", help="robot name (robots/<name>/config.json); default ur5"
    )
    p.add_argument(
        "--task-frame", default=None, help="task frame of the robot config (whiteboard, table)"
    )
    p.add_argument("-o", "--output", type=Path, required=True, help="output file, .csv or .json")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def cartesian_positions(path: Path, task_frame: str | None) -> tuple[np.ndarray, np.ndarray]:
    """Times (T,) [s] and positions (T, 3) [m] of a t,x,y,z CSV (no z in a task frame: z = 0)."""
    from ..demonstration import Demonstration
    from ..robot.exceptions import TrajectoryFileError

    demo = Demonstration.from_csv(path)
    cols = {n: demo.Y[:, i] for i, n in enumerate(demo.names)}
    if "x" not in cols or "y" not in cols or ("z" not in cols and task_frame is None):
        raise TrajectoryFileError(
            f"{path}: needs columns t,x,y,z (z may be left out with --task-frame), "
            f"got t,{','.join(demo.names)}"
        )
    z = cols.get("z", np.zeros_like(cols["x"]))
    return demo.t, np.column_stack([cols["x"], cols["y"], z])


def run(args: argparse.Namespace) -> int:
    """Run IK and write the output; returns the exit code."""
    from ..robot import Robot, solve_ik, write_joint_csv, write_joint_json
    from ..robot.exceptions import TrajectoryFileError

    suffix = args.output.suffix.lower()
    if suffix not in (".csv", ".json"):
        raise TrajectoryFileError(f"output {args.output} must end in .csv or .json")
    out = check_output(args.output, "the joint trajectory", inputs=(args.trajectory,))
    t, positions = cartesian_positions(args.trajectory, args.task_frame)
    robot = Robot.for_task(args.robot, args.task_frame)
    with progress_bar(args.quiet, desc="IK", unit="sample", total=t.size) as progress:
        result = solve_ik(robot, t, positions, task_frame=args.task_frame, progress=progress)
    if suffix == ".json":
        write_joint_json(result.trajectory, out)
    else:
        write_joint_csv(result.trajectory, out)
    print(
        f"{args.output}: {t.size} samples, {robot.nq} joints "
        f"({robot.config.name}, TCP {robot.tcp_frame}); "
        f"residual max {result.position_error.max() * 1e3:.3f} mm, "
        f"{np.degrees(result.orientation_error.max()):.3f} deg"
    )
    return 0
