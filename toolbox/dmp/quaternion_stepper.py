r"""Online execution of a quaternion DMP: one integration step at a time, goal changes included.

:class:`QuaternionStepper` advances the phase and the log-error system of
:mod:`toolbox.dmp.orientation_primitive` by ``dt`` per call, with the exact one-step update of
:func:`toolbox.dmp.integration.step_maps` (the forcing term held linear over the step), so
stepping on a uniform grid reproduces :meth:`~toolbox.dmp.DiscreteQuaternionDMP.rollout` on that
grid. The orientation is ``Exp(-e) g`` at every step: unit norm to rounding, never renormalised.

**Goal changes** (the goal switching of Koutras and Doulgeri 2020). The physical state is the
orientation q and the angular velocity :math:`\omega`; :meth:`QuaternionStepper.set_goal`
recomputes the log error to the new goal, :math:`e' = \mathrm{Log}(g' \bar q)`, and its rate
from :math:`\omega = J(-e')(-\dot e')` (left Jacobian of SO(3)). q and :math:`\omega` do not
jump; the error dynamics stay the linear ones, so the new goal is reached as a position DMP
reaches its goal.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import check_positive
from .angular import NUMPY, angular_motion
from .integration import step_maps
from .orientation_primitive import OrientationProblem, from_log_error, log_error
from .quaternion import as_rotation

__all__ = ["QuaternionStepper"]


def _jacobian(e: NDArray[np.float64]) -> NDArray[np.float64]:
    """The matrix J(-e) (3, 3) with ``omega = J(-e) (-de/dt)``."""
    zero = (np.zeros(1),) * 3
    cols = []
    for i in range(3):
        unit = tuple(np.array([-1.0 if j == i else 0.0]) for j in range(3))
        omega, _ = angular_motion(NUMPY, tuple(np.array([v]) for v in e), unit, zero)  # type: ignore[arg-type]
        cols.append([float(w[0]) for w in omega])
    return np.array(cols).T


class QuaternionStepper:
    """Steps a fitted quaternion DMP forward in time (made by the model's ``stepper()``).

    Attributes:
        t: time since the start [s].
        q: the current orientation (4,), (w, x, y, z).
        velocity: the world-frame angular velocity (3,) [rad/s].
        acceleration: the world-frame angular acceleration (3,) [rad/s^2].
        done: the demonstrated duration (scaled) has elapsed.
    """

    def __init__(
        self,
        model: Any,
        goal: ArrayLike | None = None,
        start: ArrayLike | None = None,
        amplitude: float | None = None,
        duration: float | None = None,
    ) -> None:
        self._model = model
        problem: OrientationProblem = model.problem(goal, start, amplitude, duration)
        self._problem = problem
        self._start = from_log_error(problem.goal, problem.e0[None, :])[0]
        self._goal_override: NDArray[np.float64] | None = None if goal is None else problem.goal
        self._amplitude, self._duration = amplitude, duration
        self._u_end = model.duration_ / model._fitted_tau()
        self.t = 0.0
        self._u = 0.0  # phase time t / tau, advanced step by step (tau may change)
        self._e = problem.e0.astype(float).copy()
        self._z = problem.z0.astype(float).copy()
        self._f = self._forcing(0.0)
        self._update_outputs()

    # --- internals ----------------------------------------------------------------------------
    def _forcing(self, u: float) -> NDArray[np.float64]:
        p = self._problem
        return self._model.forcing(np.array([u * p.tau]), p)[0]

    def _update_outputs(self) -> None:
        a, tau = self._model.alpha_z, self._problem.tau
        ed = self._z / tau
        edd = (-(a * a) / 4.0 * self._e - a * self._z + self._f) / tau**2
        omega, omega_dot = angular_motion(
            NUMPY,
            tuple(np.array([v]) for v in self._e),  # type: ignore[arg-type]
            tuple(np.array([v]) for v in ed),  # type: ignore[arg-type]
            tuple(np.array([v]) for v in edd),  # type: ignore[arg-type]
        )
        self.q = from_log_error(self._problem.goal, self._e[None, :])[0]
        self.velocity = np.array([float(w[0]) for w in omega])
        self.acceleration = np.array([float(w[0]) for w in omega_dot])

    @property
    def done(self) -> bool:
        """Whether the (scaled) demonstrated duration has elapsed."""
        return bool(self._u >= self._u_end - 1e-12)

    # --- public ---------------------------------------------------------------------------------
    def step(self, dt: float) -> NDArray[np.float64]:
        """Advance by ``dt`` [s] (> 0); returns the new orientation (4,), unit norm.

        Raises:
            InvalidParameterError: ``dt`` not finite and > 0.
        """
        h = check_positive(dt, "dt")
        tau = self._problem.tau
        u_next = self._u + h / tau
        f_next = self._forcing(u_next)
        e11, e12, e21, e22, g0y, g0v, g1y, g1v = step_maps(self._model.alpha_z, tau, h)
        e, z, f0 = self._e, self._z, self._f
        self._e = e11 * e + e12 * z + g0y * f0 + g1y * f_next
        self._z = e21 * e + e22 * z + g0v * f0 + g1v * f_next
        self._u, self._f, self.t = u_next, f_next, self.t + h
        self._update_outputs()
        return self.q.copy()

    def set_goal(self, goal: ArrayLike) -> None:
        """Switch to a new goal (anchor, if rhythmic) orientation; q and omega do not jump.

        Raises:
            NotARotationError: not a unit quaternion (w, x, y, z).
        """
        g = as_rotation(goal, "goal")
        self._goal_override = g
        omega = self.velocity
        fresh = self._model.problem(g, self._start, self._amplitude, self._duration)
        e = log_error(g, self.q[None, :])[0]
        ed = -np.linalg.solve(_jacobian(e), omega)
        self._problem = fresh._replace(e0=e, z0=fresh.tau * ed)
        self._e, self._z = e, fresh.tau * ed
        self._f = self._forcing(self._u)
        self._update_outputs()

    def set_duration(self, duration: float) -> None:
        """Change the total duration [s]; the phase and the angular velocity continue smoothly.

        Raises:
            InvalidParameterError: ``duration`` not finite and > 0.
        """
        d = check_positive(duration, "duration")
        self._duration = d
        fresh = self._model.problem(self._goal_override, self._start, self._amplitude, d)
        ed = self._z / self._problem.tau
        self._problem = self._problem._replace(tau=fresh.tau)
        self._z = fresh.tau * ed
        self._f = self._forcing(self._u)
        self._update_outputs()
