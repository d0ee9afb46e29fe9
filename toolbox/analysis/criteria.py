"""The paper's two tests on a prepared signal: the repeat ratio and the prominent extrema.

Private helpers of :func:`~toolbox.analysis.analyze_pattern`; see its module for the method.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy import signal

#: An edge extremum whose stroke is below this fraction of the median stroke is a ramp stroke.
RAMP_STROKE = 0.9


def repeat_ratio(y: NDArray[np.float64], picks: NDArray[np.intp], tol: float, away: float) -> float:
    """Fraction of the picked samples whose value is reached again after an excursion."""
    count = 0
    for i in picks:
        d = y - y[i]
        ad = np.abs(d)
        reached = ad <= tol
        reached[:-1] |= d[:-1] * d[1:] < 0.0  # crossed between j and j+1
        fwd = np.maximum.accumulate(ad[i:])
        if np.any(reached[i:] & (fwd >= away)):
            count += 1
            continue
        bwd = np.maximum.accumulate(ad[i::-1])
        if np.any(reached[i::-1] & (bwd >= away)):
            count += 1
    return count / max(picks.size, 1)


def extrema(
    y: NDArray[np.float64], prominence: float
) -> tuple[NDArray[np.intp], NDArray[np.bool_]]:
    """Indices of the prominent extrema in time order, and which of them are maxima."""
    hi, _ = signal.find_peaks(y, prominence=prominence)
    lo, _ = signal.find_peaks(-y, prominence=prominence)
    idx = np.concatenate([hi, lo])
    is_max = np.concatenate([np.ones(hi.size, bool), np.zeros(lo.size, bool)])
    order = np.argsort(idx)
    return idx[order], is_max[order]


def compared(
    t: NDArray[np.float64], y: NDArray[np.float64], idx: NDArray[np.intp]
) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """Which extrema are compared (edge ramp strokes left out), and their drift-free values."""
    keep = np.ones(idx.size, bool)
    values = y[idx]
    if idx.size >= 3:
        strokes = np.abs(np.diff(values))
        median = float(np.median(strokes))
        if strokes[0] < RAMP_STROKE * median:
            keep[0] = False
        if strokes[-1] < RAMP_STROKE * median:
            keep[-1] = False
    mids_t = 0.5 * (t[idx[1:]] + t[idx[:-1]])
    mids_v = 0.5 * (values[1:] + values[:-1])
    if mids_t.size >= 2:
        slope, intercept = np.polyfit(mids_t, mids_v, 1)
        values = values - (slope * t[idx] + intercept)
    return keep, values
