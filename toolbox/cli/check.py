"""``dmp-toolbox check``: simulate a joint trajectory in MuJoCo and print the report."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ._common import check_input, progress_bar

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "check",
        help="check a joint trajectory in MuJoCo (exit 0 pass, 1 fail, 2 bad input)",
        description=(
            "Track the joint trajectory (CSV t,<joint names> or ROS JointTrajectory JSON) with "
            "position actuators in MuJoCo, in the robot's scene, and report tracking error, joint "
            "limit violations, collisions and the tool path. Exit 0 pass, 1 fail, 2 bad input."
        ),
    )
    p.add_argument("joints", type=Path, help="joint trajectory, .csv or .json")
    p.add_argument("--robot", default="ur5", help="robot name; default ur5")
    p.add_argument("--scene", default=None, help="scene of the robot config (whiteboard, table)")
    p.add_argument(
        "--target",
        type=Path,
        default=None,
        help="Cartesian TCP target CSV (t,x,y,z; in the scene's task frame, z may be left out) "
        "to report the tool path against",
    )
    p.add_argument("--frames", type=Path, default=None, help="folder to render PNG frames into")
    p.add_argument("--n-frames", type=int, default=8, help="number of frames with --frames (8)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the check; returns 0 (pass) or 1 (fail)."""
    from ..exceptions import InvalidParameterError
    from ..robot import (
        Robot,
        Scene,
        check_trajectory,
        read_joint_csv,
        read_joint_json,
        render_frames,
    )
    from ..robot.exceptions import TrajectoryFileError

    suffix = args.joints.suffix.lower()
    if suffix not in (".csv", ".json"):
        raise TrajectoryFileError(f"{args.joints}: the joint trajectory must be .csv or .json")
    if args.frames is not None and not args.frames.is_dir():
        raise InvalidParameterError(f"--frames {args.frames}: no such folder")
    if args.n_frames < 1:
        raise InvalidParameterError(f"--n-frames must be >= 1, got {args.n_frames}")
    check_input(args.joints, "joint trajectory")
    if args.target is not None:
        check_input(args.target, "target trajectory")
    trajectory = read_joint_json(args.joints) if suffix == ".json" else read_joint_csv(args.joints)
    task_frame = None
    if args.scene is not None:
        from ..robot import load_config

        task_frame = load_config(args.robot).scene(args.scene).task_frame
    robot = Robot.for_task(args.robot, task_frame)
    trajectory = trajectory.reorder(robot.joint_names)
    scene = Scene(robot, args.scene)
    target = None
    if args.target is not None:
        import numpy as np

        from ..robot import targets_in_base
        from .to_joints import cartesian_positions

        t_target, positions = cartesian_positions(args.target, task_frame)
        base, _ = targets_in_base(robot, positions, task_frame=task_frame)
        target = np.column_stack([np.interp(trajectory.t, t_target, base[:, i]) for i in range(3)])
    with progress_bar(args.quiet, desc="MuJoCo", unit="step", total=1) as progress:
        report = check_trajectory(
            scene,
            trajectory,
            target_positions=target,
            n_frames=args.n_frames if args.frames else 0,
            progress=progress,
        )
    print(report.summary())
    if args.frames is not None:
        paths = render_frames(scene, report.frames, args.frames)
        print(f"rendered {len(paths)} frames into {args.frames}")
    return 0 if report.passed else 1
