"""``dmp-toolbox check``: simulate a joint trajectory in MuJoCo and print the report."""

from __future__ import annotations

import argparse
import sys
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
            "limit violations, collisions, the tool path and the tool orientation. Exit 0 pass, "
            "1 fail, 2 bad input."
        ),
    )
    p.add_argument("joints", type=Path, help="joint trajectory, .csv or .json")
    p.add_argument(
        "--robot",
        default=None,
        help="robot name; default the one the joint file records, else ur5",
    )
    p.add_argument(
        "--scene",
        default=None,
        help=(
            "scene of the robot config (whiteboard, table); default the one the joint file records "
            "(a .json file in itself, a .csv file in <name>.setup.json beside it), else none: the "
            "robot alone, with nothing to touch or collide with"
        ),
    )
    p.add_argument(
        "--target",
        type=Path,
        default=None,
        help="Cartesian TCP target CSV (t,x,y,z, optionally qw,qx,qy,qz; in the scene's task "
        "frame, z may be left out) to report the tool path (and orientation) against",
    )
    p.add_argument(
        "--frames",
        type=Path,
        default=None,
        help="folder to render PNG frames into (created if missing)",
    )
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
        load_config,
        read_joint_csv,
        read_joint_json,
        render_frames,
    )
    from ..robot.exceptions import TrajectoryFileError
    from ..robot.export import read_joint_setup, setup_path

    suffix = args.joints.suffix.lower()
    if suffix not in (".csv", ".json"):
        raise TrajectoryFileError(f"{args.joints}: the joint trajectory must be .csv or .json")
    if args.frames is not None and args.frames.exists() and not args.frames.is_dir():
        raise InvalidParameterError(
            f"--frames {args.frames}: it is a file; give a folder (created if missing)"
        )
    if args.n_frames < 1:
        raise InvalidParameterError(f"--n-frames must be >= 1, got {args.n_frames}")
    check_input(args.joints, "joint trajectory")
    if args.target is not None:
        check_input(args.target, "target trajectory")
    trajectory = read_joint_json(args.joints) if suffix == ".json" else read_joint_csv(args.joints)
    setup = read_joint_setup(args.joints)
    robot_name = args.robot or setup.get("robot") or "ur5"
    scene_name = args.scene
    if scene_name is None and setup.get("scene") and robot_name == setup.get("robot"):
        scene_name = setup["scene"]
        source = args.joints.name if suffix == ".json" else setup_path(args.joints).name
        print(f"scene: {scene_name} (recorded in {source}; --scene NAME overrides it)")
    task_frame = None
    if scene_name is not None:
        task_frame = load_config(robot_name).scene(scene_name).task_frame
    else:
        names = ", ".join(load_config(robot_name).scenes) or "none"
        print(
            "warning: no --scene: the trajectory runs in an empty world (the robot alone, no "
            f"board, table or boxes to touch or collide with); give --scene NAME (robot "
            f"{robot_name!r} has: {names})",
            file=sys.stderr,
        )
    robot = Robot.for_task(robot_name, task_frame)
    trajectory = trajectory.reorder(robot.joint_names)
    scene = Scene(robot, scene_name)
    target = target_rotations = None
    if args.target is not None:
        import numpy as np

        from ..robot import targets_in_base
        from .to_joints import cartesian_pose, tool_rotations

        t_target, positions, rotations = cartesian_pose(args.target, task_frame)
        if rotations is not None:
            rotations = tool_rotations(robot, rotations, task_frame)
        base, base_rot = targets_in_base(robot, positions, rotations, task_frame=task_frame)
        target = np.column_stack([np.interp(trajectory.t, t_target, base[:, i]) for i in range(3)])
        if rotations is not None:
            nearest = np.clip(np.searchsorted(t_target, trajectory.t), 0, t_target.size - 1)
            target_rotations = base_rot[nearest]
    with progress_bar(args.quiet, desc="MuJoCo", unit="step", total=1) as progress:
        report = check_trajectory(
            scene,
            trajectory,
            target_positions=target,
            target_rotations=target_rotations,
            n_frames=args.n_frames if args.frames else 0,
            progress=progress,
        )
    print(report.summary())
    if args.frames is not None:
        args.frames.mkdir(parents=True, exist_ok=True)
        paths = render_frames(scene, report.frames, args.frames)
        print(f"rendered {len(paths)} frames into {args.frames}")
    return 0 if report.passed else 1
