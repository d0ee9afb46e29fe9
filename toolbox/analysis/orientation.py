r"""Discrete or rhythmic for an orientation as a whole (qw, qx, qy, qz), with evidence.

An orientation is one thing, not four numbers: its quaternion components are not independent
(a +-20 degree wrist oscillation moves qw by 3 %, and qw looks rhythmic at twice the rate).
:func:`analyze_orientation` therefore

1. fixes sign flips (q and -q are one rotation) and takes the log map relative to the mean
   rotation: three angles :math:`\varphi(t) = \mathrm{Log}(\bar q_{mean}\, q(t))` [rad] (in the
   mean's frame, so a constant offset of the tool does not matter);
2. turns them to their principal directions (largest variance first, the SVD of the centred
   angles): the first is the turn the tool mostly makes;
3. runs :func:`toolbox.analyze_pattern` (the paper's repeat test and extremum analysis, with its
   noise floor) on each of the three principal angles.

The call is the first principal angle's, with one proviso: an orientation is rhythmic only if
every *significant* other principal angle (range at least :data:`SIGNIFICANT` of the first's,
and above the noise floor of :func:`~toolbox.analyze_pattern`: a camera's tilt noise is not a
motion) is rhythmic too, so a turn that oscillates about one axis while drifting about another is
discrete (a mixture, which the paper's method does not model). The per-angle analyses are the
evidence.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..demonstration.validation import as_time
from ..dmp.quaternion import as_quaternions, continuous, log_map, mean_rotation, multiply
from ..exceptions import PatternAmbiguityWarning
from .pattern import PatternAnalysis, analyze_pattern

__all__ = ["SIGNIFICANT", "OrientationPatternAnalysis", "analyze_orientation"]

#: A principal angle whose range is at least this fraction of the first's takes part in the call.
SIGNIFICANT = 0.25


@dataclass(frozen=True)
class OrientationPatternAnalysis:
    """The decision of :func:`analyze_orientation` and its evidence.

    Attributes:
        pattern: "discrete" or "rhythmic".
        period: the estimated period [s] for a rhythmic call, else None.
        mean: the mean rotation (4,), (w, x, y, z).
        axes: the principal directions (3, 3), one per row, in the mean's frame.
        angles: the principal angles (T, 3) [rad]: the log map relative to the mean, turned to
            the principal directions.
        ranges: peak-to-peak of each principal angle (3,) [rad].
        analyses: :func:`~toolbox.analyze_pattern` of each principal angle.
        significant: which principal angles take part in the call (the first always does).
        ambiguous: a deciding analysis was doubtful (a PatternAmbiguityWarning was issued).
        reason: one line saying why the call was made.
    """

    pattern: str
    period: float | None
    mean: NDArray[np.float64]
    axes: NDArray[np.float64]
    angles: NDArray[np.float64]
    ranges: NDArray[np.float64]
    analyses: tuple[PatternAnalysis, ...]
    significant: tuple[bool, ...]
    ambiguous: bool
    reason: str


def principal_angles(
    q: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Mean rotation (4,), principal directions (3, 3) and principal angles (T, 3) [rad]."""
    mean = mean_rotation(q)
    conj = mean * np.array([1.0, -1.0, -1.0, -1.0])
    phi = log_map(multiply(conj, q))
    centred = phi - phi.mean(axis=0)
    axes = np.linalg.svd(centred, full_matrices=False)[2]
    return mean, axes, phi @ axes.T


def analyze_orientation(t: ArrayLike, q: ArrayLike, **options: Any) -> OrientationPatternAnalysis:
    """Decide whether a demonstrated orientation is discrete or rhythmic.

    See the module docstring for the method. Analyse the raw recording (before smoothing), as
    for :func:`~toolbox.analyze_pattern`.

    Args:
        t: time stamps, shape (T,), strictly increasing [s].
        q: unit quaternions (w, x, y, z), shape (T, 4); sign flips between samples are fixed.
        **options: keyword arguments of :func:`~toolbox.analyze_pattern` (thresholds, ``seed``,
            ...), used for each principal angle.

    Returns:
        An :class:`OrientationPatternAnalysis`.

    Raises:
        QuaternionError: quaternions of the wrong shape, NaN, far from unit norm.
        OrientationFlipError: a tracking flip (a turn of more than 90 degrees between samples).
        DemonstrationError / InvalidParameterError: as :func:`~toolbox.analyze_pattern`.

    Warns:
        PatternAmbiguityWarning: a deciding analysis was doubtful.
    """
    tt = as_time(t, min_samples=2)
    qq = continuous(as_quaternions(q, tt.size))
    mean, axes, angles = principal_angles(qq)
    ranges = np.ptp(angles, axis=0)
    analyses, doubts, significant = [], [], []
    for i in range(3):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", PatternAmbiguityWarning)
            analyses.append(analyze_pattern(tt, angles[:, i], **options))
        above = bool(getattr(analyses[i], "above_noise_floor", True))
        significant.append(i == 0 or (above and bool(ranges[i] >= SIGNIFICANT * ranges[0])))
        if significant[i]:
            for w in caught:
                text = str(w.message)
                if text.startswith("doubtful") and ": " in text:
                    text = text.split(": ", 1)[1]  # "doubtful rhythmic call: <why>"
                doubts.append(f"principal angle {i + 1}: {text}")
    first = analyses[0]
    others = [i for i in (1, 2) if significant[i]]
    discrete_others = [i for i in others if analyses[i].pattern == "discrete"]
    deg = np.degrees(ranges)
    if first.pattern == "discrete":
        pattern = "discrete"
        reason = f"the main turn ({deg[0]:.1f} degrees peak-to-peak) is discrete: {first.reason}"
    elif discrete_others:
        i = discrete_others[0]
        pattern = "discrete"
        reason = (
            f"the main turn ({deg[0]:.1f} degrees) is rhythmic, but principal angle {i + 1} "
            f"({deg[i]:.1f} degrees) is discrete: a mixture, learned as discrete "
            f"({analyses[i].reason})"
        )
    else:
        pattern = "rhythmic"
        extra = f" (with {len(others)} more rhythmic angle(s))" if others else ""
        reason = f"the main turn ({deg[0]:.1f} degrees) is rhythmic{extra}: {first.reason}"
    if doubts:
        warnings.warn(
            f"doubtful {pattern} call for the orientation: " + "; ".join(doubts),
            PatternAmbiguityWarning,
            stacklevel=2,
        )
    return OrientationPatternAnalysis(
        pattern=pattern,
        period=first.period if pattern == "rhythmic" else None,
        mean=mean,
        axes=axes,
        angles=angles,
        ranges=ranges,
        analyses=tuple(analyses),
        significant=tuple(significant),
        ambiguous=bool(doubts),
        reason=reason,
    )
