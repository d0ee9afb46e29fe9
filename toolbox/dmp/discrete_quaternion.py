r"""The discrete quaternion DMP: a point-to-point turn of the tool (Ude et al. 2014).

The transformation system of :mod:`toolbox.dmp.orientation_primitive` with the discrete phase
and basis of :class:`~toolbox.dmp.DiscreteDMP` (Eq. 3-5), in the log-error form of Koutras and
Doulgeri 2020.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from ._checks import check_factor, check_goal_tolerance, check_positive
from .discrete import GOAL_TOLERANCE
from .forcing_shape import DiscreteForcing
from .orientation_primitive import OrientationPrimitive, OrientationProblem, log_error
from .quaternion import as_rotation
from .regression import RIDGE
from .rollout import Rollout

__all__ = ["DiscreteQuaternionDMP", "spatial_scaling"]


def spatial_scaling(d_from: NDArray[np.float64], d_to: NDArray[np.float64]) -> NDArray[np.float64]:
    """The rotation-and-scale M (3, 3) with ``M d_from = d_to`` (rotation vectors [rad]).

    ``|d_to| / |d_from|`` times the smallest rotation taking the direction of ``d_from`` to that
    of ``d_to`` (:meth:`scipy.spatial.transform.Rotation.align_vectors`); zero if ``d_to`` is.
    """
    n_from, n_to = float(np.linalg.norm(d_from)), float(np.linalg.norm(d_to))
    if n_to == 0.0:
        return np.zeros((3, 3))
    u, v = d_from / n_from, d_to / n_to
    if float(u @ v) > 1.0 - 1e-15:
        rot = np.eye(3)
    else:
        rot = Rotation.align_vectors(v[None, :], u[None, :])[0].as_matrix()
    return (n_to / n_from) * rot


class DiscreteQuaternionDMP(DiscreteForcing, OrientationPrimitive):
    r"""Discrete orientation DMP: the tool turns from its start q0 to the goal g.

    .. math::
        \tau \dot z = \alpha_z (-\beta_z e - z) + s\, M \bar w(s), \quad \tau \dot e = z, \quad
        \tau \dot s = -\alpha_s s, \quad q = \mathrm{Exp}(-e)\, g,

    with :math:`e = \mathrm{Log}(g \bar q)` [rad], :math:`\bar w(s) = \sum_i \psi_i(s) w_i /
    \sum_i \psi_i(s)` (three weight columns) and :math:`\tau` the duration [s].

    **The spatial scaling M** (Koutras and Doulgeri 2020). Eq. 3 scales each dimension by
    :math:`g - y_0`; applied to the three components of e that makes a component that barely moves
    blow up, and the result depends on the frame. Here, with :math:`d = -e(0)` the rotation from
    start to goal, ``fit`` keeps the rule of :class:`~toolbox.dmp.DiscreteDMP` (``scaling_``):

    - ``"goal"`` if :math:`|d| \ge` ``goal_tolerance`` times the demonstrated angular range:
      :math:`M = |d'|\, R(d \to d')`, the rotation taking d's direction to that of the new
      :math:`d'` scaled by the ratio of the angles; a new goal or start rotates and scales the
      whole turn, and the rollout is exactly the image of the fitted one (frame independent).
    - ``"range"`` otherwise (a turn that returns to its start): :math:`M = \mathrm{range}\; I`.

    ``rollout(amplitude=a)`` multiplies M by ``a``. The turn from q(t) to g must stay below
    180 degrees (the log map's range).

    Args:
        alpha_z: spring gain, finite and > 0 (beta_z = alpha_z / 4, alpha_s = alpha_z / 3).
        nfs: number of basis functions, an integer >= 2.
        regression: ``"lwr"`` or ``"ridge"`` (:mod:`toolbox.dmp.regression`).
        ridge: relative regularisation of ``"ridge"``.
        substeps: integration substeps per sample interval (None: steps of at most 2 ms).
        goal_tolerance: threshold of the ``"range"`` rule, in [0, 1).

    Attributes:
        weights_: learned weights, shape (nfs, 3).
        start_: q0 of the demonstration, (4,).
        goal_: its goal g, (4,).
        duration_: its duration [s].
        range_: the largest peak-to-peak of a component of e [rad].
        scaling_: ``"goal"`` or ``"range"``.
        scale_: :math:`|d|` or the range [rad].
        z0_: the initial ``tau de/dt`` (3,) [rad].
    """

    def __init__(
        self,
        alpha_z: float = 25.0,
        nfs: int = 50,
        *,
        regression: str = "lwr",
        ridge: float = RIDGE,
        substeps: int | None = None,
        goal_tolerance: float = GOAL_TOLERANCE,
    ) -> None:
        super().__init__(alpha_z, nfs, regression=regression, ridge=ridge, substeps=substeps)
        self.goal_tolerance = check_goal_tolerance(goal_tolerance)

    def fit(self, t: ArrayLike, q: ArrayLike) -> DiscreteQuaternionDMP:
        """Learn the weights from a demonstrated orientation.

        Args:
            t: time stamps, shape (T,), strictly increasing [s], T >= 5.
            q: unit quaternions (w, x, y, z), shape (T, 4); sign flips between samples are fixed.

        Returns:
            self, with ``weights_`` and the attributes above set.

        Raises:
            DemonstrationError: (subclasses) a bad time base; QuaternionError: quaternions of the
                wrong shape, NaN, far from unit norm; OrientationFlipError: a tracking flip;
                ConstantSignalError: the orientation does not move.

        Warns:
            QuaternionNormWarning: quaternions a little off unit norm were normalised.
        """
        tt, qq = self._prepare(t, q)
        self.start_, self.goal_ = qq[0].copy(), qq[-1].copy()
        self.duration_ = float(tt[-1] - tt[0])
        e = log_error(self.goal_, qq)
        self.range_ = float(np.max(np.ptp(e, axis=0)))
        if self.range_ <= 1e-12:
            from ..exceptions import ConstantSignalError

            raise ConstantSignalError(
                "the orientation is constant; an orientation DMP needs a turning tool"
            )
        turn = float(np.linalg.norm(e[0]))
        moves = turn >= self.goal_tolerance * self.range_ and turn > 0.0
        self.scaling_ = "goal" if moves else "range"
        self._derive()
        self._fit_tangent(tt, e)
        return self

    def _derive(self) -> None:
        """The scale: the angle from start to goal (``"goal"``) or the range [rad]."""
        turn = float(np.linalg.norm(log_error(self.goal_, self.start_[None, :])[0]))
        self.scale_ = turn if self.scaling_ == "goal" and turn > 0.0 else self.range_

    def _fitted_scale(self) -> float:
        return self.scale_

    def _fitted_tau(self) -> float:
        return self.duration_

    def problem(
        self,
        goal: ArrayLike | None = None,
        start: ArrayLike | None = None,
        amplitude: float | None = None,
        duration: float | None = None,
    ) -> OrientationProblem:
        """The rollout's numbers for the given overrides (see :meth:`rollout`).

        Raises:
            NotARotationError: a goal or start that is not a unit quaternion.
            InvalidParameterError: a non-finite amplitude or a non-positive duration.
        """
        g = self.goal_ if goal is None else as_rotation(goal, "goal")
        q0 = self.start_ if start is None else as_rotation(start, "start")
        a = 1.0 if amplitude is None else check_factor(amplitude, "amplitude")
        tau = self.duration_ if duration is None else check_positive(duration, "duration")
        e0 = log_error(g, q0[None, :])[0]
        if self.scaling_ == "goal":
            d_fit = -log_error(self.goal_, self.start_[None, :])[0]
            mix = a * self.scale_ * spatial_scaling(d_fit, -e0)
        else:
            mix = a * self.range_ * np.eye(3)
        z0 = mix @ self.z0_ / self.scale_
        return OrientationProblem(tau, g, e0, z0, mix)

    def rollout(
        self,
        goal: ArrayLike | None = None,
        start: ArrayLike | None = None,
        amplitude: float | None = None,
        duration: float | None = None,
        *,
        t: ArrayLike | None = None,
    ) -> Rollout:
        """Integrate the DMP, by default on the demonstration's time base.

        Args:
            goal: new goal orientation (w, x, y, z) (default: the demonstrated one).
            start: new start orientation (default: the demonstrated one).
            amplitude: factor on the spatial scaling M (default 1).
            duration: new duration [s] (temporal scaling).
            t: explicit time stamps, shape (T,) [s]; the movement starts at ``t[0]``.

        Returns:
            A :class:`~toolbox.dmp.rollout.Rollout`: ``t`` (T,) [s], ``y`` (T, 4) the unit
            quaternions (w, x, y, z) (norm 1 to rounding), ``yd`` and ``ydd`` their exact
            derivatives; ``names`` are qw, qx, qy, qz.

        Raises:
            NotFittedError: before :meth:`fit`. NotARotationError: a bad goal or start.
            InvalidParameterError: a bad amplitude or duration.
        """
        return super().rollout(goal, start, amplitude, duration, t=t)
