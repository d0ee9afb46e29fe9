"""Frames where the tag was not seen: find the gaps, fill the short ones, split at the long ones.

Short gaps are filled by the same not-a-knot cubic spline :meth:`Demonstration.resample` uses
(:func:`scipy.interpolate.make_interp_spline`), fitted to the detected samples of the segment.
A hand passing in front of the tag hides it for a few hundred milliseconds: gaps up to
:data:`~toolbox.capture.options.DEFAULT_MAX_GAP_S` are bridged by default, each bridged gap is
listed in a :class:`GapFilledWarning`, and :func:`bridge_gaps` marks the filled samples (the
``dmp-toolbox capture`` command writes them to a side file). Longer gaps fail, or split the path.
"""

from __future__ import annotations

import itertools
import warnings
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy import interpolate

from ..exceptions import ToolboxWarning
from .exceptions import GapTooLongError

__all__ = [
    "Bridged",
    "Gap",
    "GapFilledWarning",
    "bridge_gaps",
    "fill_gaps",
    "find_gaps",
    "segments",
]


class GapFilledWarning(ToolboxWarning):
    """Frames without the tag were filled by the spline (the message lists the gaps)."""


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


class Bridged(NamedTuple):
    """The segments of a path after :func:`bridge_gaps`.

    Attributes:
        parts: per segment, ``(first, stop)`` frame range, its values (gaps filled), shape
            (stop - first, D), and which of its samples were filled, shape (stop - first,).
        filled_gaps: the gaps bridged by the spline.
        long_gaps: the gaps longer than the limit the path was split at.
    """

    parts: list[tuple[int, int, NDArray[np.float64], NDArray[np.bool_]]]
    filled_gaps: list[Gap]
    long_gaps: list[Gap]


def _listed(gaps: list[Gap]) -> str:
    text = ", ".join(f"frames {g.start}-{g.stop - 1} ({g.duration:.3g} s)" for g in gaps[:5])
    return text + (" ..." if len(gaps) > 5 else "")


def bridge_gaps(
    t: NDArray[np.float64],
    values: NDArray[np.float64],
    seen: NDArray[np.bool_],
    max_gap_s: float,
    *,
    split: bool = False,
) -> Bridged:
    """Fill the gaps up to ``max_gap_s`` and fail (or split) at longer ones.

    Args:
        t: frame times, shape (T,) [s].
        values: per frame, shape (T, D); rows where ``seen`` is false are ignored.
        seen: whether the tag was detected, shape (T,), at least one detection.
        max_gap_s: longest gap bridged, time between the detections around it [s].
        split: cut the path at longer gaps instead of failing.

    Returns:
        The :class:`Bridged` segments.

    Raises:
        GapTooLongError: a gap longer than ``max_gap_s`` and ``split`` false.

    Warns:
        GapFilledWarning: gaps were bridged; the message lists them (frames and duration).
    """
    gaps = find_gaps(t, seen)
    too_long = [g for g in gaps if g.duration > max_gap_s + 1e-9]
    if too_long and not split:
        raise GapTooLongError(
            f"the tag was lost for longer than max_gap_s = {max_gap_s:g} s: {_listed(too_long)}; "
            "raise the limit or split the path there",
            [(g.start, g.stop, g.duration) for g in too_long],
            max_gap_s,
        )
    filled = [g for g in gaps if g not in too_long]
    if filled:
        warnings.warn(
            f"the tag was not seen in {len(filled)} gap(s) of at most {max_gap_s:g} s, filled by "
            f"a cubic spline: {_listed(filled)}",
            GapFilledWarning,
            stacklevel=4,  # the caller of capture_video
        )
    parts = []
    for a, b in segments(seen, too_long):
        if seen[a:b].sum() < 2:
            continue
        parts.append((a, b, fill_gaps(t[a:b], values[a:b], seen[a:b]), ~seen[a:b]))
    return Bridged(parts, filled, too_long)
