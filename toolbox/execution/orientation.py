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

The stepper is stepped in the scalar part's substeps (so that it reproduces the quaternion
DMP's rollout on the same grid). Phase stopping slows the orientation by stepping it with the
step times the phase rate factor :math:`1 / (1 + \alpha_e \lVert e \rVert^2)`: the stepper
has no phase of its own to slow, so its whole motion (not only its phase) waits.
:class:`QuaternionPart` is the lean stepper the executor uses for a skill's orientation.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["QUATERNION_COLUMNS", "OrientationStepper", "QuaternionPart", "quaternion_rates"]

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

    @property
    def q(self) -> NDArray[np.float64]:
        """The current orientation (4,)."""
        ...

    @property
    def velocity(self) -> NDArray[np.float64]:
        """World-frame angular velocity (3,) [rad/s]."""
        ...

    @property
    def acceleration(self) -> NDArray[np.float64]:
        """World-frame angular acceleration (3,) [rad/s^2]."""
        ...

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


class QuaternionPart:
    """A lean stepper of a fitted quaternion DMP for the executor (an :class:`OrientationStepper`).

    The same update as the model's ``stepper()`` (:mod:`toolbox.dmp.quaternion_stepper`): the
    log error e and ``z = tau de/dt`` advanced by the exact one-step maps, the orientation
    ``Exp(-e) g``. What makes it lean: the forcing terms are computed ahead for a block of steps
    (:class:`~toolbox.execution.forcing.BandedForcing` on the model's weights, as its
    ``forcing``), the per-step arithmetic is on plain floats, and the angular
    velocity and acceleration are computed only when read. Goal and duration changes go through
    the model's stepper rules (Koutras and Doulgeri 2020: orientation and angular velocity do
    not jump).

    Args:
        model: a fitted :class:`~toolbox.dmp.DiscreteQuaternionDMP` or
            :class:`~toolbox.dmp.RhythmicQuaternionDMP`.
        goal, start, amplitude, duration: as the model's ``rollout``.
    """

    def __init__(
        self,
        model: Any,
        goal: ArrayLike | None = None,
        start: ArrayLike | None = None,
        amplitude: float | None = None,
        duration: float | None = None,
    ) -> None:
        from ..dmp.orientation_primitive import from_log_error
        from .forcing import BandedForcing

        self._model = model
        w = np.asarray(model.weights_, dtype=float)
        self._banded = BandedForcing(
            [_Axis(model.pattern, model.nfs, model.alpha_z, w[:, i]) for i in range(3)]
        )
        self._problem = model.problem(goal, start, amplitude, duration)
        self._start = from_log_error(self._problem.goal, self._problem.e0[None, :])[0]
        self._goal: NDArray[np.float64] | None = None if goal is None else self._problem.goal
        self._amplitude, self._duration = amplitude, duration
        self._u_end = model.duration_ / model.problem().tau
        self._u = 0.0
        self._e = [float(v) for v in self._problem.e0]
        self._z = [float(v) for v in self._problem.z0]
        self._f = [float(v) for v in self._forcing(np.zeros(1))[0]]
        self._maps: dict[float, tuple[float, ...]] = {}
        self._g_cache: tuple[Any, tuple[float, float, float, float]] = (None, (1.0, 0.0, 0.0, 0.0))
        self._block: list[list[float]] = []
        self._block_h, self._row = -1.0, 0
        self.t = 0.0
        self._update_q()

    def _forcing(self, u: NDArray[np.float64]) -> NDArray[np.float64]:
        """The forcing term (N, 3) at phase times ``u`` = t / tau (the model's ``forcing``)."""
        shape = self._banded.shape_at(np.repeat(u[:, None], 3, axis=1))
        return np.asarray(shape @ self._problem.mix.T, dtype=float)

    def _update_q(self) -> None:
        e0, e1, e2 = self._e
        angle = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
        c = math.cos(0.5 * angle)
        s = -0.5 * _sinc_half(angle)  # Exp(-e): (cos(|e|/2), -sin(|e|/2) e / |e|)
        aw, ax, ay, az = c, s * e0, s * e1, s * e2
        gw, gx, gy, gz = self._g
        self.q = np.array(
            (
                aw * gw - ax * gx - ay * gy - az * gz,
                aw * gx + ax * gw + ay * gz - az * gy,
                aw * gy - ax * gz + ay * gw + az * gx,
                aw * gz + ax * gy - ay * gx + az * gw,
            )
        )

    @property
    def _g(self) -> tuple[float, float, float, float]:
        if self._g_cache[0] is not self._problem:
            g = self._problem.goal
            self._g_cache = (self._problem, (float(g[0]), float(g[1]), float(g[2]), float(g[3])))
        return self._g_cache[1]

    def _motion(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        from ..dmp.angular import NUMPY, angular_motion

        a, tau = self._model.alpha_z, self._problem.tau
        e, z, f = np.array(self._e), np.array(self._z), np.array(self._f)
        ed = z / tau
        edd = (-(a * a) / 4.0 * e - a * z + f) / tau**2
        col = [np.array([v]) for v in (*e, *ed, *edd)]
        omega, omega_dot = angular_motion(NUMPY, tuple(col[0:3]), tuple(col[3:6]), tuple(col[6:9]))  # type: ignore[arg-type]
        return np.array([float(w[0]) for w in omega]), np.array([float(w[0]) for w in omega_dot])

    @property
    def velocity(self) -> NDArray[np.float64]:
        """World-frame angular velocity (3,) [rad/s]."""
        return self._motion()[0]

    @property
    def acceleration(self) -> NDArray[np.float64]:
        """World-frame angular acceleration (3,) [rad/s^2]."""
        return self._motion()[1]

    @property
    def done(self) -> bool:
        """Whether the (scaled) demonstrated duration has elapsed."""
        return self._u >= self._u_end - 1e-12

    def step(self, dt: float) -> NDArray[np.float64]:
        """Advance by ``dt`` [s] (> 0, checked by the executor); the new orientation (4,)."""
        tau = self._problem.tau
        maps = self._maps.get(dt)
        if maps is None:
            from ..dmp.integration import step_maps

            maps = tuple(float(m) for m in step_maps(self._model.alpha_z, tau, dt))
            self._maps[dt] = maps
        if dt != self._block_h or self._row >= len(self._block):
            du = dt / tau
            self._block = self._forcing(self._u + du * np.arange(1, 65)).tolist()
            self._block_h, self._row, self._block_u0 = dt, 0, self._u
        f1 = self._block[self._row]
        self._row += 1
        e11, e12, e21, e22, g0y, g0v, g1y, g1v = maps
        (a0, a1, a2), (z0, z1, z2), (f0, f1_, f2) = self._e, self._z, self._f
        h0, h1, h2 = f1
        self._e = [
            e11 * a0 + e12 * z0 + g0y * f0 + g1y * h0,
            e11 * a1 + e12 * z1 + g0y * f1_ + g1y * h1,
            e11 * a2 + e12 * z2 + g0y * f2 + g1y * h2,
        ]
        self._z = [
            e21 * a0 + e22 * z0 + g0v * f0 + g1v * h0,
            e21 * a1 + e22 * z1 + g0v * f1_ + g1v * h1,
            e21 * a2 + e22 * z2 + g0v * f2 + g1v * h2,
        ]
        self._f = f1
        self._u = self._block_u0 + (dt / tau) * self._row
        self.t += dt
        self._update_q()
        return self.q.copy()

    def set_goal(self, goal: ArrayLike) -> None:
        """Switch to a new goal (anchor, if rhythmic) orientation; q and omega do not jump.

        Raises:
            NotARotationError: not a unit quaternion (w, x, y, z).
        """
        from ..dmp.orientation_primitive import log_error
        from ..dmp.quaternion import as_rotation
        from ..dmp.quaternion_stepper import _jacobian

        g = as_rotation(goal, "goal")
        omega = self.velocity
        fresh = self._model.problem(g, self._start, self._amplitude, self._duration)
        e = log_error(g, self.q[None, :])[0]
        ed = -np.linalg.solve(_jacobian(e), omega)
        self._goal = g
        self._problem = fresh._replace(e0=e, z0=fresh.tau * ed)
        self._reset_state(e, fresh.tau * ed)

    def set_duration(self, duration: float) -> None:
        """Change the total duration [s]; the phase and the angular velocity continue smoothly."""
        fresh = self._model.problem(self._goal, self._start, self._amplitude, duration)
        self._duration = duration
        scale = fresh.tau / self._problem.tau
        self._problem = self._problem._replace(tau=fresh.tau)
        self._reset_state(np.array(self._e), np.array(self._z) * scale)

    def _reset_state(self, e: NDArray[np.float64], z: NDArray[np.float64]) -> None:
        self._e, self._z = [float(v) for v in e], [float(v) for v in z]
        self._f = [float(v) for v in self._forcing(np.array([self._u]))[0]]
        self._maps.clear()
        self._block_h = -1.0
        self._block = []
        self._update_q()


class _Axis(NamedTuple):
    """One axis of a quaternion DMP's forcing term, as :class:`BandedForcing` reads a model."""

    pattern: str
    nfs: int
    alpha_z: float
    weights_: NDArray[np.float64]


def _sinc_half(angle: float) -> float:
    """``2 sin(angle / 2) / angle`` (1 at 0): the factor of the rotation vector in Exp."""
    if angle < 1e-6:
        return 1.0 - angle * angle / 24.0
    return 2.0 * math.sin(0.5 * angle) / angle
