"""The forcing term by pattern: basis and phase factor, for scalar and quaternion DMPs alike.

A discrete DMP (:class:`~toolbox.dmp.DiscreteDMP`, :class:`~toolbox.dmp.DiscreteQuaternionDMP`)
weighs Gaussian basis functions of the phase s (Eq. 4) and fades the forcing term out with s
(Eq. 3, 5); a rhythmic one (:class:`~toolbox.dmp.RhythmicDMP`,
:class:`~toolbox.dmp.RhythmicQuaternionDMP`) weighs von Mises functions of the phase angle
(Eq. 7-8) with no fading. These mixins give the models their ``pattern``, :meth:`basis` and
:meth:`xi`, written once for the position and the orientation models alike.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .basis import BandedBasis, discrete_basis, rhythmic_basis
from .canonical import discrete_phase, rhythmic_phase

__all__ = ["DiscreteForcing", "RhythmicForcing"]


class DiscreteForcing:
    """Gaussian basis in the decaying phase s, and s as the phase factor (Eq. 3-5)."""

    pattern = "discrete"
    nfs: int

    def basis(self, t_rel: NDArray[np.float64], tau: float, alpha_z: float) -> BandedBasis:
        """Gaussian basis (Eq. 4) at times ``t_rel`` [s] since the start."""
        return discrete_basis(t_rel / tau, self.nfs, alpha_z)

    def xi(self, t_rel: NDArray[np.float64], tau: float, alpha_z: float) -> NDArray[np.float64]:
        """The phase s (Eq. 5), which fades the forcing term out."""
        return discrete_phase(t_rel, tau, alpha_z)


class RhythmicForcing:
    """Von Mises basis in the phase angle (Eq. 7-8), and no phase factor."""

    pattern = "rhythmic"
    nfs: int

    def basis(self, t_rel: NDArray[np.float64], tau: float, alpha_z: float) -> BandedBasis:
        """Von Mises basis (Eq. 7) at times ``t_rel`` [s] since the start."""
        return rhythmic_basis(rhythmic_phase(t_rel, tau), self.nfs)

    def xi(self, t_rel: NDArray[np.float64], tau: float, alpha_z: float) -> NDArray[np.float64]:
        """Ones: the rhythmic forcing term has no phase factor (its scale is the amplitude r)."""
        return np.ones_like(t_rel)
