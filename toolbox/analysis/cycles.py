r"""The extremum analysis read per cycle: cut the signal into periods, one maximum and minimum each.

Private helper of :func:`~toolbox.analysis.analyze_pattern` (``method="cycles"``, the default).
The paper compares *all* maxima and *all* minima (Alg. 1 lines 29-37). On real recordings one
irregular cycle (the ramp-in, a larger last swing, a pause) or the secondary peaks inside a
multi-peaked cycle (the heel strike of a gait accelerometer) then exceed the threshold although
every cycle is plainly alike. Here:

1. **Period evidence.** The coarse period :math:`P` is the autocorrelation peak of the smoothed,
   detrended signal (the coarse stage of :func:`toolbox.dmp.period.estimate_period`).
2. **Drift.** The moving mean over one period (which cancels the periodic part) is subtracted:
   a slow drift of the anchor does not move the per-cycle extrema.
3. **Cycles.** The part of the signal that really oscillates (moving RMS over one period at
   least half its 90th percentile) is cut into the largest whole number :math:`n` of windows of
   length :math:`P`, centred in it. Every window holds one cycle's worth of phases, so its
   maximum is that cycle's highest peak and its minimum its lowest trough, whatever the phase
   of the cut and however many secondary peaks the cycle has. With :math:`n \geq 5` the first
   and last window (ramp-in, ramp-out) are left out.
4. **Robust spread.** The spread of the per-cycle maxima is their 10 %-90 % inter-quantile
   range, as a fraction of the typical cycle's peak-to-peak (median maximum minus median
   minimum); likewise for the minima. One odd cycle among ten moves it little; an amplitude drift
   of 30 % moves it by about 0.15.
"""

from __future__ import annotations

import itertools
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from ..dmp.period import NoPeriodError, active_span, coarse_period_lag, detrend

#: Whole cycles from which the first and last are left out as ramp-in and ramp-out.
DROP_EDGES_FROM = 5
#: The quantiles whose distance is the robust spread (the inter-quartile range) ...
SPREAD_QUANTILES = (25.0, 75.0)
#: ... of at least this many compared cycles; fewer are compared by their max - min.
ROBUST_FROM = 3


class Cycles(NamedTuple):
    """Per-cycle extrema of a signal cut at its period.

    Attributes:
        period: the coarse period P [s].
        correlation: the autocorrelation at P, in [-1, 1].
        n_cycles: whole cycles in the oscillating part (before the edge ones are left out).
        maxima: sample index of the highest value of each compared cycle, shape (n',).
        minima: sample index of the lowest value of each compared cycle, shape (n',).
        max_spread: robust spread of the maxima, fraction of the typical peak-to-peak.
        min_spread: the same for the minima.
        amplitude: typical peak-to-peak of a cycle (median maximum - median minimum).
    """

    period: float
    correlation: float
    n_cycles: int
    maxima: NDArray[np.intp]
    minima: NDArray[np.intp]
    max_spread: float
    min_spread: float
    amplitude: float


def _spread(values: NDArray[np.float64], scale: float) -> float:
    if values.size < ROBUST_FROM:
        return float(np.ptp(values)) / scale
    lo, hi = np.percentile(values, SPREAD_QUANTILES)
    return float(hi - lo) / scale


def cycles(t: NDArray[np.float64], y: NDArray[np.float64]) -> Cycles | None:
    """Cut a smoothed uniform signal into its cycles; None if it shows no two whole cycles.

    Args:
        t: uniform time stamps, shape (T,) [s].
        y: the smoothed values, shape (T,).

    Returns:
        The :class:`Cycles`, or None when the autocorrelation shows no repetition or the
        oscillating part holds fewer than two whole periods.
    """
    dt = float(t[1] - t[0])
    x = detrend(t, y)
    try:
        lag, corr = coarse_period_lag(x)
    except NoPeriodError:
        return None
    window = max(round(lag), 2)
    midline = ndimage.uniform_filter1d(y, size=window, mode="nearest")
    z = y - midline
    i0, i1 = active_span(z, window)
    length = i1 - i0 + 1
    n = int(np.floor(length / lag))
    if n < 2:
        return None
    first = i0 + 0.5 * (length - n * lag)
    edges = np.round(first + lag * np.arange(n + 1)).astype(int)
    hi_i = np.array([a + int(np.argmax(z[a:b])) for a, b in itertools.pairwise(edges)])
    lo_i = np.array([a + int(np.argmin(z[a:b])) for a, b in itertools.pairwise(edges)])
    if n >= DROP_EDGES_FROM:
        hi_i, lo_i = hi_i[1:-1], lo_i[1:-1]
    ma, mi = z[hi_i], z[lo_i]
    amplitude = float(np.median(ma) - np.median(mi))
    if amplitude <= 0.0:
        return None
    return Cycles(
        period=float(lag * dt),
        correlation=float(corr),
        n_cycles=n,
        maxima=hi_i,
        minima=lo_i,
        max_spread=_spread(ma, amplitude),
        min_spread=_spread(mi, amplitude),
        amplitude=amplitude,
    )
