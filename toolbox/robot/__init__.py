"""Robots: Cartesian paths to joint trajectories (Pinocchio IK), checked in MuJoCo, exported.

The last stage of the data flow::

    Cartesian path (t, x, y, z [, orientation])  --solve_ik-->  JointTrajectory
    JointTrajectory  --check_trajectory (MuJoCo Scene)-->  CheckReport (pass / fail, why)
    JointTrajectory  --write_joint_csv / _json / _bag-->  CSV / ROS JointTrajectory JSON / rosbag2

Robots are described by data that ships with the package (the repository's ``robots/`` folder,
read with :mod:`toolbox._resources`): ``<name>/config.json`` (URDF, tool frame, home, tools, task
frames, scenes) and MJCF scenes in ``scenes/``; a user's own configurations live in the folders
named by ``DMP_TOOLBOX_ROBOTS``. Task frames: the whiteboard frame has x right, y up on the board
and z out of the board towards the robot, its origin at the lower-left corner of the working area;
the table frame has z up from the table top.

Conventions: SI units (m, rad, s); joint names and order are Pinocchio's; quaternions are converted
between MuJoCo (w, x, y, z) and Pinocchio (x, y, z, w) only in :mod:`toolbox.robot.transforms`.
"""

from ..exceptions import RobotError, UnreachableError
from .check import check_trajectory
from .config import (
    RobotConfig,
    SceneConfig,
    TaskFrameConfig,
    ToolConfig,
    available_robots,
    load_config,
)
from .coverage import coverage, coverage_mask, wiped_fraction
from .exceptions import (
    RobotConfigError,
    SceneError,
    TrajectoryFileError,
    UnknownNameError,
)
from .export import read_joint_csv, read_joint_json, to_ros_dict, write_joint_csv, write_joint_json
from .ik import IKResult, solve_ik, targets_in_base
from .model import Robot
from .render import render_frames
from .report import CheckReport, Collision, GraspEvent
from .rosbag import read_joint_bag, write_joint_bag
from .scene import Scene
from .trajectory import JointTrajectory

__all__ = [
    "CheckReport",
    "Collision",
    "GraspEvent",
    "IKResult",
    "JointTrajectory",
    "Robot",
    "RobotConfig",
    "RobotConfigError",
    "RobotError",
    "Scene",
    "SceneConfig",
    "SceneError",
    "TaskFrameConfig",
    "ToolConfig",
    "TrajectoryFileError",
    "UnknownNameError",
    "UnreachableError",
    "available_robots",
    "check_trajectory",
    "coverage",
    "coverage_mask",
    "load_config",
    "read_joint_bag",
    "read_joint_csv",
    "read_joint_json",
    "render_frames",
    "solve_ik",
    "targets_in_base",
    "to_ros_dict",
    "wiped_fraction",
    "write_joint_bag",
    "write_joint_csv",
    "write_joint_json",
]
