"""One learned dimension of a skill: its fitted DMP and the evidence behind it."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, TypeAlias

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError
from ._fitted import fitted_value, own_copy, read_only_history

if TYPE_CHECKING:
    from ..dmp import DiscreteDMP, RhythmicDMP

__all__ = ["DimensionSkill", "Pattern", "Verification"]

Pattern = Literal["discrete", "rhythmic"]
#: A fitted DMP of either pattern.
DMP: TypeAlias = "DiscreteDMP | RhythmicDMP"


@dataclass(frozen=True, eq=False)
class Verification:
    r"""Evidence of the virtual generalisation (paper Alg. 1 lines 15-28).

    The learned DMP is rolled out in new situations (discrete: new goals; rhythmic: new amplitude
    factors), each generalised trajectory is refit with the same (alpha_z, nfs) and the weights are
    compared with Eq. 13, :math:`r = w_a^T w_b / (|w_a| |w_b|)`. Because a DMP's own rollout refits
    to almost the same weights whatever its pattern (see :mod:`toolbox.learning.verification`), a
    second criterion is reported beside :math:`r`: the generalised trajectories, analysed again,
    must show the model's own pattern. A skill is verified only when both hold.

    Attributes:
        settings: the new goals [m] (discrete) or amplitude factors [-] (rhythmic) tried.
        similarities: Eq. 13's :math:`r` for each setting, between the refit of the generalised
            trajectory and the refit of the model's own reproduction (see
            :mod:`toolbox.learning.verification` for why not the learned weights).
        threshold: :math:`\text{threshold}_4`; the Eq. 13 test passes when every
            :math:`|1 - r| <` threshold.
        similarity_passed: whether every :math:`|1 - r|` is below ``threshold``.
        generalized_patterns: the pattern analysis of each generalised trajectory.
        pattern_kept: whether every generalised trajectory shows the model's pattern.
        demo_pattern: the pattern analysis of the (preprocessed) demonstration itself.
        forced: whether the pattern was forced by the caller instead of analysed.
        learned_similarities: Eq. 13's :math:`r` between the *learned* weights and the refit of
            each generalised trajectory (the paper's literal reading; reported, not judged).
        verified: ``similarity_passed and pattern_kept``.
    """

    settings: tuple[float, ...]
    similarities: tuple[float, ...]
    threshold: float
    similarity_passed: bool
    generalized_patterns: tuple[str, ...]
    pattern_kept: bool
    demo_pattern: str
    forced: bool = False
    learned_similarities: tuple[float, ...] = ()

    @property
    def verified(self) -> bool:
        """Whether the pattern judgement is verified (both criteria)."""
        return self.similarity_passed and self.pattern_kept

    @property
    def similarity(self) -> float:
        """The worst Eq. 13 similarity: the :math:`r` farthest from 1."""
        if not self.similarities:
            return float("nan")
        return float(max(self.similarities, key=lambda r: abs(1.0 - r)))


@dataclass(frozen=True, eq=False)
class DimensionSkill:
    """The fitted DMP of one dimension and the evidence of how it was chosen.

    The DMP holds the fitted state once (:meth:`~toolbox.dmp.DiscreteDMP.state`); the properties
    below read it (a copy is taken, so refitting the model given does not change the skill).

    Attributes:
        name: the dimension's name (a column of the demonstration).
        dmp: the fitted :class:`~toolbox.dmp.DiscreteDMP` or :class:`~toolbox.dmp.RhythmicDMP`.
        cost: epsilon (Eq. 9-12) of the chosen model on the (preprocessed) demonstration.
        verification: the virtual-generalisation evidence.
        history: the BO history, shape (n, 3): ``alpha_z, nfs, epsilon`` of each evaluation.
        polished: whether alpha_z was polished by a gradient method after BO.
        members: learned from several recordings: one DMP per aligned recording, fitted with the
            same (alpha_z, nfs), the spread of the skill (:meth:`toolbox.skill.Skill.band`);
            empty for a skill of one recording.
        votes: learned from several recordings: the pattern analysis' call on each recording
            (the majority is ``pattern`` unless forced); empty otherwise.
    """

    name: str
    dmp: DMP
    cost: float
    verification: Verification
    history: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 3)))
    polished: bool = False
    members: tuple[DMP, ...] = ()
    votes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        from ..dmp import DiscreteDMP, RhythmicDMP

        if not isinstance(self.dmp, DiscreteDMP | RhythmicDMP):
            raise InvalidParameterError(
                f"a DimensionSkill holds a fitted DiscreteDMP or RhythmicDMP, got "
                f"{type(self.dmp).__name__}"
            )
        own = own_copy(self.dmp)
        own.name_ = self.name
        object.__setattr__(self, "dmp", own)
        assert own.t_ is not None  # own_copy made it an array
        members = tuple(self.members)
        for m in members:
            same_grid = m.t_ is not None and np.array_equal(m.t_, own.t_)
            if type(m) is not type(own) or m.nfs != own.nfs or not same_grid:
                raise InvalidParameterError(
                    f"dimension {self.name!r}: every member is a fitted {type(own).__name__} "
                    f"with nfs {own.nfs} on the skill's time base"
                )
        object.__setattr__(self, "members", members)
        object.__setattr__(self, "votes", tuple(str(v) for v in self.votes))
        object.__setattr__(self, "history", read_only_history(self.history))

    # --- the fitted numbers, read from the DMP ----------------------------------------------------
    @property
    def pattern(self) -> Pattern:
        """``"discrete"`` or ``"rhythmic"``."""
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
        """Forcing-term weights, shape (nfs,), read-only."""
        w = np.array(self.dmp.weights_, dtype=np.float64)
        w.flags.writeable = False
        return w

    @property
    def start(self) -> float:
        """y0, the demonstration's first value [m]."""
        return float(self.dmp.start_)

    @property
    def goal(self) -> float:
        """Discrete: the goal g [m]; rhythmic: the anchor (the same as ``anchor``)."""
        value = fitted_value(self.dmp, "anchor" if self.pattern == "rhythmic" else "goal")
        assert value is not None  # a fitted model has both
        return value

    @property
    def duration(self) -> float:
        """The demonstration's duration [s]."""
        return float(self.dmp.duration_)

    @property
    def period(self) -> float | None:
        """Rhythmic: the oscillation period [s]; ``None`` if discrete."""
        return fitted_value(self.dmp, "period")

    @property
    def anchor(self) -> float | None:
        """Rhythmic: the anchor g of the oscillation [m]; ``None`` if discrete."""
        return fitted_value(self.dmp, "anchor")

    @property
    def amplitude(self) -> float | None:
        """Rhythmic: the amplitude r of the demonstration [m]; ``None`` if discrete."""
        return fitted_value(self.dmp, "amplitude")

    @property
    def v0(self) -> float:
        """The scaled start velocity ``tau * y'(0)`` the rollout starts with [m]."""
        return float(self.dmp.v0_)

    @property
    def scaling(self) -> str | None:
        """Discrete: the scale rule, ``"goal"`` (``g - y0``) or ``"range"``; else ``None``."""
        value = getattr(self.dmp, "scaling_", None)
        return None if value is None else str(value)

    @property
    def range(self) -> float | None:
        """Discrete: the demonstrated peak-to-peak range [m]; ``None`` if rhythmic."""
        return fitted_value(self.dmp, "range")

    # --- evidence ---------------------------------------------------------------------------------
    @property
    def verified(self) -> bool:
        """Whether the virtual generalisation verified the pattern (see :class:`Verification`)."""
        return self.verification.verified

    @property
    def similarity(self) -> float:
        """The worst Eq. 13 similarity :math:`r` of the virtual generalisations."""
        return self.verification.similarity

    def describe(self) -> str:
        """One line: ``name: pattern(alpha_z, nfs)``, the paper's Table II form, and the checks."""
        mark = "verified" if self.verified else "NOT verified"
        extra = f", period {self.period:.3g} s" if self.period is not None else ""
        return (
            f"{self.name}: {self.pattern}({self.alpha_z:.3g}, {self.nfs}){extra}, "
            f"epsilon {self.cost:.4g}, r {self.similarity:.4f}, {mark}"
        )
