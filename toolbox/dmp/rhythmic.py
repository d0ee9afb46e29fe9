r"""The rhythmic (periodic) DMP, Eq. 1-2 and 6-8."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import ConstantSignalError
from ._checks import check_factor, check_positive
from .canonical import tau_of_period
from .forcing_shape import RhythmicForcing
from .primitive import Primitive, Problem
from .regression import RIDGE
from .rollout import Rollout

__all__ = ["RhythmicDMP", "anchor_and_amplitude", "least_squares_slope"]


def least_squares_slope(t: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    """The slope of the least-squares line through ``(t, y)``, shapes (T,) [units of y per s].

    In closed form, ``sum((t - mean t) (y - mean y)) / sum((t - mean t)^2)`` (what
    ``np.polyfit(t, y, 1)[0]`` returns, without its scaled least-squares solve).
    """
    dt = t - t.mean()
    return float(dt @ (y - y.mean()) / (dt @ dt))


def anchor_and_amplitude(
    t: NDArray[np.float64], y: NDArray[np.float64], period: float
) -> tuple[float, float]:
    """Anchor (mean) and amplitude (half peak-to-peak) over the last whole periods of a signal.

    Used when the period is given; otherwise :func:`toolbox.dmp.period.estimate_period` provides
    both. The window is the largest whole number of periods at the end of the signal (all of it
    if it is shorter than one period).
    """
    n_periods = np.floor((t[-1] - t[0]) / period)
    keep = t >= t[-1] - n_periods * period if n_periods >= 1 else np.ones(t.size, bool)
    window = y[keep]
    return float(window.mean()), float(np.ptp(window) / 2.0)


class RhythmicDMP(RhythmicForcing, Primitive):
    r"""Rhythmic DMP: a spring to the anchor g, driven periodically by the phase angle.

    .. math::
        \tau \dot v = \alpha_z (\beta_z (g - y) - v) + f(\theta), \quad \tau \dot y = v, \quad
        \tau \dot\theta = 1,

        f(\theta) = \frac{\sum_i \phi_i(\theta) w_i}{\sum_i \phi_i(\theta)}\, r,

    with :math:`\tau = P / 2\pi` for the period P [s], von Mises basis functions
    (:mod:`toolbox.dmp.basis`) and r the amplitude. The period is estimated from the demonstration
    by :func:`toolbox.dmp.period.estimate_period` unless ``period`` is given; so are the anchor
    and the amplitude (with a given period: :func:`anchor_and_amplitude`).

    Args:
        alpha_z: spring gain, finite and > 0 (beta_z = alpha_z / 4).
        nfs: number of basis functions, an integer >= 2.
        period: the period [s], or None to estimate it in :meth:`fit`.
        anchor: a known anchor g, or None to estimate it in :meth:`fit`.
        amplitude: a known amplitude r > 0, or None to estimate it in :meth:`fit`.
        regression: ``"lwr"`` (the paper's) or ``"ridge"`` (:mod:`toolbox.dmp.regression`).
        ridge: relative regularisation of ``"ridge"``.
        substeps: integration substeps per sample interval (None: steps of at most 2 ms).

    Attributes:
        weights_: learned weights, shape (nfs,).
        period_: the demonstration's period [s].
        anchor_: its anchor g.
        amplitude_: its amplitude r.
        start_: its start y0.
        duration_: its duration [s].
        drift_: the slope of the least-squares line through the demonstration [m/s]: how fast
            its anchor wanders (evidence; the model itself keeps a fixed anchor).
    """

    def __init__(
        self,
        alpha_z: float = 25.0,
        nfs: int = 50,
        *,
        period: float | None = None,
        anchor: float | None = None,
        amplitude: float | None = None,
        regression: str = "lwr",
        ridge: float = RIDGE,
        substeps: int | None = None,
    ) -> None:
        super().__init__(alpha_z, nfs, regression=regression, ridge=ridge, substeps=substeps)
        self.period = None if period is None else check_positive(period, "period")
        self.anchor = None if anchor is None else check_factor(anchor, "anchor")
        self.amplitude = None if amplitude is None else check_positive(amplitude, "amplitude")

    def fit(self, t: ArrayLike, y: ArrayLike, *, name: str | None = None) -> RhythmicDMP:
        """Learn period, anchor, amplitude and weights from one demonstrated dimension.

        Args:
            t: time stamps, shape (T,), strictly increasing [s], T >= 5.
            y: positions, shape (T,) or (T, 1); not constant.
            name: the dimension's name, used by :meth:`rollout` (default ``"y"``).

        Returns:
            self.

        Raises:
            DemonstrationError: (subclasses) bad data, a constant signal, or no detectable period
                (``NoPeriodError``) when ``period`` is None.
        """
        tt, yy, yd, ydd = self._prepare(t, y, name)
        if self.period is None:
            from .period import estimate_period

            est = estimate_period(tt, yy)
            self.period_, self.anchor_, self.amplitude_ = est.period, est.anchor, est.amplitude
        else:
            self.period_ = self.period
            self.anchor_, self.amplitude_ = anchor_and_amplitude(tt, yy, self.period)
        if self.anchor is not None:
            self.anchor_ = self.anchor
        if self.amplitude is not None:
            self.amplitude_ = self.amplitude
        if not self.amplitude_ > 0:
            raise ConstantSignalError("the signal does not oscillate (amplitude 0)")
        self.start_ = float(yy[0])
        self.duration_ = float(tt[-1] - tt[0])
        self.drift_ = least_squares_slope(tt, yy)  # the anchor's drift [m/s]
        self._derive()
        self.v0_ = self.tau_ * float(yd[0])
        problem = self._problem(None, None, 1.0, None)
        self.weights_ = self._fit_weights(tt, yy, yd, ydd, problem)
        return self

    def _derive(self) -> None:
        """Set tau = P / 2 pi from the period P [s]."""
        self.tau_ = tau_of_period(self.period_)

    def _problem(
        self, goal: float | None, start: float | None, amplitude: float, duration: float | None
    ) -> Problem:
        g, a = self.anchor_ if goal is None else goal, amplitude
        y0 = g + a * (self.start_ - self.anchor_) if start is None else start
        stretch = 1.0 if duration is None else duration / self.duration_
        return Problem(self.tau_ * stretch, g, (y0 - g, a * self.v0_), a * self.amplitude_)

    def rollout(
        self,
        goal: float | None = None,
        start: float | None = None,
        amplitude: float | None = None,
        duration: float | None = None,
        *,
        t: ArrayLike | None = None,
    ) -> Rollout:
        """Integrate the DMP, by default on the demonstration's time base.

        Args:
            goal: new anchor g (default: the demonstrated one).
            start: new start y0 (default: the demonstrated start, scaled by ``amplitude`` about
                the anchor, so that the whole rollout is ``g + amplitude * (y - anchor_)``).
            amplitude: factor on the amplitude r (default 1); the period is kept.
            duration: new duration [s] (temporal scaling: the period stretches with it).
            t: explicit time stamps, shape (T,) [s]; the movement starts at ``t[0]``.

        Returns:
            A :class:`~toolbox.dmp.rollout.Rollout`: ``t`` (T,) [s], ``y`` (T,) in the
            demonstration's units, and the integrator's exact velocity ``yd`` and acceleration
            ``ydd``; :meth:`~toolbox.dmp.rollout.Rollout.to_demonstration` makes it a recording.
        """
        return self._simulate(t, self.problem(goal, start, amplitude, duration), self.tau_)
