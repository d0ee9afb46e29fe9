"""Frames where the tag was not seen: find the gaps, fill the short ones, split at the long ones.

Short gaps are filled by the same not-a-knot cubic spline :meth:`Demonstration.resample` uses
(:func:`scipy.interpolate.make_interp_spline`), fitted to the detected samples of the segment.
"""

from __future__ import annotations

import itertools
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy import interpolate

__all__ = ["Gap", "fill_gaps", "find_gaps", "segments"]


class Gap(NamedTuple):
    """A run of frames without the tag, between two frames with it.

    Attributes:
        start: first frame without the tag.
        stop: the next frame with the tag (exclusive end of the gap).
        duration: time between the detections on either side, ``t[stop] - t[start - 1]`` [s].
    """

    start: int
    stop: int
    duration: float

    @property
    def n_frames(self) -> int:
        """Number of frames in the gap."""
        return self.stop - self.start


def find_gaps(t: NDArray[np.float64], seen: NDArray[np.bool_]) -> list[Gap]:
    """The interior gaps (not before the first detection nor after the last).

    Args:
        t: frame times, shape (T,) [s].
        seen: whether the tag was detected, shape (T,).
    """
    idx = np.flatnonzero(seen)
    gaps: list[Gap] = []
    for a, b in itertools.pairwise(idx):
        if b - a > 1:
            gaps.append(Gap(int(a + 1), int(b), float(t[b] - t[a])))
    return gaps


def segments(seen: NDArray[np.bool_], long_gaps: list[Gap]) -> list[tuple[int, int]]:
    """Frame ranges ``[first, last + 1)`` between the long gaps, from first to last detection.

    Args:
        seen: whether the tag was detected, shape (T,), with at least one detection.
        long_gaps: the gaps to split at, in order.
    """
    idx = np.flatnonzero(seen)
    bounds = [int(idx[0])]
    for gap in long_gaps:
        bounds += [gap.start, gap.stop]
    bounds.append(int(idx[-1]) + 1)
    return list(zip(bounds[::2], bounds[1::2], strict=True))


def fill_gaps(
    t: NDArray[np.float64], values: NDArray[np.float64], seen: NDArray[np.bool_]
) -> NDArray[np.float64]:
    """Interpolate the missing samples of one segment.

    Args:
        t: times, shape (T,) [s], with ``seen[0]`` and ``seen[-1]`` true.
        values: shape (T, D); rows where ``seen`` is false are ignored.
        seen: shape (T,).

    Returns:
        A copy of ``values`` with the unseen rows replaced by a cubic spline through the seen ones
        (linear for 2 or 3 seen samples).
    """
    out = np.array(values, dtype=float, copy=True)
    if seen.all():
        return out
    ts, vs = t[seen], out[seen]
    k = 3 if ts.size >= 4 else 1
    spline = interpolate.make_interp_spline(ts, vs, k=k, axis=0)
    out[~seen] = spline(t[~seen])
    return out
