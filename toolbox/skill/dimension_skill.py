"""One learned dimension of a skill: pattern, DMP parameters and the evidence behind them."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

__all__ = ["DimensionSkill", "Pattern", "Verification"]

Pattern = Literal["discrete", "rhythmic"]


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
    """The DMP of one dimension and how it was chosen.

    Attributes:
        name: the dimension's name (a column of the demonstration).
        pattern: ``"discrete"`` or ``"rhythmic"``.
        alpha_z: spring gain of the transformation system [-].
        nfs: number of basis functions.
        weights: forcing-term weights, shape (nfs,), read-only.
        cost: epsilon (Eq. 9-12) of the chosen model on the (preprocessed) demonstration.
        start: y0, the demonstration's first value [m].
        goal: discrete: the goal g [m]; rhythmic: the anchor (the same as ``anchor``).
        duration: the demonstration's duration [s], the DMP's time constant.
        period: rhythmic: the oscillation period [s]; ``None`` if discrete.
        anchor: rhythmic: the anchor g of the oscillation [m]; ``None`` if discrete.
        amplitude: rhythmic: the amplitude r of the demonstration [m]; ``None`` if discrete.
        v0: the scaled start velocity ``tau * y'(0)`` the rollout starts with [m].
        scaling: discrete: the forcing term's scale rule, ``"goal"`` (``g - y0``) or ``"range"``
            (the demonstrated range, for motions that end where they start); ``None`` if rhythmic.
        range: discrete: the demonstrated peak-to-peak range [m]; ``None`` if rhythmic.
        verification: the virtual-generalisation evidence.
        history: the BO history, shape (n, 3): ``alpha_z, nfs, epsilon`` of each evaluation.
        polished: whether alpha_z was polished by a gradient method after BO.
    """

    name: str
    pattern: Pattern
    alpha_z: float
    nfs: int
    weights: NDArray[np.float64]
    cost: float
    start: float
    goal: float
    duration: float
    verification: Verification
    period: float | None = None
    anchor: float | None = None
    amplitude: float | None = None
    v0: float = 0.0
    scaling: str | None = None
    range: float | None = None
    history: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 3)))
    polished: bool = False

    def __post_init__(self) -> None:
        w = np.array(self.weights, dtype=np.float64).reshape(-1)
        w.flags.writeable = False
        object.__setattr__(self, "weights", w)
        h = np.array(self.history, dtype=np.float64).reshape(-1, 3)
        h.flags.writeable = False
        object.__setattr__(self, "history", h)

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
