"""The robot's kinematic model: Pinocchio loaded from the config's URDF, with its tool."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from .config import RobotConfig, TaskFrameConfig, ToolConfig, load_config
from .exceptions import RobotConfigError, UnknownNameError
from .transforms import matrix_from_rpy, pose

__all__ = ["Robot", "urdf_path"]


def urdf_path(model: str, folder: Path | None = None) -> Path:
    """The URDF file of a robot model: a URDF file's path or an example-robot-data name.

    Args:
        model: a path ending in ``.urdf`` (relative to ``folder``), or an example-robot-data name
            (``"ur5"``, ``"panda"``...).
        folder: the folder a relative URDF path starts from (the robot config's folder); ``None``
            for the current folder.

    Raises:
        RobotConfigError: the URDF file does not exist.
        UnknownNameError: example-robot-data has no such robot (the message lists its names).
    """
    import example_robot_data as erd

    if model.endswith(".urdf"):
        path = (Path(folder or ".") / model).expanduser().resolve()
        if not path.is_file():
            raise RobotConfigError(f"the URDF file {path} does not exist")
        return path

    loader = erd.ROBOTS.get(model)
    if loader is None:
        raise UnknownNameError(
            f"example-robot-data has no robot {model!r}; valid: {', '.join(erd.ROBOTS)}"
        )
    folder = Path(erd.getModelPath(loader.path)) / loader.path / loader.urdf_subpath
    return (folder / loader.urdf_filename).resolve()


class Robot:
    """A robot: Pinocchio model and data, joint limits, tool centre point and task frames.

    The model is the configuration's URDF (its own file, or an example-robot-data one) with the
    configuration's locked joints removed (the Panda's fingers), so ``nq`` is the number of driven
    joints. The tool centre point (TCP) is the configured tool frame (UR5 ``tool0``, Panda
    ``panda_hand_tcp``), or, when a tool is mounted, the tool's TCP (the eraser's face), added as
    the frame ``"<tool>_tcp"``.

    Args:
        config: the robot configuration (see :func:`load_config`).
        tool: name of a tool of the configuration to mount, or ``None``.

    Attributes:
        config: the configuration.
        tool: the mounted tool or ``None``.
        model, data: Pinocchio model and data (only position-level kinematics are used).
        joint_names: the driven joints' names, Pinocchio's order (nq,).
        lower, upper: joint position limits (nq,) [rad].
        velocity_limit: joint velocity limits (nq,) [rad/s].
        tcp_frame: name of the TCP frame; ``tcp_id`` its Pinocchio frame index.
        home: home configuration (nq,) [rad].
    """

    def __init__(self, config: RobotConfig, *, tool: str | None = None) -> None:
        self.config = config
        self.tool: ToolConfig | None = None if tool is None else config.tool(tool)
        self.urdf = urdf_path(config.model, config.folder)
        full = pin.buildModelFromUrdf(str(self.urdf))
        locked = []
        for name in config.locked_joints:
            if not full.existJointName(name):
                raise RobotConfigError(f"{config.name}: locked joint {name!r} is not in the model")
            locked.append(full.getJointId(name))
        self.locked_q = pin.neutral(full)
        for name, value in config.locked_joints.items():
            self.locked_q[full.joints[full.getJointId(name)].idx_q] = value
        self.model = pin.buildReducedModel(full, locked, self.locked_q) if locked else full
        if not self.model.existFrame(config.tool_frame):
            raise RobotConfigError(
                f"{config.name}: tool frame {config.tool_frame!r} is not in the model"
            )
        self.tcp_frame = config.tool_frame
        if self.tool is not None:
            base = self.model.frames[self.model.getFrameId(config.tool_frame)]
            offset = pin.SE3(np.eye(3), np.asarray(self.tool.tcp_xyz, dtype=float))
            frame = pin.Frame(
                f"{self.tool.name}_tcp",
                base.parentJoint,
                self.model.getFrameId(config.tool_frame),
                base.placement * offset,
                pin.FrameType.OP_FRAME,
            )
            self.model.addFrame(frame)
            self.tcp_frame = frame.name
        self.tcp_id = self.model.getFrameId(self.tcp_frame)
        self.data = self.model.createData()
        self.joint_names = tuple(self.model.names[i] for i in range(1, self.model.njoints))
        if len(self.joint_names) != self.model.nq:
            raise RobotConfigError(
                f"{config.name}: only one-degree-of-freedom joints are supported"
            )
        self.lower = np.array(self.model.lowerPositionLimit, dtype=float)
        self.upper = np.array(self.model.upperPositionLimit, dtype=float)
        vlim = config.velocity_limits or tuple(self.model.velocityLimit)
        self.velocity_limit = np.array(vlim, dtype=float)
        if len(config.home) != self.model.nq:
            raise RobotConfigError(
                f"{config.name}: home has {len(config.home)} values, "
                f"the model {self.model.nq} joints"
            )
        self.home = np.array(config.home, dtype=float)

    @classmethod
    def load(cls, robot: str | os.PathLike[str], *, tool: str | None = None) -> Robot:
        """Load by robot name (``"ur5"``, ``"panda"``) or ``config.json`` path; see the class."""
        return cls(load_config(robot), tool=tool)

    @classmethod
    def for_task(cls, robot: str | os.PathLike[str], task_frame: str | None) -> Robot:
        """Load the robot with the tool its task frame uses (no tool for ``task_frame=None``)."""
        config = load_config(robot)
        tool = None if task_frame is None else config.task_frame(task_frame).tool
        return cls(config, tool=tool)

    @property
    def nq(self) -> int:
        """Number of driven joints."""
        return int(self.model.nq)

    def __repr__(self) -> str:
        return f"Robot({self.config.name!r}, nq={self.nq}, tcp={self.tcp_frame!r})"

    # --- frames -----------------------------------------------------------------------------------
    def task_frame(self, name: str) -> pin.SE3:
        """Placement of the task frame ``name`` in the base frame."""
        frame: TaskFrameConfig = self.config.task_frame(name)
        return pose(frame.xyz, frame.rpy)

    def to_task_frame(
        self, name: str, positions: ArrayLike, rotations: ArrayLike | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
        """Base-frame positions (N, 3) [m] and rotations (N, 3, 3) in the task frame ``name``."""
        frame = self.task_frame(name)
        P = (np.asarray(positions, dtype=float) - frame.translation) @ frame.rotation
        if rotations is None:
            return P, None
        return P, np.einsum("ji,njk->nik", frame.rotation, np.asarray(rotations, dtype=float))

    def tool_rotation(self, task_frame: str | None = None) -> NDArray[np.float64]:
        """Default tool orientation (3, 3) in the base frame: the task frame's, or home's TCP."""
        if task_frame is None:
            return self.tcp_pose(self.home).rotation.copy()
        frame = self.config.task_frame(task_frame)
        return self.task_frame(task_frame).rotation @ matrix_from_rpy(frame.tool_rpy)

    def start_configuration(self, task_frame: str | None = None) -> NDArray[np.float64]:
        """The configuration IK starts from: the task frame's home if set, else the robot's."""
        if task_frame is not None:
            home = self.config.task_frame(task_frame).home
            if home is not None:
                return np.array(home, dtype=float)
        return self.home.copy()

    # --- kinematics -------------------------------------------------------------------------------
    def tcp_pose(self, q: ArrayLike) -> pin.SE3:
        """Placement of the TCP in the base frame for one configuration (nq,) [rad]."""
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        return self.data.oMf[self.tcp_id].copy()

    def tcp_path(self, Q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """TCP positions (T, 3) [m] and rotations (T, 3, 3) for configurations (T, nq) [rad]."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        pos = np.empty((Q.shape[0], 3))
        rot = np.empty((Q.shape[0], 3, 3))
        model, data, fid = self.model, self.data, self.tcp_id
        for k, q in enumerate(Q):
            pin.forwardKinematics(model, data, q)
            oMf = pin.updateFramePlacement(model, data, fid)
            pos[k] = oMf.translation
            rot[k] = oMf.rotation
        return pos, rot
