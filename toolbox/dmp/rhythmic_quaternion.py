r"""The rhythmic quaternion DMP: a periodic turn of the tool (Abu-Dakka et al. 2021).

The periodic orientation DMP: the transformation system of
:mod:`toolbox.dmp.orientation_primitive` pulled to an *anchor* orientation, driven by the
rhythmic phase and basis of :class:`~toolbox.dmp.RhythmicDMP` (Eq. 6-8), in the log-error form
of Koutras and Doulgeri 2020.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import ConstantSignalError
from ._checks import check_factor, check_positive
from .canonical import tau_of_period
from .forcing_shape import RhythmicForcing
from .orientation_primitive import OrientationPrimitive, OrientationProblem, log_error
from .quaternion import as_rotation, mean_rotation
from .regression import RIDGE
from .rhythmic import anchor_and_amplitude
from .rollout import Rollout

__all__ = ["RhythmicQuaternionDMP", "principal_angle"]


def principal_angle(e: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The rotation vectors (T, 3) [rad] projected on their principal direction.

    Returns:
        ``(angle, axis)``: the projection (T,) [rad] after removing the mean, and the unit
        direction (3,) of largest variance (sign: the first sample's projection is <= 0).
    """
    centred = e - e.mean(axis=0)
    axis = np.linalg.svd(centred, full_matrices=False)[2][0]
    angle = centred @ axis
    if angle[0] > 0:
        axis, angle = -axis, -angle
    return angle, axis


class RhythmicQuaternionDMP(RhythmicForcing, OrientationPrimitive):
    r"""Rhythmic orientation DMP: the tool turns back and forth about an anchor orientation g.

    .. math::
        \tau \dot z = \alpha_z (-\beta_z e - z) + r\, \bar w(\theta), \quad \tau \dot e = z,
        \quad \tau \dot\theta = 1, \quad q = \mathrm{Exp}(-e)\, g,

    with :math:`e = \mathrm{Log}(g \bar q)` [rad], von Mises basis functions of the phase angle,
    :math:`\tau = P / 2\pi` for the period P [s] and r the angular amplitude [rad].

    ``fit`` estimates the period from the orientation as a whole: the log map relative to the
    mean rotation, projected on its principal direction (:func:`principal_angle`), goes to
    :func:`toolbox.dmp.period.estimate_period`, which also gives the amplitude r. The anchor is
    the mean rotation over the last whole periods. A new ``goal`` is a new anchor (the
    oscillation about it is kept); ``amplitude`` scales r, and the start's log error with it.

    Args:
        alpha_z: spring gain, finite and > 0 (beta_z = alpha_z / 4).
        nfs: number of basis functions, an integer >= 2.
        period: the period [s], or None to estimate it in :meth:`fit`.
        anchor: a known anchor orientation (w, x, y, z), or None to estimate it.
        amplitude: a known amplitude r > 0 [rad], or None to estimate it.
        regression: ``"lwr"`` or ``"ridge"``.
        ridge: relative regularisation of ``"ridge"``.
        substeps: integration substeps per sample interval (None: steps of at most 2 ms).

    Attributes:
        weights_: learned weights, shape (nfs, 3).
        period_: the period [s].
        anchor_: the anchor g (4,) (also ``goal_``).
        amplitude_: the angular amplitude r [rad].
        start_: q0 (4,).
        duration_: the duration [s].
        tau_: P / 2 pi [s].
        axis_: the principal direction of the oscillation (3,).
    """

    def __init__(
        self,
        alpha_z: float = 25.0,
        nfs: int = 50,
        *,
        period: float | None = None,
        anchor: ArrayLike | None = None,
        amplitude: float | None = None,
        regression: str = "lwr",
        ridge: float = RIDGE,
        substeps: int | None = None,
    ) -> None:
        super().__init__(alpha_z, nfs, regression=regression, ridge=ridge, substeps=substeps)
        self.period = None if period is None else check_positive(period, "period")
        self.anchor = None if anchor is None else as_rotation(anchor, "anchor")
        self.amplitude = None if amplitude is None else check_positive(amplitude, "amplitude")

    @property
    def anchor_(self) -> NDArray[np.float64]:
        """The anchor orientation g (4,) (the same array as ``goal_``)."""
        return self.goal_

    def fit(self, t: ArrayLike, q: ArrayLike) -> RhythmicQuaternionDMP:
        """Learn period, anchor, amplitude and weights from a demonstrated orientation.

        Args:
            t: time stamps, shape (T,), strictly increasing [s], T >= 5.
            q: unit quaternions (w, x, y, z), shape (T, 4); sign flips between samples are fixed.

        Returns:
            self.

        Raises:
            QuaternionError / OrientationFlipError / DemonstrationError: bad samples (see
                :meth:`DiscreteQuaternionDMP.fit`); NoPeriodError: no detectable period when
                ``period`` is None; ConstantSignalError: no oscillation.
        """
        tt, qq = self._prepare(t, q)
        centre = mean_rotation(qq)
        angle, self.axis_ = principal_angle(log_error(centre, qq))
        if np.ptp(angle) <= 1e-12:
            raise ConstantSignalError("the orientation is constant; it does not oscillate")
        if self.period is None:
            from .period import estimate_period

            est = estimate_period(tt, angle)
            self.period_, amplitude = est.period, est.amplitude
        else:
            self.period_ = self.period
            amplitude = anchor_and_amplitude(tt, angle, self.period)[1]
        self.amplitude_ = amplitude if self.amplitude is None else self.amplitude
        if not self.amplitude_ > 0:
            raise ConstantSignalError("the orientation does not oscillate (amplitude 0)")
        if self.anchor is not None:
            self.goal_ = self.anchor.copy()
        else:
            whole = np.floor((tt[-1] - tt[0]) / self.period_)
            keep = tt >= tt[-1] - whole * self.period_ if whole >= 1 else np.ones(tt.size, bool)
            self.goal_ = mean_rotation(qq[keep])
        self.start_ = qq[0].copy()
        self.duration_ = float(tt[-1] - tt[0])
        self._derive()
        self._fit_tangent(tt, log_error(self.goal_, qq))
        return self

    def _derive(self) -> None:
        """The time constant tau = P / 2 pi [s]."""
        self.tau_ = tau_of_period(self.period_)

    def _fitted_scale(self) -> float:
        return self.amplitude_

    def _fitted_tau(self) -> float:
        return self.tau_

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
        a = 1.0 if amplitude is None else check_factor(amplitude, "amplitude")
        stretch = 1.0 if duration is None else check_positive(duration, "duration") / self.duration_
        if start is None:
            e0 = a * log_error(self.goal_, self.start_[None, :])[0]
        else:
            e0 = log_error(g, as_rotation(start, "start")[None, :])[0]
        mix = a * self.amplitude_ * np.eye(3)
        return OrientationProblem(self.tau_ * stretch, g, e0, a * self.z0_, mix)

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
            goal: new anchor orientation (w, x, y, z) (default: the demonstrated one).
            start: new start orientation (default: the demonstrated start's log error about the
                anchor, scaled by ``amplitude``).
            amplitude: factor on the amplitude r (default 1); the period is kept.
            duration: new duration [s] (the period stretches with it).
            t: explicit time stamps, shape (T,) [s]; the movement starts at ``t[0]``.

        Returns:
            A :class:`~toolbox.dmp.rollout.Rollout`: ``t`` (T,) [s], ``y`` (T, 4) the unit
            quaternions (w, x, y, z) (norm 1 to rounding), ``yd`` and ``ydd`` their exact
            derivatives; ``names`` are qw, qx, qy, qz.
        """
        return super().rollout(goal, start, amplitude, duration, t=t)
