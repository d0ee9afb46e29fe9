"""The joint trajectory: time stamps and joint positions, with the joints' names."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..demonstration import Demonstration
from .exceptions import TrajectoryFileError

__all__ = ["JointTrajectory"]


@dataclass(frozen=True, eq=False)
class JointTrajectory:
    """Joint positions over time.

    Attributes:
        t: time stamps (T,), strictly increasing [s].
        q: joint positions (T, nq) [rad].
        joint_names: one name per column (nq,), Pinocchio's joint names.
    """

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    joint_names: tuple[str, ...]

    def __post_init__(self) -> None:
        demo = Demonstration(self.t, self.q, list(self.joint_names))  # validates shapes, NaN, time
        object.__setattr__(self, "t", demo.t)
        object.__setattr__(self, "q", demo.Y)
        object.__setattr__(self, "joint_names", demo.names)

    @classmethod
    def from_arrays(cls, t: ArrayLike, q: ArrayLike, joint_names: Sequence[str]) -> JointTrajectory:
        """Build from arrays; raises :class:`~toolbox.exceptions.DemonstrationError` if invalid."""
        return cls(np.asarray(t, dtype=float), np.asarray(q, dtype=float), tuple(joint_names))

    @property
    def qd(self) -> NDArray[np.float64]:
        """Joint velocities (T, nq) [rad/s]: second-order finite differences of ``q``."""
        if self.t.size < 3:
            return np.gradient(self.q, self.t, axis=0, edge_order=1)
        return np.gradient(self.q, self.t, axis=0, edge_order=2)

    @property
    def duration(self) -> float:
        """Length of the trajectory [s]."""
        return float(self.t[-1] - self.t[0])

    def __len__(self) -> int:
        return int(self.t.size)

    def __repr__(self) -> str:
        return (
            f"JointTrajectory(T={len(self)}, duration={self.duration:.3f} s, nq={self.q.shape[1]})"
        )

    def to_demonstration(self) -> Demonstration:
        """The same data as a :class:`~toolbox.Demonstration` (columns named after the joints)."""
        return Demonstration(self.t, self.q, list(self.joint_names))

    def reorder(self, joint_names: Sequence[str]) -> JointTrajectory:
        """The columns in the order of ``joint_names`` (a robot's order).

        Raises:
            TrajectoryFileError: the names are not the same set as this trajectory's.
        """
        wanted = tuple(joint_names)
        if sorted(wanted) != sorted(self.joint_names):
            raise TrajectoryFileError(
                f"the trajectory's joints {list(self.joint_names)} are not "
                f"the robot's {list(wanted)}"
            )
        idx = [self.joint_names.index(n) for n in wanted]
        return JointTrajectory(self.t, self.q[:, idx], wanted)
