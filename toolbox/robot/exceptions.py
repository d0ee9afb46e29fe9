"""Errors of the robot step, below :class:`toolbox.exceptions.RobotError`."""

from __future__ import annotations

from ..exceptions import FileFormatError, RobotError, UnreachableError

__all__ = [
    "RobotConfigError",
    "SceneError",
    "TrajectoryFileError",
    "UnknownNameError",
    "UnreachableError",
]


class RobotConfigError(RobotError, ValueError):
    """A robot configuration file (``robots/<name>/config.json``) is missing or malformed."""


class UnknownNameError(RobotError, KeyError):
    """A robot, task frame, scene, tool or box name is unknown; the message lists the valid ones."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class SceneError(RobotError, ValueError):
    """A scene cannot be built (bad scene file, bad grasp schedule, bad box placement)."""


class TrajectoryFileError(FileFormatError, RobotError):
    """A joint or Cartesian trajectory file does not have the columns the robot needs."""
