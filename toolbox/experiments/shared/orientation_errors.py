"""How closely a skill's orientation follows its demonstration and reaches a new goal [deg].

Shared by the experiments with an orientation (stacking with a yaw turn, the wipe with the
eraser's orientation): the reproduction's angle RMS from the demonstration as ``learn`` saw it
(smoothed and resampled with the skill's own preprocessing), the angle between two orientations,
and how far a path's quaternions are from unit norm.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ...demonstration import Demonstration
from ...dmp.quaternion import angle_between, quaternion_columns
from ...learning.preprocessing import Preprocessing, preprocess
from ...skill import Skill
from ..exceptions import ExperimentError

__all__ = [
    "angle_deg",
    "norm_error",
    "quaternions_of",
    "raw_reproduction_rms_deg",
    "reproduction_rms_deg",
]


def quaternions_of(path: Demonstration) -> np.ndarray:
    """The qw, qx, qy, qz columns of ``path``, shape (T, 4).

    Raises:
        ExperimentError: ``path`` has no (complete) quaternion columns.
    """
    cols = quaternion_columns(path.names)
    if cols is None:
        raise ExperimentError(f"the path has no orientation (columns {path.names}; need qw..qz)")
    return np.asarray(path.Y[:, list(cols)], dtype=float)


def angle_deg(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    """Rotation angle between unit quaternions ``p`` and ``q`` (..., 4) [deg], in [0, 180]."""
    return np.degrees(angle_between(p, q))


def norm_error(path: Demonstration) -> float:
    """Largest ``| |q| - 1 |`` over the samples of ``path`` (its quaternion columns) [-]."""
    return float(np.abs(np.linalg.norm(quaternions_of(path), axis=1) - 1.0).max())


def reproduction_rms_deg(skill: Skill, demo: Demonstration) -> float:
    """Angle RMS of ``skill.reproduce()`` from the demonstration as it was learned [deg].

    ``learn`` smoothed the demonstration (the paper's 2nd-order Butterworth, zero phase) and
    resampled it; the same preprocessing, with the skill's stored settings, gives the orientation
    the quaternion DMP learned from, sample for sample with the reproduction.

    Raises:
        ExperimentError: the skill has no orientation.
    """
    if skill.orientation is None:
        raise ExperimentError("the skill has no orientation (learned without qw..qz)")
    settings = Preprocessing(**{**skill.preprocessing, "applied_cutoff_hz": None})
    smoothed, _ = preprocess(demo, settings)
    q_demo = quaternions_of(smoothed)
    q_demo = q_demo / np.linalg.norm(q_demo, axis=1, keepdims=True)
    q_rep = quaternions_of(skill.reproduce())
    if q_rep.shape != q_demo.shape:
        raise ExperimentError(
            f"reproduction ({q_rep.shape[0]} samples) and smoothed demonstration "
            f"({q_demo.shape[0]}) are not on one time base"
        )
    return math.sqrt(float(np.mean(angle_deg(q_rep, q_demo) ** 2)))


def raw_reproduction_rms_deg(skill: Skill, demo: Demonstration) -> float:
    """Angle RMS of ``skill.reproduce()`` from the raw recording [deg] (noise included).

    The recording's quaternions are interpolated (component-wise, then renormalised) onto the
    reproduction's time base; the figure includes the recording's noise, which ``learn`` smooths
    away (:func:`reproduction_rms_deg` is the figure against what was learned).

    Raises:
        ExperimentError: the skill or the recording has no orientation.
    """
    if skill.orientation is None:
        raise ExperimentError("the skill has no orientation (learned without qw..qz)")
    rep = skill.reproduce()
    raw = quaternions_of(demo)
    on_grid = np.column_stack([np.interp(rep.t, demo.t, raw[:, i]) for i in range(4)])
    on_grid /= np.linalg.norm(on_grid, axis=1, keepdims=True)
    return math.sqrt(float(np.mean(angle_deg(quaternions_of(rep), on_grid) ** 2)))
