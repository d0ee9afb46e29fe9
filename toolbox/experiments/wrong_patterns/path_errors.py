"""How far a skill's paths are from the demonstration and from each other (RMS per dimension)."""

from __future__ import annotations

import numpy as np

from ...demonstration import Demonstration
from ...skill import Skill

__all__ = ["path_rms", "reproduction_rmse"]


def reproduction_rmse(skill: Skill, demo: Demonstration, *, skip: float = 0.0) -> dict[str, float]:
    """RMS difference [m] between the skill's reproduction and the demonstration, per dimension.

    The reproduction (on the skill's time base) is interpolated at the demonstration's samples;
    the first ``skip`` seconds are left out (e.g. the rest and ramp-in before the strokes).
    """
    rep = skill.reproduce()
    keep = demo.t >= demo.t[0] + skip
    return {
        name: float(
            np.sqrt(
                np.mean((np.interp(demo.t, rep.t, rep.column(name)) - demo.column(name))[keep] ** 2)
            )
        )
        for name in skill.names
    }


def path_rms(a: Demonstration, b: Demonstration) -> dict[str, float]:
    """RMS difference [m] of two paths per dimension, ``b`` interpolated at ``a``'s samples."""
    return {
        name: float(np.sqrt(np.mean((a.column(name) - np.interp(a.t, b.t, b.column(name))) ** 2)))
        for name in a.names
    }
