"""What a DMP's ``rollout()`` returns: the integrated motion, not a recording.

A rollout is the DMP's own output: time stamps, the state and its *exact* derivatives from the
integrator, in the units the DMP was fitted in. A :class:`~toolbox.demonstration.Demonstration` is
a recording (its derivatives are central differences unless given, it is read from and written to
files); :meth:`Rollout.to_demonstration` converts where a caller needs one (to save it as CSV, to
learn from it, to plot it beside the recording).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..demonstration import Demonstration

__all__ = ["Rollout"]


@dataclass(frozen=True, eq=False)
class Rollout:
    """The motion a DMP integrates: positions, velocities and accelerations on a time grid.

    Attributes:
        t: time stamps, shape (T,) [s].
        y: the state, shape (T,) for a scalar DMP (units of the demonstration) or (T, 4) for a
            quaternion DMP (unit quaternions (w, x, y, z), scalar first).
        yd: the exact first derivative dy/dt, the shape of ``y`` [units/s].
        ydd: the exact second derivative, the shape of ``y`` [units/s^2].
        names: the column names, one per column of ``y`` (one name for a scalar DMP: the name
            it was fitted with, ``"y"`` by default; qw, qx, qy, qz for a quaternion DMP).
    """

    t: NDArray[np.float64]
    y: NDArray[np.float64]
    yd: NDArray[np.float64]
    ydd: NDArray[np.float64]
    names: tuple[str, ...]

    def __len__(self) -> int:
        """The number of samples T."""
        return int(self.t.size)

    @property
    def duration(self) -> float:
        """``t[-1] - t[0]`` [s]."""
        return float(self.t[-1] - self.t[0])

    @property
    def columns(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(y, yd, ydd)`` as columns, each of shape (T, D) (D = 1 for a scalar DMP)."""
        return (_as_columns(self.y), _as_columns(self.yd), _as_columns(self.ydd))

    def to_demonstration(self, names: Sequence[str] | None = None) -> Demonstration:
        """The rollout as a :class:`~toolbox.demonstration.Demonstration`, exact derivatives kept.

        Args:
            names: column names, one per column of ``y`` (default: :attr:`names`).

        Returns:
            A Demonstration with ``t``, ``Y = y`` as columns (T, D), ``Yd`` and ``Ydd``.

        Raises:
            DemonstrationError: ``names`` of the wrong length, repeated or empty.
        """
        y, yd, ydd = self.columns
        return Demonstration(self.t, y, self.names if names is None else names, Yd=yd, Ydd=ydd)


def _as_columns(values: NDArray[np.float64]) -> NDArray[np.float64]:
    """``values`` of shape (T,) or (T, D) as (T, D)."""
    return values.reshape(values.shape[0], -1)
