r"""Canonical systems: the phase variables that drive the forcing terms, in closed form.

Discrete (Eq. 5), :math:`\tau \dot s = -\alpha_s s` with :math:`s(0) = 1`, so

.. math:: s(t) = \exp(-\alpha_s (t - t_0) / \tau), \qquad \alpha_s = \alpha_z / 3.

Rhythmic (Eq. 8), :math:`\tau \dot\theta = 1` with :math:`\theta(0) = 0`, so
:math:`\theta(t) = (t - t_0) / \tau` and one period lasts :math:`2\pi\tau` [s].

Neither depends on the state of the transformation system; this is what makes a rollout a linear
time-invariant system driven by a known input (see :mod:`toolbox.dmp.integration`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["alpha_s_of", "discrete_phase", "rhythmic_phase", "tau_of_period"]


def alpha_s_of(alpha_z: float) -> float:
    r"""The canonical decay :math:`\\alpha_s = \\alpha_z / 3` (the paper's Sec. II-A)."""
    return alpha_z / 3.0


def discrete_phase(t_rel: NDArray[np.float64], tau: float, alpha_z: float) -> NDArray[np.float64]:
    """Phase s of the discrete canonical system.

    Args:
        t_rel: time since the start of the movement, shape (T,) [s].
        tau: time constant, the movement's duration [s].
        alpha_z: spring gain of the transformation system (alpha_s = alpha_z / 3).

    Returns:
        s, shape (T,), from 1 at the start to ``exp(-alpha_z / 3)`` at ``t_rel = tau``.
    """
    return np.exp(-alpha_s_of(alpha_z) * t_rel / tau)


def rhythmic_phase(t_rel: NDArray[np.float64], tau: float) -> NDArray[np.float64]:
    """Phase angle theta = t_rel / tau [rad] of the rhythmic canonical system, shape (T,)."""
    return t_rel / tau


def tau_of_period(period: float) -> float:
    """Time constant of a rhythmic DMP whose phase advances 2 pi per ``period`` [s]."""
    return period / (2.0 * np.pi)
