"""The learned orientation of a skill (qw, qx, qy, qz as one group): its DMP and evidence."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, TypeAlias

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError
from ._fitted import fitted_value, own_copy, read_only_history
from .dimension_skill import Verification

if TYPE_CHECKING:
    from ..dmp import DiscreteQuaternionDMP, RhythmicQuaternionDMP

__all__ = ["ORIENTATION_KEY", "OrientationSkill"]

#: The key of the orientation in ``generalize(goal=..., start=..., amplitude=...)``.
ORIENTATION_KEY = "q"
#: A fitted quaternion DMP of either pattern.
QuaternionDMP: TypeAlias = "DiscreteQuaternionDMP | RhythmicQuaternionDMP"


@dataclass(frozen=True, eq=False)
class OrientationSkill:
    """The fitted quaternion DMP of a skill's orientation and the evidence of how it was chosen.

    The model holds the fitted state once (:meth:`~toolbox.dmp.DiscreteQuaternionDMP.state`); the
    properties read it (the skill keeps its own copy).

    Attributes:
        dmp: the fitted :class:`~toolbox.dmp.DiscreteQuaternionDMP` or
            :class:`~toolbox.dmp.RhythmicQuaternionDMP`.
        cost: epsilon for orientation (:mod:`toolbox.dmp.orientation_cost`) of the chosen model on
            the (preprocessed) demonstration.
        verification: the virtual-generalisation evidence (new goal orientations for a discrete
            model: ``settings`` are their angles from the demonstrated goal [rad]; new amplitude
            factors for a rhythmic one).
        history: the BO history, shape (n, 3): ``alpha_z, nfs, epsilon`` of each evaluation.
        polished: whether alpha_z was polished by a gradient method after BO.
        analysis: one line: why the orientation was called discrete or rhythmic.
    """

    dmp: QuaternionDMP
    cost: float
    verification: Verification
    history: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 3)))
    polished: bool = False
    analysis: str = ""

    def __post_init__(self) -> None:
        from ..dmp import DiscreteQuaternionDMP, RhythmicQuaternionDMP

        if not isinstance(self.dmp, DiscreteQuaternionDMP | RhythmicQuaternionDMP):
            raise InvalidParameterError(
                "an OrientationSkill holds a fitted DiscreteQuaternionDMP or "
                f"RhythmicQuaternionDMP, got {type(self.dmp).__name__}"
            )
        object.__setattr__(self, "dmp", own_copy(self.dmp))
        object.__setattr__(self, "history", read_only_history(self.history))

    @property
    def names(self) -> tuple[str, str, str, str]:
        """The column names of the orientation: ``("qw", "qx", "qy", "qz")``."""
        return ("qw", "qx", "qy", "qz")

    @property
    def pattern(self) -> Literal["discrete", "rhythmic"]:
        """``"discrete"`` or ``"rhythmic"`` (for the orientation as a whole)."""
        return "rhythmic" if self.dmp.pattern == "rhythmic" else "discrete"

    @property
    def alpha_z(self) -> float:
        """Spring gain of the transformation system [-]."""
        return float(self.dmp.alpha_z)

    @property
    def nfs(self) -> int:
        """Number of basis functions."""
        return int(self.dmp.nfs)

    @property
    def weights(self) -> NDArray[np.float64]:
        """Forcing-term weights, shape (nfs, 3), read-only."""
        w = np.array(self.dmp.weights_, dtype=np.float64)
        w.flags.writeable = False
        return w

    @property
    def start(self) -> NDArray[np.float64]:
        """The demonstrated start orientation (4,), (w, x, y, z)."""
        return np.array(self.dmp.start_)

    @property
    def goal(self) -> NDArray[np.float64]:
        """Discrete: the goal orientation (4,); rhythmic: the anchor."""
        return np.array(self.dmp.goal_)

    @property
    def period(self) -> float | None:
        """Rhythmic: the period [s]; ``None`` if discrete."""
        return fitted_value(self.dmp, "period")

    @property
    def amplitude(self) -> float | None:
        """Rhythmic: the angular amplitude r [rad]; ``None`` if discrete."""
        return fitted_value(self.dmp, "amplitude")

    @property
    def verified(self) -> bool:
        """Whether the virtual generalisation verified the pattern (see :class:`Verification`)."""
        return self.verification.verified

    @property
    def similarity(self) -> float:
        """The worst Eq. 13 similarity :math:`r` of the virtual generalisations."""
        return self.verification.similarity

    def describe(self) -> str:
        """One line: ``orientation (qw..qz): pattern(alpha_z, nfs)`` and the checks."""
        mark = "verified" if self.verified else "NOT verified"
        extra = "" if self.period is None else f", period {self.period:.3g} s"
        return (
            f"orientation (qw..qz): {self.pattern}({self.alpha_z:.3g}, {self.nfs}){extra}, "
            f"epsilon {self.cost:.4g}, r {self.similarity:.4f}, {mark}"
        )
