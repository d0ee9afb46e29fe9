"""What every DMP model shares, position or orientation: its parameters and its time base.

:class:`~toolbox.dmp.primitive.Primitive` (scalar DMPs) and
:class:`~toolbox.dmp.orientation_primitive.OrientationPrimitive` (quaternion DMPs) both derive
from :class:`ModelParameters`: the checked parameters (alpha_z, nfs, regression, ridge,
substeps), the fitted time base ``t_`` with its substeps, and the rollout's output grid.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..demonstration.validation import as_time
from . import integration
from ._checks import check_alpha_z, check_nfs, check_positive, check_substeps
from .regression import RIDGE, check_regression

__all__ = ["ModelParameters"]


class ModelParameters:
    """The parameters of a DMP model and its fitted time base (not public)."""

    #: "discrete" or "rhythmic"
    pattern: str = ""

    def __init__(
        self,
        alpha_z: float = 25.0,
        nfs: int = 50,
        *,
        regression: str = "lwr",
        ridge: float = RIDGE,
        substeps: int | None = None,
    ) -> None:
        self.alpha_z = check_alpha_z(alpha_z)
        self.nfs = check_nfs(nfs)
        self.regression = check_regression(regression)
        self.ridge = check_positive(ridge, "ridge")
        self.substeps = check_substeps(substeps)
        self.weights_: NDArray[np.float64] | None = None
        self.t_: NDArray[np.float64] | None = None

    def _set_time_base(self, t: NDArray[np.float64]) -> None:
        """Keep the fitted time base (T,) [s] and the substeps a rollout on it uses."""
        self.t_ = t
        self.substeps_ = self.substeps or integration.default_substeps(t)

    def _state_header(self) -> dict[str, Any]:
        """The parameters a stored state starts with (pattern, alpha_z, nfs, substeps)."""
        return {
            "pattern": self.pattern,
            "alpha_z": self.alpha_z,
            "nfs": self.nfs,
            "substeps": self.substeps,
        }

    # --- rollout grid --------------------------------------------------------------------------
    def _times(self, t: ArrayLike | None, stretch: float) -> NDArray[np.float64]:
        """Output times: the fitted grid stretched by ``stretch`` (``t`` None), else ``t`` [s]."""
        assert self.t_ is not None  # set by fit; callers check require_fitted
        if t is None:
            return self.t_[0] + (self.t_ - self.t_[0]) * stretch
        if t is self.t_:
            return self.t_  # the fitted grid itself: checked by fit
        return as_time(t, min_samples=2)

    def substeps_for(self, t: ArrayLike | None) -> int:
        """Substeps of a rollout: as fitted on the (stretched) demo grid, else for grid ``t``."""
        if t is None or t is self.t_:
            return self.substeps_
        return self.substeps or integration.default_substeps(np.asarray(t, dtype=float))
