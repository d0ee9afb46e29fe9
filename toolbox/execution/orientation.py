r"""The orientation part of an executor: a quaternion DMP's stepper behind the qw..qz columns.

A skill with an orientation holds the columns ``qw, qx, qy, qz`` (a unit quaternion, scalar
first, as MuJoCo), learned by one quaternion DMP rather than as four scalars. Its stepper
(the quaternion DMP's ``stepper()``) integrates the orientation; the executor steps it with the
same control step and returns its quaternion in those columns. What a stepper must provide is
:class:`OrientationStepper`; the executor's velocity and acceleration of those columns are the
quaternion's time derivatives from the stepper's world-frame angular velocity
:math:`\omega` and acceleration :math:`\dot\omega`:

.. math:: \dot q = \tfrac12 (0, \omega) \otimes q, \qquad
   \ddot q = \tfrac12 \big((0, \dot\omega) \otimes q + (0, \omega) \otimes \dot q\big).

Phase stopping slows the orientation by stepping it with the control step times the phase
rate factor :math:`1 / (1 + \alpha_e \lVert e \rVert^2)`: the stepper has no phase of its own
to slow, so its whole motion (not only its phase) waits.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["QUATERNION_COLUMNS", "OrientationStepper", "quaternion_rates"]

#: the orientation columns, scalar first
QUATERNION_COLUMNS = ("qw", "qx", "qy", "qz")


@runtime_checkable
class OrientationStepper(Protocol):
    """What the executor needs of an orientation stepper.

    Attributes:
        q: the current orientation (4,), (w, x, y, z), unit norm.
        velocity: world-frame angular velocity (3,) [rad/s].
        acceleration: world-frame angular acceleration (3,) [rad/s^2].
        done: whether its duration has elapsed.
    """

    q: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]

    @property
    def done(self) -> bool:
        """Whether its duration has elapsed."""
        ...

    def step(self, dt: float) -> NDArray[np.float64]:
        """Advance by ``dt`` [s]; the new orientation (4,)."""
        ...

    def set_goal(self, goal: ArrayLike) -> None:
        """Switch to a new goal orientation (w, x, y, z) without a jump."""
        ...

    def set_duration(self, duration: float) -> None:
        """Change the duration [s] from now on."""
        ...


def _product(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Hamilton product of (w, x, y, z) quaternions."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def quaternion_rates(
    q: ArrayLike, omega: ArrayLike, omega_dot: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """dq/dt and d2q/dt2 (each (4,)) from q (4,), omega (3,) [rad/s], domega/dt (3,) [rad/s^2]."""
    qq = np.asarray(q, dtype=float)
    w = np.concatenate([[0.0], np.asarray(omega, dtype=float)])
    wd = np.concatenate([[0.0], np.asarray(omega_dot, dtype=float)])
    qd = 0.5 * _product(w, qq)
    return qd, 0.5 * (_product(wd, qq) + _product(w, qd))
