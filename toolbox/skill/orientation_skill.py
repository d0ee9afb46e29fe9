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

__all__ = ["ORIENTATION_KEY", "OrientationSkill", "chordal_mean", "rotation_band"]

#: The key of the orientation in ``generalize(goal=..., start=..., amplitude=...)``.
ORIENTATION_KEY = "q"
#: A fitted quaternion DMP of either pattern.
QuaternionDMP: TypeAlias = "DiscreteQuaternionDMP | RhythmicQuaternionDMP"


def chordal_mean(Q: NDArray[np.float64]) -> NDArray[np.float64]:
    r"""The chordal L2 mean rotation of N orientation signals, sample by sample.

    Args:
        Q: unit quaternions (w, x, y, z), shape (N, T, 4).

    Returns:
        Unit quaternions (T, 4): per sample the unit eigenvector of the largest eigenvalue of
        :math:`\sum_i q_i q_i^\top` (Markley et al. 2007; it does not depend on the signs of the
        :math:`q_i`), its sign that of the side of ``Q[0]``.
    """
    M = np.einsum("nti,ntj->tij", Q, Q)  # (T, 4, 4), symmetric
    mean = np.linalg.eigh(M)[1][:, :, -1]  # eigenvalues ascending
    mean *= np.where(np.sum(mean * Q[0], axis=1) < 0.0, -1.0, 1.0)[:, None]
    return mean / np.linalg.norm(mean, axis=1, keepdims=True)


def rotation_band(
    Q: NDArray[np.float64], width: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    r"""The spread of N orientation signals: their mean rotation turned by -+ ``width`` sd.

    Per sample, :math:`\bar q` is the chordal mean (:func:`chordal_mean`), the deviations are the
    rotation vectors :math:`r_i = \mathrm{Log}(\bar q^{-1} q_i)` [rad] in the mean's frame, and
    :math:`\sigma` (3,) their standard deviation per axis (ddof 1; zero for one signal). The band
    is :math:`\bar q\, \mathrm{Exp}(\mp \text{width}\, \sigma)`: each bound is turned from the
    mean by the angle :math:`\text{width}\, |\sigma|`, width times the RMS angle of the signals
    about their mean (a number that does not depend on the frame).

    Args:
        Q: unit quaternions (w, x, y, z), shape (N, T, 4).
        width: the half-width in standard deviations, >= 0.

    Returns:
        ``(mean, lower, upper)``: unit quaternions (T, 4) each (norm 1 to rounding), the bounds on
        the side of the mean.
    """
    from scipy.spatial.transform import Rotation

    mid = chordal_mean(Q)
    rot = Rotation.from_quat(mid, scalar_first=True)
    dev = np.stack([(rot.inv() * Rotation.from_quat(q, scalar_first=True)).as_rotvec() for q in Q])
    sd = dev.std(axis=0, ddof=1) if len(Q) > 1 else np.zeros_like(dev[0])

    def turned(sign: float) -> NDArray[np.float64]:
        q = (rot * Rotation.from_rotvec(sign * width * sd)).as_quat(scalar_first=True)
        q *= np.where(np.sum(q * mid, axis=1) < 0.0, -1.0, 1.0)[:, None]
        return np.asarray(q / np.linalg.norm(q, axis=1, keepdims=True), dtype=np.float64)

    return mid, turned(-1.0), turned(1.0)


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
        members: learned from several recordings: one quaternion DMP per aligned recording,
            fitted with the same (alpha_z, nfs) (and period), the spread of the orientation
            (:meth:`toolbox.skill.Skill.band`, :meth:`toolbox.skill.Skill.sample`); empty for a
            skill of one recording.
    """

    dmp: QuaternionDMP
    cost: float
    verification: Verification
    history: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 3)))
    polished: bool = False
    analysis: str = ""
    members: tuple[QuaternionDMP, ...] = ()

    def __post_init__(self) -> None:
        from ..dmp import DiscreteQuaternionDMP, RhythmicQuaternionDMP

        if not isinstance(self.dmp, DiscreteQuaternionDMP | RhythmicQuaternionDMP):
            raise InvalidParameterError(
                "an OrientationSkill holds a fitted DiscreteQuaternionDMP or "
                f"RhythmicQuaternionDMP, got {type(self.dmp).__name__}"
            )
        own = own_copy(self.dmp)
        object.__setattr__(self, "dmp", own)
        members = tuple(self.members)
        for m in members:
            fitted = type(m) is type(own) and m.weights_ is not None
            grid, own_grid = getattr(m, "t_", None), own.t_
            same_grid = grid is not None and own_grid is not None and np.array_equal(grid, own_grid)
            if not (fitted and same_grid) or m.nfs != own.nfs:
                raise InvalidParameterError(
                    f"the orientation: every member is a fitted {type(own).__name__} with nfs "
                    f"{own.nfs} on the skill's time base"
                )
        object.__setattr__(self, "members", tuple(own_copy(m) for m in members))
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
