r"""Dynamic Movement Primitives: discrete and rhythmic models, their integration and their cost.

Notation (the paper's Sec. II-A and Ijspeert et al. 2013), written once for the whole toolbox.
The transformation system (Eq. 1-2), for one dimension y with velocity variable v:

.. math::
    \tau \dot v = \alpha_z (\beta_z (g - y) - v) + f, \qquad \tau \dot y = v, \qquad
    \beta_z = \alpha_z / 4, \qquad \alpha_s = \alpha_z / 3.

:math:`\alpha_z` is the **spring gain** of the transformation system, the parameter the paper
optimises with ``nfs``, the number of basis functions. Beware of the names elsewhere:
``movement_primitives`` calls its *canonical* decay ``alpha_z`` (our :math:`\alpha_s`), and
``pydmps`` calls the spring gain ``ay`` (and :math:`\beta_z` ``by``).

- Discrete (:class:`DiscreteDMP`): :math:`\tau \dot s = -\alpha_s s` (Eq. 5), Gaussian basis
  :math:`\psi_i(s) = \exp(-h_i (s - c_i)^2)` (Eq. 4), forcing term scaled by
  :math:`s\,(g - y_0)` (Eq. 3; see the class for start == goal). :math:`\tau` is the duration.
- Rhythmic (:class:`RhythmicDMP`): :math:`\tau \dot\theta = 1` (Eq. 8), basis
  :math:`\phi_i(\theta) = \exp(h_i (\cos(\theta - c_i) - 1))` (Eq. 7), forcing term scaled by
  the amplitude r (Eq. 6); g is the anchor and :math:`\tau = P / 2\pi` for the period P, which is
  estimated from the demonstration (:mod:`toolbox.dmp.period`).

Basis functions are evenly distributed in time (:mod:`toolbox.dmp.basis`); weights are learned in
closed form (:mod:`toolbox.dmp.regression`); rollouts are exact discretisations of the linear
system (:mod:`toolbox.dmp.integration`), numerically (SciPy) or symbolically (CasADi,
:mod:`toolbox.dmp.symbolic`); ``rollout()`` returns a :class:`Rollout` (t, y, yd, ydd in the
DMP's units), not a recording. The cost :func:`epsilon` is Eq. 9-12 (:mod:`toolbox.dmp.cost`).

Orientation (a unit quaternion (w, x, y, z), scalar first as MuJoCo) is one group, never four
scalars: :class:`DiscreteQuaternionDMP` (Ude et al. 2014) and :class:`RhythmicQuaternionDMP`
(Abu-Dakka et al. 2021) move the log error :math:`e = \mathrm{Log}(g \bar q)` with the same
transformation system (goal 0) and form :math:`q = \mathrm{Exp}(-e)\, g`, the form of Koutras and
Doulgeri 2020 (:mod:`toolbox.dmp.orientation_primitive`); their cost
:func:`orientation_epsilon` weighs angle, angular velocity and angular acceleration errors like
Eq. 9 (:mod:`toolbox.dmp.orientation_cost`); :class:`QuaternionStepper` executes them online.
"""

from .cost import EpsilonGradient, epsilon, epsilon_gradient
from .discrete import DiscreteDMP
from .discrete_quaternion import DiscreteQuaternionDMP
from .objective import FitObjective
from .orientation_cost import (
    OrientationFitObjective,
    orientation_epsilon,
    orientation_epsilon_gradient,
)
from .quaternion_stepper import QuaternionStepper
from .rhythmic import RhythmicDMP
from .rhythmic_quaternion import RhythmicQuaternionDMP
from .rollout import Rollout

__all__ = [
    "DiscreteDMP",
    "DiscreteQuaternionDMP",
    "EpsilonGradient",
    "FitObjective",
    "OrientationFitObjective",
    "QuaternionStepper",
    "RhythmicDMP",
    "RhythmicQuaternionDMP",
    "Rollout",
    "epsilon",
    "epsilon_gradient",
    "orientation_epsilon",
    "orientation_epsilon_gradient",
]
