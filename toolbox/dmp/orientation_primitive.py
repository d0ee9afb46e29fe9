r"""What the discrete and rhythmic quaternion DMPs share: the log-error form and its rollout.

Both models move the log error :math:`e = \mathrm{Log}(g\,\bar q) \in \mathbb{R}^3` [rad] (the
rotation vector from the orientation q to the goal or anchor g, world frame) with the linear
transformation system of the position DMPs and goal 0 (Koutras and Doulgeri 2020):

.. math::
    \tau \dot z = \alpha_z (-\beta_z e - z) + f, \qquad \tau \dot e = z, \qquad
    q = \mathrm{Exp}(-e)\, g,

f a vector forcing term :math:`f = \xi(t)\, M\, \bar w(t)` with :math:`\bar w(t)` the basis-weighted
mean of three weight columns, :math:`\xi` the phase factor and M a 3 x 3 *spatial scaling*
(the pattern's). Each component of e is integrated exactly as a position DMP is
(:mod:`toolbox.dmp.integration`), and q is formed by the exponential map, so ``|q| = 1`` to
rounding at every sample (no renormalisation, no drift). Unlike the quaternion DMP of Ude et
al. 2014, which integrates :math:`\omega` with the goal inside the nonlinear log, the error
dynamics here are exactly the linear ones: the orientation converges to the goal as a position
DMP does, also when the goal changes (:mod:`toolbox.dmp.quaternion_stepper`).
"""

from __future__ import annotations

from typing import Any, NamedTuple, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..demonstration import Demonstration
from ..demonstration.validation import as_time
from . import integration
from ._checks import (
    MIN_SAMPLES,
    require_fitted,
)
from ._parameters import ModelParameters
from .angular import NUMPY, angular_motion
from .basis import BandedBasis, normalized_forcing
from .quaternion import QUATERNION_NAMES, as_quaternions, continuous, exp_map, log_map, multiply
from .regression import RIDGE, fit_weights
from .rollout import Rollout
from .state import check_weights

__all__ = ["QUATERNION_NAMES", "OrientationMotion", "OrientationPrimitive", "OrientationProblem"]


class OrientationProblem(NamedTuple):
    """The numbers a rollout needs (what ``fit`` learned, plus the overrides).

    Attributes:
        tau: time constant [s].
        goal: g (the anchor if rhythmic), unit quaternion (4,).
        e0: initial log error Log(g conj(q0)), (3,) [rad].
        z0: initial ``tau de/dt``, (3,) [rad].
        mix: the spatial scaling M of the forcing term, (3, 3).
    """

    tau: float
    goal: NDArray[np.float64]
    e0: NDArray[np.float64]
    z0: NDArray[np.float64]
    mix: NDArray[np.float64]


class OrientationMotion(NamedTuple):
    """An orientation trajectory with its exact derivatives, on T samples.

    Attributes:
        t: time stamps (T,) [s].
        q: unit quaternions (T, 4), (w, x, y, z).
        omega: world-frame angular velocity (T, 3) [rad/s].
        omega_dot: world-frame angular acceleration (T, 3) [rad/s^2].
        e: log error to the goal (T, 3) [rad]; ed, edd its derivatives.
    """

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    omega: NDArray[np.float64]
    omega_dot: NDArray[np.float64]
    e: NDArray[np.float64]
    ed: NDArray[np.float64]
    edd: NDArray[np.float64]


def log_error(goal: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]:
    """``Log(g conj(q))`` for samples q (T, 4) and one goal (4,): (T, 3) [rad]."""
    conj = q * np.array([1.0, -1.0, -1.0, -1.0])
    return log_map(multiply(goal, conj))


def from_log_error(goal: NDArray[np.float64], e: NDArray[np.float64]) -> NDArray[np.float64]:
    """``Exp(-e) g`` for log errors (T, 3): unit quaternions (T, 4)."""
    return multiply(exp_map(-e), goal)


def tangent_states(
    t: NDArray[np.float64], e: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """First and second time derivatives (T, 3) of a demonstrated log error.

    As :class:`~toolbox.demonstration.Demonstration` computes them (central differences).
    """
    demo = Demonstration(t, e)
    return demo.Yd, demo.Ydd


def motion_of(
    t: NDArray[np.float64],
    goal: NDArray[np.float64],
    e: NDArray[np.float64],
    ed: NDArray[np.float64],
    edd: NDArray[np.float64],
) -> OrientationMotion:
    """The orientation, angular velocity and acceleration of a log-error trajectory."""
    omega, omega_dot = angular_motion(NUMPY, tuple(e.T), tuple(ed.T), tuple(edd.T))
    return OrientationMotion(
        t, from_log_error(goal, e), np.stack(omega, axis=1), np.stack(omega_dot, axis=1), e, ed, edd
    )


class OrientationPrimitive(ModelParameters):
    """Base of :class:`DiscreteQuaternionDMP` and :class:`RhythmicQuaternionDMP` (not public)."""

    def __init__(
        self,
        alpha_z: float = 25.0,
        nfs: int = 50,
        *,
        regression: str = "lwr",
        ridge: float = RIDGE,
        substeps: int | None = None,
    ) -> None:
        super().__init__(alpha_z, nfs, regression=regression, ridge=ridge, substeps=substeps)
        self.goal_: NDArray[np.float64] = np.array([1.0, 0.0, 0.0, 0.0])
        self.start_: NDArray[np.float64] = np.array([1.0, 0.0, 0.0, 0.0])
        self.z0_: NDArray[np.float64] = np.zeros(3)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(alpha_z={self.alpha_z:g}, nfs={self.nfs})"

    # --- hooks the subclasses provide ---------------------------------------------------------
    def basis(self, t_rel: NDArray[np.float64], tau: float, alpha_z: float) -> BandedBasis:
        """Basis values at times ``t_rel`` [s] since the start, for time constant ``tau``."""
        raise NotImplementedError

    def xi(self, t_rel: NDArray[np.float64], tau: float, alpha_z: float) -> NDArray[np.float64]:
        """The forcing term's phase factor (s for discrete, 1 for rhythmic), shape (T,)."""
        raise NotImplementedError

    def problem(
        self,
        goal: ArrayLike | None = None,
        start: ArrayLike | None = None,
        amplitude: float | None = None,
        duration: float | None = None,
    ) -> OrientationProblem:
        """The rollout's numbers for the given overrides (see the model's ``rollout``)."""
        raise NotImplementedError

    # --- fitting ------------------------------------------------------------------------------
    def _prepare(self, t: ArrayLike, q: ArrayLike) -> tuple[NDArray[np.float64], ...]:
        """Checked time base (T,) and continuous unit quaternions (T, 4)."""
        tt = as_time(t, min_samples=MIN_SAMPLES)
        qq = continuous(as_quaternions(q, tt.size))
        self._set_time_base(tt)
        return tt, qq

    def _fit_tangent(self, tt: NDArray[np.float64], e: NDArray[np.float64]) -> None:
        """Weights (nfs, 3) from the demonstrated log error e (T, 3); sets ``z0_``."""
        ed, edd = tangent_states(tt, e)
        problem = self._fitted_problem(e[0], ed[0])
        self.z0_ = problem.z0
        scale = float(problem.mix[0, 0])  # the fitted M is scale * I
        a, tau = self.alpha_z, problem.tau
        target = tau**2 * edd - a * (-(a / 4.0) * e - tau * ed)
        t_rel = tt - tt[0]
        weights = fit_weights(
            self.basis(t_rel, tau, a),
            self.xi(t_rel, tau, a) * scale,
            target,
            regression=self.regression,
            ridge=self.ridge,
        )
        # the loader's bound, so that the state of every fit loads (toolbox.dmp.state)
        self.weights_ = check_weights(weights, self.pattern, a, "orientation DMP fit: 'weights'")

    def _fitted_problem(
        self, e0: NDArray[np.float64], ed0: NDArray[np.float64]
    ) -> OrientationProblem:
        """The demonstration's own problem: M = ``_fitted_scale()`` I, z0 = tau ed0."""
        tau = self._fitted_tau()
        return OrientationProblem(tau, self.goal_, e0, tau * ed0, self._fitted_scale() * np.eye(3))

    def _fitted_scale(self) -> float:
        """The scale of the fitted M [rad] (the subclass's)."""
        raise NotImplementedError

    # --- rollout ------------------------------------------------------------------------------
    def forcing(
        self, t_rel: NDArray[np.float64], problem: OrientationProblem
    ) -> NDArray[np.float64]:
        """The forcing term f (N, 3) at times ``t_rel`` [s] since the start."""
        assert self.weights_ is not None
        a = self.alpha_z
        basis = self.basis(t_rel, problem.tau, a)
        fbar = np.stack([normalized_forcing(basis, self.weights_[:, i]) for i in range(3)], axis=1)
        return (self.xi(t_rel, problem.tau, a)[:, None] * fbar) @ problem.mix.T

    def motion(
        self,
        goal: ArrayLike | None = None,
        start: ArrayLike | None = None,
        amplitude: float | None = None,
        duration: float | None = None,
        *,
        t: ArrayLike | None = None,
    ) -> OrientationMotion:
        """The rollout with its angular velocity and acceleration (arguments of ``rollout``)."""
        require_fitted(self)
        problem = self.problem(goal, start, amplitude, duration)
        t_out = self._times(t, problem.tau / self._fitted_tau())
        m = self.substeps_for(None if t is None else t_out)
        fine = integration.fine_grid(t_out, m)
        f = self.forcing(fine - fine[0], problem)
        uniform = integration.is_uniform(fine)
        run = integration.rollout_numeric if uniform else integration.rollout_loop
        cols = [
            run(
                alpha_z=self.alpha_z,
                tau=problem.tau,
                t_fine=fine,
                forcing=f[:, i],
                x0=(float(problem.e0[i]), float(problem.z0[i])),
                goal=0.0,
                every=m,
            )
            for i in range(3)
        ]
        e, ed, edd = (np.stack([getattr(c, k) for c in cols], axis=1) for k in ("y", "yd", "ydd"))
        return motion_of(t_out, problem.goal, e, ed, edd)

    def rollout(
        self,
        goal: ArrayLike | None = None,
        start: ArrayLike | None = None,
        amplitude: float | None = None,
        duration: float | None = None,
        *,
        t: ArrayLike | None = None,
    ) -> Rollout:
        r"""Integrate the DMP: a :class:`~toolbox.dmp.rollout.Rollout` with ``y`` of shape (T, 4).

        ``yd`` and ``ydd`` are the exact quaternion derivatives
        :math:`\dot q = \frac12 \omega q` and :math:`\ddot q = \frac12 (\dot\omega q +
        \omega \dot q)`; :meth:`motion` gives the angular velocity itself.
        """
        mo = self.motion(goal, start, amplitude, duration, t=t)
        pure = np.zeros((mo.t.size, 4))
        pure[:, 1:] = mo.omega
        qd = 0.5 * multiply(pure, mo.q)
        pure_dot = np.zeros_like(pure)
        pure_dot[:, 1:] = mo.omega_dot
        qdd = 0.5 * (multiply(pure_dot, mo.q) + multiply(pure, qd))
        return Rollout(mo.t, mo.q, qd, qdd, QUATERNION_NAMES)

    def _fitted_tau(self) -> float:
        raise NotImplementedError

    # --- state ---------------------------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        """The fitted state as JSON-safe values (floats, strings, lists); see :meth:`from_state`.

        The fields are declared once, in :mod:`toolbox.dmp.orientation_state`.

        Raises:
            NotFittedError: before ``fit``.
        """
        from .orientation_state import ORIENTATION_FIELDS

        require_fitted(self)
        assert self.t_ is not None and self.weights_ is not None
        out = self._state_header()
        for f in ORIENTATION_FIELDS[self.pattern]:
            value = getattr(self, f"{f.name}_")
            out[f.name] = str(value) if f.choices is not None else float(value)
        out.update(
            goal=self.goal_.tolist(),
            start=self.start_.tolist(),
            z0=self.z0_.tolist(),
            weights=self.weights_.tolist(),
            t=self.t_.tolist(),
        )
        return out

    def set_state(self, state: dict[str, Any]) -> Self:
        """Restore a fitted state made by :meth:`state` (the parameters come from ``__init__``).

        Raises:
            InvalidParameterError: a missing or malformed field.
        """
        from .orientation_state import check_orientation_state

        for key, value in check_orientation_state(
            state, self.pattern, self.nfs, self.alpha_z
        ).items():
            setattr(self, key, value)
        assert self.t_ is not None
        self._derive()
        self._set_time_base(self.t_)
        return self

    def _derive(self) -> None:
        """Recompute the derived numbers (not stored) from the fitted fields."""

    @classmethod
    def from_state(cls, state: dict[str, Any], **params: Any) -> Self:
        """A fitted model rebuilt from stored numbers: ``cls(**params).set_state(state)``.

        Args:
            state: the fields of :meth:`state`.
            params: the constructor's arguments (``alpha_z``, ``nfs``, ...).

        Raises:
            InvalidParameterError: a bad parameter, or a missing or malformed field.
        """
        return cls(**params).set_state(state)

    # --- per-step execution ---------------------------------------------------------------------
    def stepper(
        self,
        goal: ArrayLike | None = None,
        start: ArrayLike | None = None,
        amplitude: float | None = None,
        duration: float | None = None,
    ) -> Any:
        """A :class:`~toolbox.dmp.quaternion_stepper.QuaternionStepper` for online execution.

        Same arguments as ``rollout``; ``stepper.step(dt)`` returns the next orientation (4,).
        """
        from .quaternion_stepper import QuaternionStepper

        require_fitted(self)
        return QuaternionStepper(self, goal, start, amplitude, duration)
