"""``dmp-toolbox to-joints``: Cartesian trajectory CSV -> joint trajectory (Pinocchio IK)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from ._common import check_output, progress_bar

__all__ = [
    "add_parser",
    "cartesian_pose",
    "cartesian_positions",
    "joint_setup",
    "run",
    "tool_rotations",
]


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "to-joints",
        help="map a Cartesian trajectory (t,x,y,z[,qw,qx,qy,qz]) to joints by inverse kinematics",
        description=(
            "Read a Cartesian TCP trajectory (CSV with columns t,x,y,z in metres; base frame, "
            "or the task frame named by --task-frame, where a missing z column means z = 0, on "
            "the surface) and write the joint trajectory: CSV (t,<joint names>, radians; the "
            "robot, tool frame, task frame and scene go into <name>.setup.json beside it) or, "
            "for a .json output, a ROS JointTrajectory message (that records them). With the "
            "columns qw,qx,qy,qz (a unit quaternion, scalar first: the tool's rotation from its "
            "rest orientation, expressed in the same frame; 1,0,0,0 is the rest orientation, the "
            "task frame's tool orientation or, without --task-frame, the home TCP orientation) "
            "the IK follows the full pose; without them the tool keeps its rest orientation."
        ),
    )
    p.add_argument(
        "trajectory", type=Path, help="Cartesian trajectory CSV (t,x,y,z and optionally qw..qz)"
    )
    p.add_argument(
        "--robot", default="ur5", help="robot name (robots/<name>/config.json); default ur5"
    )
    p.add_argument(
        "--task-frame", default=None, help="task frame of the robot config (whiteboard, table)"
    )
    p.add_argument("-o", "--output", type=Path, required=True, help="output file, .csv or .json")
    p.add_argument(
        "--orientation-tolerance",
        type=float,
        default=0.01,
        metavar="RAD",
        help="largest accepted TCP orientation residual [rad]; default 0.01",
    )
    p.add_argument(
        "--fit-limits",
        action="store_true",
        help="slow the path down to the shortest duration that keeps every joint within its "
        "position, velocity (and, with --max-acceleration, acceleration) limits",
    )
    p.add_argument(
        "--max-acceleration",
        type=float,
        default=None,
        metavar="RAD_S2",
        help="joint acceleration limit [rad/s^2] for --fit-limits (default: not limited)",
    )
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


def joint_setup(robot: Any, task_frame: str | None) -> dict[str, str | None]:
    """What a joint file records: the robot, its tool frame, the task frame and its scene.

    The scene is the robot's scene whose task frame is ``task_frame`` (``None`` if none is, or
    several are).
    """
    scenes = [s.name for s in robot.config.scenes.values() if s.task_frame == task_frame]
    return {
        "robot": robot.config.name,
        "tool_frame": robot.tcp_frame,
        "task_frame": task_frame,
        "scene": scenes[0] if task_frame is not None and len(scenes) == 1 else None,
    }


def cartesian_pose(
    path: Path, task_frame: str | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Times (T,) [s], positions (T, 3) [m] and TCP rotations (T, 3, 3) or None of a CSV.

    The rotations come from the columns qw, qx, qy, qz (all four or none; sign flips between
    samples are fixed, norms a little off 1 normalised with a warning).

    Raises:
        TrajectoryFileError: missing position columns. QuaternionError: only some of qw..qz,
            NaN, norms far from 1, or a tracking flip between samples.
    """
    from ..demonstration import Demonstration
    from ..dmp.quaternion import as_quaternions, continuous, quaternion_columns
    from ..robot.transforms import quaternion_matrices

    t, positions = cartesian_positions(path, task_frame)
    demo = Demonstration.from_csv(path)
    cols = quaternion_columns(demo.names)
    if cols is None:
        return t, positions, None
    q = continuous(as_quaternions(demo.Y[:, list(cols)]))
    return t, positions, quaternion_matrices(q)


def tool_rotations(robot: Any, rotations: np.ndarray, task_frame: str | None) -> np.ndarray:
    """TCP orientations (T, 3, 3) in the task (or base) frame from the quaternion columns.

    The columns are the tool's rotation from its rest orientation, in the task frame (or the base
    frame): ``R_tcp = R(q) R_rest`` with ``R_rest`` the task frame's tool orientation
    (``tool_rpy``), or the home TCP orientation without a task frame. So a captured tag lying
    flat on the board (q near 1, 0, 0, 0 in the board frame) keeps the tool at rest, and the
    tag's turns about the board's axes turn the tool about them.
    """
    from ..robot.transforms import matrix_from_rpy

    if task_frame is None:
        rest = robot.tool_rotation(None)
    else:
        rest = matrix_from_rpy(robot.config.task_frame(task_frame).tool_rpy)
    return np.asarray(rotations @ rest)


def run(args: argparse.Namespace) -> int:
    """Run IK and write the output; returns the exit code."""
    from ..exceptions import UnreachableError
    from ..robot import Robot, solve_ik, write_joint_csv, write_joint_json
    from ..robot.exceptions import TrajectoryFileError

    suffix = args.output.suffix.lower()
    if suffix not in (".csv", ".json"):
        raise TrajectoryFileError(f"output {args.output} must end in .csv or .json")
    out = check_output(args.output, "the joint trajectory", inputs=(args.trajectory,))
    if suffix == ".csv":  # its set-up file is written too: refuse a bad one before the IK
        from ..robot.export import setup_path

        check_output(setup_path(out), "the joint set-up", inputs=(args.trajectory,))
    t, positions, rotations = cartesian_pose(args.trajectory, args.task_frame)
    robot = Robot.for_task(args.robot, args.task_frame)
    if rotations is not None:
        rotations = tool_rotations(robot, rotations, args.task_frame)
    try:
        with progress_bar(args.quiet, desc="IK", unit="sample", total=t.size) as progress:
            if args.fit_limits:
                from ..robot.timing import fit_limits

                timed = fit_limits(
                    robot, t, positions, rotations, task_frame=args.task_frame,
                    acceleration_limit=args.max_acceleration,
                    orientation_tolerance=args.orientation_tolerance, progress=progress,
                )  # fmt: skip
                result = timed.ik
                if timed.limiting_joint is not None:
                    print(
                        f"timing: {timed.duration:.3f} s (x{timed.stretch:.3f}), set by the "
                        f"{timed.limiting_kind} limit of {timed.limiting_joint}"
                    )
            else:
                result = solve_ik(
                    robot,
                    t,
                    positions,
                    rotations,
                    task_frame=args.task_frame,
                    orientation_tolerance=args.orientation_tolerance,
                    progress=progress,
                )
    except UnreachableError as exc:
        if args.task_frame is not None:
            raise
        frames = ", ".join(robot.config.task_frames) or "none"
        raise UnreachableError(
            f"{exc}. The positions were read in the robot's base frame because --task-frame "
            f"was not given; if they are in a task frame, give --task-frame NAME "
            f"(robot {robot.config.name!r} has: {frames})",
            samples=exc.samples,
            distances=exc.distances,
        ) from None
    if suffix == ".json":
        write_joint_json(result.trajectory, out, setup=joint_setup(robot, args.task_frame))
    else:
        write_joint_csv(result.trajectory, out, setup=joint_setup(robot, args.task_frame))
    if suffix == ".csv":
        from ..robot.export import setup_path

        print(f"{setup_path(args.output)}: its robot, tool frame, task frame and scene")
    print(
        f"{args.output}: {t.size} samples, {robot.nq} joints "
        f"({robot.config.name}, TCP {robot.tcp_frame}, "
        f"{'full pose' if rotations is not None else 'position, fixed tool orientation'}); "
        f"residual max {result.position_error.max() * 1e3:.3f} mm position, "
        f"{result.orientation_error.max():.4f} rad "
        f"({np.degrees(result.orientation_error.max()):.3f} deg) orientation"
    )
    return 0
