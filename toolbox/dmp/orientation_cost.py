r"""Epsilon for orientation (Eq. 9-12 with angle errors) and its exact derivatives (CasADi).

.. math::
    \varepsilon_q = k_1 \sum_t \angle(q_{demo}, q_{dmp})
    + k_2 \sum_t |\omega_{demo} - \omega_{dmp}| + k_3 \sum_t |\dot\omega_{demo} - \dot\omega_{dmp}|,

the rotation angle between the demonstrated and the reproduced orientation [rad], and the
Euclidean norms of the differences of the world-frame angular velocities [rad/s] and
accelerations [rad/s^2], summed over the samples of t (as Eq. 10-12 sum over samples).
:math:`\omega_{dmp}, \dot\omega_{dmp}` are the rollout's exact ones
(:mod:`toolbox.dmp.angular`); the demonstration's come from its log error about the model's goal
(anchor), differentiated as :class:`~toolbox.demonstration.Demonstration` does.

Two implementations of the same cost: NumPy (:func:`orientation_epsilon`,
:meth:`OrientationFitObjective.__call__`) and CasADi graphs through the same rollout
(:func:`orientation_epsilon_gradient`, :meth:`OrientationFitObjective.value_and_grad`); a test
shows they agree. ``smooth = delta`` replaces the norms by :math:`\sqrt{x^2 + \delta^2} - \delta`.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..demonstration.validation import as_time
from ..exceptions import InvalidParameterError
from . import symbolic
from ._checks import MIN_SAMPLES, check_alpha_z, check_nfs, require_fitted
from .angular import CASADI, angular_motion, exp_quaternion, norm, rotation_angle
from .cost import EpsilonGradient, check_k, check_smooth
from .discrete_quaternion import DiscreteQuaternionDMP
from .integration import default_substeps, fine_grid
from .orientation_primitive import (
    OrientationMotion,
    OrientationPrimitive,
    OrientationProblem,
    log_error,
    motion_of,
    tangent_states,
)
from .quaternion import as_quaternions, continuous
from .rhythmic_quaternion import RhythmicQuaternionDMP

__all__ = [
    "OrientationFitObjective",
    "orientation_demo",
    "orientation_epsilon",
    "orientation_epsilon_gradient",
]


def orientation_demo(t: ArrayLike, q: ArrayLike, goal: NDArray[np.float64]) -> OrientationMotion:
    """A checked demonstrated orientation with its angular velocity and acceleration.

    Args:
        t: time stamps (T,) [s].
        q: unit quaternions (T, 4).
        goal: the reference of the log error (the model's goal or anchor), (4,).

    Raises:
        DemonstrationError / QuaternionError: bad ``t`` or ``q`` (see the models' ``fit``).
    """
    tt = as_time(t, min_samples=MIN_SAMPLES)
    qq = continuous(as_quaternions(q, tt.size))
    e = log_error(goal, qq)
    ed, edd = tangent_states(tt, e)
    return motion_of(tt, goal, e, ed, edd)


def _epsilon_numeric(
    sim: OrientationMotion, demo: OrientationMotion, k: tuple[float, float, float]
) -> float:
    from .quaternion import angle_between

    ang = angle_between(demo.q, sim.q)
    vel = np.linalg.norm(demo.omega - sim.omega, axis=1)
    acc = np.linalg.norm(demo.omega_dot - sim.omega_dot, axis=1)
    return float(k[0] * ang.sum() + k[1] * vel.sum() + k[2] * acc.sum())


def orientation_epsilon(
    dmp: OrientationPrimitive, t: ArrayLike, q: ArrayLike, k: Any = (1.0, 1.0, 1.0)
) -> float:
    """Epsilon for orientation (module docstring): numeric, fast.

    Args:
        dmp: a fitted :class:`DiscreteQuaternionDMP` or :class:`RhythmicQuaternionDMP`.
        t: the grid (T,) [s]; the rollout starts at ``t[0]``.
        q: the demonstrated orientation on that grid, unit quaternions (T, 4).
        k: (k1, k2, k3), the weights of angle, angular velocity and acceleration errors.

    Returns:
        epsilon (radians, rad/s and rad/s^2 summed over the samples).

    Raises:
        NotFittedError: ``dmp`` is not fitted. DemonstrationError / InvalidParameterError: bad
            ``t``, ``q`` or ``k``.
    """
    require_fitted(dmp)
    kk = check_k(k)
    demo = orientation_demo(t, q, dmp.goal_)
    return _epsilon_numeric(dmp.motion(t=demo.t), demo, kk)


def _symbolic_epsilon(
    pattern: str,
    problem: OrientationProblem,
    demo: OrientationMotion,
    *,
    alpha_z: Any,
    weights: list[Any],
    alpha_value: float,
    substeps: int,
    k: tuple[float, float, float],
    smooth: float | None,
) -> Any:
    """The CasADi graph of epsilon for orientation (weights: three (nfs, 1) columns)."""
    fine = fine_grid(demo.t, substeps)
    nfs = weights[0].shape[0]
    basis, xi = symbolic.basis_and_xi(
        pattern, fine - fine[0], problem.tau, alpha_z, nfs, alpha_value=alpha_value
    )
    fbar = [symbolic.forcing_expr(basis, xi, 1.0, w) for w in weights]
    mix = problem.mix
    comps = []
    for i in range(3):
        f_i = mix[i, 0] * fbar[0] + mix[i, 1] * fbar[1] + mix[i, 2] * fbar[2]
        comps.append(
            symbolic.rollout_expr(
                alpha_z=alpha_z,
                tau=problem.tau,
                t_fine=fine,
                forcing=f_i,
                x0=(float(problem.e0[i]), float(problem.z0[i])),
                goal=0.0,
                every=substeps,
            )
        )
    e, ed, edd = ((comps[0][j], comps[1][j], comps[2][j]) for j in range(3))
    omega, omega_dot = angular_motion(CASADI, e, ed, edd)
    qe = exp_quaternion(CASADI, (-e[0], -e[1], -e[2]))
    g = problem.goal
    q_sim = (
        qe[0] * g[0] - qe[1] * g[1] - qe[2] * g[2] - qe[3] * g[3],
        qe[0] * g[1] + qe[1] * g[0] + qe[2] * g[3] - qe[3] * g[2],
        qe[0] * g[2] - qe[1] * g[3] + qe[2] * g[0] + qe[3] * g[1],
        qe[0] * g[3] + qe[1] * g[2] - qe[2] * g[1] + qe[3] * g[0],
    )
    q_demo = tuple(ca.DM(col) for col in demo.q.T)
    ang = rotation_angle(CASADI, q_demo, q_sim)
    if smooth is not None:
        ang = ca.sqrt(ang**2 + smooth**2) - smooth
    dv = tuple(ca.DM(demo.omega[:, i]) - omega[i] for i in range(3))
    da = tuple(ca.DM(demo.omega_dot[:, i]) - omega_dot[i] for i in range(3))
    return (
        k[0] * ca.sum1(ang)
        + k[1] * ca.sum1(norm(CASADI, dv, smooth))
        + k[2] * ca.sum1(norm(CASADI, da, smooth))
    )


def orientation_epsilon_gradient(
    dmp: OrientationPrimitive,
    t: ArrayLike,
    q: ArrayLike,
    k: Any = (1.0, 1.0, 1.0),
    smooth: float | None = None,
) -> EpsilonGradient:
    """Epsilon for orientation and its exact derivatives (CasADi AD), weights held fixed.

    Args:
        dmp: a fitted quaternion DMP.
        t: the grid (T,) [s].
        q: the demonstrated orientation (T, 4).
        k: (k1, k2, k3) of Eq. 9.
        smooth: None for the exact norms, or delta > 0.

    Returns:
        :class:`~toolbox.dmp.EpsilonGradient`; ``d_weights`` has shape (nfs, 3).
    """
    require_fitted(dmp)
    demo = orientation_demo(t, q, dmp.goal_)
    assert dmp.weights_ is not None
    a, w = ca.MX.sym("alpha_z"), ca.MX.sym("weights", dmp.nfs, 3)
    m = dmp.substeps or default_substeps(demo.t)
    eps = _symbolic_epsilon(
        dmp.pattern,
        dmp.problem(),
        demo,
        alpha_z=a,
        weights=[w[:, i] for i in range(3)],
        alpha_value=dmp.alpha_z,
        substeps=m,
        k=check_k(k),
        smooth=check_smooth(smooth),
    )
    wv = ca.vec(w)
    fn = ca.Function("orientation_epsilon", [a, wv], [eps, ca.gradient(eps, ca.vertcat(a, wv))])
    value, grad = fn(dmp.alpha_z, dmp.weights_.reshape(-1, order="F"))
    g = np.asarray(grad).ravel()
    return EpsilonGradient(float(value), float(g[0]), g[1:].reshape((dmp.nfs, 3), order="F"))


class OrientationFitObjective:
    """Epsilon for orientation of the quaternion DMP fitted at (alpha_z, nfs), for the BO search.

    What does not depend on (alpha_z, nfs) is fixed once here: the checked demonstration, its
    goal (discrete) or period, anchor and amplitude (rhythmic), and its angular velocity and
    acceleration.

    Args:
        pattern: ``"discrete"`` or ``"rhythmic"``.
        t: time stamps (T,) [s]. q: the demonstrated orientation, unit quaternions (T, 4).
        k: (k1, k2, k3) of Eq. 9.
        period: the period [s] for ``"rhythmic"``; None estimates it once, here.
        regression: ``"lwr"`` or ``"ridge"``.
    """

    def __init__(
        self,
        pattern: str,
        t: ArrayLike,
        q: ArrayLike,
        *,
        k: Any = (1.0, 1.0, 1.0),
        period: float | None = None,
        regression: str = "lwr",
    ) -> None:
        if pattern not in ("discrete", "rhythmic"):
            raise InvalidParameterError(
                f"pattern must be one of ['discrete', 'rhythmic'], got {pattern!r}"
            )
        self.pattern, self.k, self.regression = pattern, check_k(k), regression
        self.t = as_time(t, min_samples=MIN_SAMPLES)
        self.q = continuous(as_quaternions(q, self.t.size))
        template = self._model(25.0, 2, period=period)
        self.template = template
        self.period = getattr(template, "period_", None)
        self.demo = orientation_demo(self.t, self.q, template.goal_)
        self._graphs: dict[tuple[int, float | None, int], ca.Function] = {}

    def _model(self, alpha_z: float, nfs: int, *, period: float | None = None) -> Any:
        if self.pattern == "discrete":
            return DiscreteQuaternionDMP(alpha_z, nfs, regression=self.regression).fit(
                self.t, self.q
            )
        tmpl = getattr(self, "template", None)
        return RhythmicQuaternionDMP(
            alpha_z,
            nfs,
            period=period if tmpl is None else tmpl.period_,
            anchor=None if tmpl is None else tmpl.anchor_,
            amplitude=None if tmpl is None else tmpl.amplitude_,
            regression=self.regression,
        ).fit(self.t, self.q)

    def fitted(self, alpha_z: float, nfs: int) -> Any:
        """The quaternion DMP fitted at (alpha_z, nfs) (same period, anchor, amplitude)."""
        return self._model(check_alpha_z(alpha_z), check_nfs(nfs))

    def __call__(self, alpha_z: float, nfs: int) -> float:
        """Epsilon of the DMP refit at (alpha_z, nfs): numeric, fast."""
        dmp = self.fitted(alpha_z, nfs)
        return _epsilon_numeric(dmp.motion(t=self.t), self.demo, self.k)

    def value_and_grad(
        self, alpha_z: float, nfs: int, *, smooth: float | None = None
    ) -> tuple[float, float]:
        """Epsilon and its total derivative d epsilon / d alpha_z, weights refit in the graph."""
        a_val, n = check_alpha_z(alpha_z), check_nfs(nfs)
        sm = check_smooth(smooth)
        tmpl = self.template
        tmpl.nfs = n
        width = 0
        if self.pattern == "discrete":
            from .basis import discrete_layout

            tau = tmpl.problem().tau
            width = discrete_layout((self.t - self.t[0]) / tau, n, a_val)[0].shape[1]
        key = (n, sm, width)
        if key not in self._graphs:
            self._graphs[key] = self._graph(a_val, n, sm)
        value, grad = self._graphs[key](a_val)
        return float(value), float(grad)

    def _graph(self, a_val: float, n: int, smooth: float | None) -> ca.Function:
        tmpl = self.template
        problem = tmpl.problem()
        scale = float(problem.mix[0, 0])
        demo = self.demo
        a = ca.MX.sym("alpha_z")
        rel = self.t - self.t[0]
        psi, xi = symbolic.basis_and_xi(self.pattern, rel, problem.tau, a, n, alpha_value=a_val)
        tau = problem.tau
        weights = []
        for i in range(3):
            target = (
                tau**2 * ca.DM(demo.edd[:, i])
                + a * tau * ca.DM(demo.ed[:, i])
                + a**2 / 4.0 * ca.DM(demo.e[:, i])
            )
            weights.append(
                symbolic.weights_expr(
                    psi, xi * scale, target, regression=self.regression, ridge=tmpl.ridge
                )
            )
        problem = problem._replace(z0=tau * demo.ed[0], e0=demo.e[0])
        eps = _symbolic_epsilon(
            self.pattern,
            problem,
            demo,
            alpha_z=a,
            weights=weights,
            alpha_value=a_val,
            substeps=tmpl.substeps_,
            k=self.k,
            smooth=smooth,
        )
        return ca.Function("orientation_fit_objective", [a], [eps, ca.gradient(eps, a)])
