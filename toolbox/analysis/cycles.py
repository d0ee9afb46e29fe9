r"""The extremum analysis read per cycle: cut the signal into periods, one maximum and minimum each.

Private helper of :func:`~toolbox.analysis.analyze_pattern` (``method="cycles"``, the default).
The paper compares *all* maxima and *all* minima (Alg. 1 lines 29-37). On real recordings one
irregular cycle (the ramp-in, a larger last swing, a pause) or the secondary peaks inside a
multi-peaked cycle (the heel strike of a gait accelerometer) then exceed the threshold although
every cycle is plainly alike. Here:

1. **Period evidence.** The coarse period is the autocorrelation peak of the smoothed,
   detrended signal (the coarse stage of :func:`toolbox.dmp.period.estimate_period`). That peak
   can be a part of the cycle (one of two alternating steps of a gait, one peak of a
   multi-peaked repetition): the cycle :math:`P` is the multiple of it, up to 4, whose
   autocorrelation is clearly higher (by 0.05) and which the signal holds at least 4 times.
2. **Drift.** The moving mean over one period (which cancels the periodic part) is subtracted:
   a slow drift of the anchor does not move the per-cycle extrema.
3. **Cycles.** The part of the signal that really oscillates (moving RMS over one period at
   least half its 90th percentile) is cut into the largest whole number :math:`n` of windows of
   length :math:`P`, centred in it. Every window holds one cycle's worth of phases, so its
   maximum is that cycle's highest peak and its minimum its lowest trough, whatever the phase
   of the cut and however many secondary peaks the cycle has. With :math:`n \geq 5` the first
   and last window (ramp-in, ramp-out) are left out.
4. **Amplitude drift.** With at least 5 compared cycles, each cycle's maximum and minimum are
   divided by the running median of the cycles' peak-to-peak over 5 cycles (relative to its
   median): a swing that grows or shrinks over the recording is removed as the drifting anchor
   is, while one odd cycle, which does not move a median over five, stays odd.
5. **Robust spread.** The spread of the per-cycle maxima is their inter-quartile range, as a
   fraction of the typical cycle's peak-to-peak (median maximum minus median minimum); likewise
   for the minima. One odd cycle among ten moves it little.
"""

from __future__ import annotations

import itertools
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy import signal as sps

from ..dmp.period import NoPeriodError, active_span, coarse_period_lag, detrend

#: Whole cycles from which the first and last are left out as ramp-in and ramp-out.
DROP_EDGES_FROM = 5
#: The quantiles whose distance is the robust spread (the inter-quartile range) ...
SPREAD_QUANTILES = (25.0, 75.0)
#: ... of at least this many compared cycles; fewer are compared by their max - min.
ROBUST_FROM = 3
#: The cycles' size (peak-to-peak) is followed by its running median over this many cycles.
ENVELOPE_CYCLES = 5
#: Multiples m P of the autocorrelation's period P tried as the cycle, m = 2 .. this ...
MAX_MULTIPLE = 4
#: ... one wins when its autocorrelation exceeds that at P by at least this much: P was a part
#: of the cycle (one of two alternating steps, one peak of a multi-peaked repetition).
MULTIPLE_GAIN = 0.05
#: ... and when the oscillating part holds at least this many of it.
MIN_CYCLES_AT_MULTIPLE = 4


class Cycles(NamedTuple):
    """Per-cycle extrema of a signal cut at its period.

    Attributes:
        period: the coarse period P [s].
        lag: the same in samples of the analysed grid (fractional).
        correlation: the autocorrelation at P, in [-1, 1].
        n_cycles: whole cycles in the oscillating part (before the edge ones are left out).
        maxima: sample index of the highest value of each compared cycle, shape (n',).
        minima: sample index of the lowest value of each compared cycle, shape (n',).
        max_spread: robust spread of the maxima, fraction of the typical peak-to-peak.
        min_spread: the same for the minima.
        amplitude: typical peak-to-peak of a cycle (median maximum - median minimum).
    """

    period: float
    lag: float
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


def _without_amplitude_drift(
    ma: NDArray[np.float64], mi: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per-cycle maxima and minima with the slow change of the cycles' size divided out.

    The envelope is the running median of the cycles' peak-to-peak over
    :data:`ENVELOPE_CYCLES` cycles (the nearest one repeated at the ends), relative to its
    median; with fewer compared cycles nothing is changed. One odd cycle does not move a
    median over five, so it stays odd; a swing that grows or shrinks over the recording does
    not count against the cycles' alikeness, as a drifting anchor does not.
    """
    if ma.size < ENVELOPE_CYCLES:
        return ma, mi
    ptp = ma - mi
    envelope = ndimage.median_filter(ptp, size=ENVELOPE_CYCLES, mode="nearest")
    if np.any(envelope <= 0.0):
        return ma, mi
    scale = envelope / float(np.median(envelope))
    return ma / scale, mi / scale


def _autocorrelation(x: NDArray[np.float64], max_lag: int) -> NDArray[np.float64]:
    """rho(k), k = 0..max_lag, normalised by the energies of the two overlapping parts."""
    n = x.size
    acf = sps.correlate(x, x, mode="full", method="fft")[n - 1 : n + max_lag]
    energy = np.concatenate(([0.0], np.cumsum(x * x)))
    lags = np.arange(max_lag + 1)
    denom = np.sqrt(np.maximum(energy[n - lags] * (energy[n] - energy[lags]), 1e-300))
    return np.asarray(acf / denom, dtype=float)


def cycle_lag(x: NDArray[np.float64], lag: float, corr: float, span: int) -> tuple[float, float]:
    """The whole cycle: the multiple of the autocorrelation's period that repeats best.

    The first autocorrelation peak can be a part of the cycle: one of two alternating steps of a
    gait, one of the peaks of a multi-peaked repetition. Cut there, neighbouring windows hold
    unlike parts and their extrema differ. A multiple ``m * lag`` (``m <= MAX_MULTIPLE``, at
    least :data:`MIN_CYCLES_AT_MULTIPLE` of it in ``span`` samples) whose autocorrelation peak
    exceeds ``corr`` by :data:`MULTIPLE_GAIN` is the cycle instead; the best of them wins.

    Args:
        x: detrended uniform signal, shape (T,).
        lag: the autocorrelation's period [samples].
        corr: the autocorrelation there.
        span: samples of the oscillating part.

    Returns:
        ``(lag, correlation)`` of the whole cycle.
    """
    top = min(int(MAX_MULTIPLE * lag + lag / 4) + 1, x.size - 1, span // 2 + int(lag / 4))
    if top < 2 * lag:
        return lag, corr
    rho = _autocorrelation(x, top)
    best = (lag, corr)
    for m in range(2, MAX_MULTIPLE + 1):
        lo, hi = int(np.ceil((m - 0.25) * lag)), int(np.floor((m + 0.25) * lag))
        if hi > top or MIN_CYCLES_AT_MULTIPLE * m * lag > span:
            break
        k = lo + int(np.argmax(rho[lo : hi + 1]))
        if rho[k] >= corr + MULTIPLE_GAIN and rho[k] > best[1]:
            best = (float(k), float(rho[k]))
    return best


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
    i0, i1 = active_span(y - ndimage.uniform_filter1d(y, size=window, mode="nearest"), window)
    lag, corr = cycle_lag(x, lag, corr, i1 - i0 + 1)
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
    ma, mi = _without_amplitude_drift(ma, mi)
    return Cycles(
        period=float(lag * dt),
        lag=float(lag),
        correlation=float(corr),
        n_cycles=n,
        maxima=hi_i,
        minima=lo_i,
        max_spread=_spread(ma, float(np.median(ma) - np.median(mi))),
        min_spread=_spread(mi, float(np.median(ma) - np.median(mi))),
        amplitude=amplitude,
    )
