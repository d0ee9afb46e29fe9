"""Synthetic, human-like demonstrations (the paper's recordings are not public)."""

from .family import CASES, pattern_family, rhythmic_family
from .signals import (
    SyntheticSignal,
    coupled_reach_signal,
    lift_signal,
    reach_signal,
    rhythmic_signal,
    still_signal,
)

__all__ = [
    "CASES",
    "SyntheticSignal",
    "coupled_reach_signal",
    "lift_signal",
    "pattern_family",
    "reach_signal",
    "rhythmic_family",
    "rhythmic_signal",
    "still_signal",
]
