r"""The discrete (point-to-point) DMP, Eq. 1-5."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._checks import check_goal_tolerance
from .forcing_shape import DiscreteForcing
from .primitive import Primitive, Problem
from .regression import RIDGE
from .rollout import Rollout

__all__ = ["GOAL_TOLERANCE", "DiscreteDMP"]

#: Below this fraction of the demonstrated range, ``|g - y0|`` is no displacement (range scaling).
GOAL_TOLERANCE = 0.1


class DiscreteDMP(DiscreteForcing, Primitive):
    r"""Discrete DMP: a critically damped spring to the goal g, shaped by a forcing term.

    .. math::
        \tau \dot v = \alpha_z (\beta_z (g - y) - v) + f(s), \quad \tau \dot y = v, \quad
        \tau \dot s = -\alpha_s s,

        f(s) = \frac{\sum_i \psi_i(s) w_i}{\sum_i \psi_i(s)}\, s\, S,

    with :math:`\tau` the movement's duration [s], basis functions as in :mod:`toolbox.dmp.basis`.

    **The scale S (start == goal).** Eq. 3 uses :math:`S = g - y_0`. A wipe that ends where it
    started makes that (almost) zero and the weights explode as 1 / (g - y0): pydmps 0.2, on a
    wipe with g - y0 = 1e-9 or 1e-12, learns weights of 7e10 or 7e13. So ``fit`` picks the rule
    once from the demonstration and keeps it (``scaling_``):

    - ``"goal"`` if :math:`|g - y_0| \ge` ``goal_tolerance`` times the demonstrated range
      (peak-to-peak): :math:`S = g - y_0`, and a new goal or start rescales the shape (Eq. 3);
    - ``"range"`` otherwise: :math:`S = \mathrm{range}`, fixed; a new goal or start moves the
      end points without rescaling the shape.

    In both cases ``rollout(amplitude=a)`` multiplies S by ``a``.

    Args:
        alpha_z: spring gain, finite and > 0 (beta_z = alpha_z / 4, alpha_s = alpha_z / 3).
        nfs: number of basis functions, an integer >= 2.
        regression: ``"lwr"`` (the paper's) or ``"ridge"`` (:mod:`toolbox.dmp.regression`).
        ridge: relative regularisation of ``"ridge"``.
        substeps: integration substeps per sample interval (None: steps of at most 2 ms).
        goal_tolerance: threshold of the ``"range"`` rule above, in [0, 1).

    Attributes:
        weights_: learned weights, shape (nfs,).
        start_: y0 of the demonstration.
        goal_: g of the demonstration.
        duration_: its duration [s].
        scaling_: ``"goal"`` or ``"range"``.
        scale_: S as fitted.
        range_: the demonstration's peak-to-peak.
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

    def fit(self, t: ArrayLike, y: ArrayLike, *, name: str | None = None) -> DiscreteDMP:
        """Learn the weights from one demonstrated dimension.

        Args:
            t: time stamps, shape (T,), strictly increasing [s], T >= 5.
            y: positions, shape (T,) or (T, 1); not constant.
            name: the dimension's name, used by :meth:`rollout` (default ``"y"``).

        Returns:
            self, with ``weights_`` and the attributes above set.

        Raises:
            DemonstrationError: (subclasses) bad time base or values, or a constant signal.
        """
        tt, yy, yd, ydd = self._prepare(t, y, name)
        self.start_, self.goal_ = float(yy[0]), float(yy[-1])
        self.duration_ = float(tt[-1] - tt[0])
        self.range_ = float(np.ptp(yy))
        moves = abs(self.goal_ - self.start_) >= self.goal_tolerance * self.range_
        self.scaling_ = "goal" if moves and self.goal_ != self.start_ else "range"
        self._derive()
        self.v0_ = self.duration_ * float(yd[0])
        problem = self._problem(None, None, 1.0, None)
        self.weights_ = self._fit_weights(tt, yy, yd, ydd, problem)
        return self

    def _derive(self) -> None:
        """The scale S from the scale rule: ``g - y0`` (``"goal"``) or the range (``"range"``)."""
        self.scale_ = self.goal_ - self.start_ if self.scaling_ == "goal" else self.range_
        if self.scale_ == 0.0:
            from ..exceptions import InvalidParameterError

            raise InvalidParameterError(
                f"DMP state: the scale is 0 (scaling {self.scaling_!r} with start {self.start_:g}, "
                f"goal {self.goal_:g}, range {self.range_:g}); a nonzero g - y0 or range is needed"
            )

    def _problem(
        self, goal: float | None, start: float | None, amplitude: float, duration: float | None
    ) -> Problem:
        g = self.goal_ if goal is None else goal
        y0 = self.start_ if start is None else start
        tau = self.duration_ if duration is None else duration
        scale = amplitude * ((g - y0) if self.scaling_ == "goal" else self.range_)
        factor = scale / self.scale_  # nonzero: a moving goal or a positive range
        return Problem(tau, g, (y0 - g, factor * self.v0_), scale)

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
            goal: new goal g (default: the demonstrated one).
            start: new start y0 (default: the demonstrated one).
            amplitude: factor on the forcing term's scale S (default 1). The start velocity
                (in phase time, tau * dy/dt) scales with S, so that with ``"goal"`` scaling the
                rollout is exactly the affine image ``y0' + (y - y0) S' / S`` of the fitted one.
            duration: new duration [s] (temporal scaling: tau and the time base stretch).
            t: explicit time stamps, shape (T,) [s]; the movement starts at ``t[0]``.

        Returns:
            A :class:`~toolbox.dmp.rollout.Rollout`: ``t`` (T,) [s], ``y`` (T,) in the
            demonstration's units, and the integrator's exact velocity ``yd`` and acceleration
            ``ydd``; :meth:`~toolbox.dmp.rollout.Rollout.to_demonstration` makes it a recording.

        Raises:
            NotFittedError: before :meth:`fit`. InvalidParameterError: non-finite overrides or a
                non-positive duration.
        """
        return self._simulate(t, self.problem(goal, start, amplitude, duration), self.duration_)
