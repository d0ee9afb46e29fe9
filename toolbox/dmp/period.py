r"""Period, anchor and amplitude of an oscillating demonstration.

A rhythmic DMP needs the period of the demonstrated motion; the toolbox never asks the user for
it. :func:`estimate_period` works on raw recordings (30 Hz camera samples with millimetre noise, a
ramp-in from rest, a slowly drifting anchor, a few percent of period jitter) in four steps:

1. **Coarse estimate.** The signal is put on a uniform grid, a quadratic trend is removed and the
   normalised autocorrelation

   .. math:: \rho(k) = \frac{\sum_i x_i x_{i+k}}{\sqrt{\sum_i x_i^2 \sum_i x_{i+k}^2}}

   (sums over the overlap) is searched for its peaks at lags up to 2/3 of the duration. The first
   peak within 85 % of the highest one is the coarse period (this avoids both the sub-harmonic at
   twice the period and the spurious peaks of higher harmonics); peaks are ranked by
   :math:`\rho(k)\,(1 - k/T)`, so that a long lag, whose normalised correlation rests on a short
   overlap, cannot win over the period (a pause that shifts the phase makes such lags high). A
   highest peak below ``min_correlation`` means there is no repetition (noise, a discrete motion).
2. **Active span.** The moving RMS over one coarse period marks where the signal really
   oscillates; samples before the ramp-in (rest) and after a ramp-out are left out.
3. **Refinement.** On the active span a linear trend plus a Fourier series of ``harmonics`` terms
   with the frequency free,

   .. math:: y(t) \approx c_0 + c_1 t + \sum_{k=1}^{K} a_k \cos(k\omega t) + b_k \sin(k\omega t),

   is fitted by variable projection: for each :math:`\omega` the coefficients are linear least
   squares, and :math:`\omega` minimises the residual (a grid over :math:`\pm 10\,\%` of the
   coarse value, then the minimum of the cubic through the residual's values and slopes, which
   the variable projection gives in closed form, at the two grid points that bracket it).
4. **Mean period.** With period jitter the cycles differ; the period returned is their mean,
   timed by crossings of the moving centre of the oscillation (the midline through the
   midpoints of neighbouring maxima and minima, so that a swaying anchor does not shift them).
   An upward crossing counts only after the stroke went below half the fitted minimum, a
   downward one after it went above half the fitted maximum (noise and the small strokes of a
   ramp-in add none). Per direction, the time from the first to the last crossing divided by the
   whole number of cycles between them is a mean period; the two directions are averaged (a
   slowly moving centre delays one as much as it advances the other). If neither direction saw
   two crossings, or the result disagrees with the fit by more than 10 %, the fit is kept.

Definitions of the outputs (the conventions the rhythmic DMP uses):

- ``period`` :math:`P` [s]: the mean period of step 4 (the fitted one for a strictly
  periodic signal).
- ``anchor`` :math:`g`: the centre of oscillation, the mean of the signal over the largest whole
  number of periods of the active span, from its start.
- ``amplitude`` :math:`r`: half the peak-to-peak of the fitted periodic component (the Fourier
  series over one period, trend excluded). For a noise-free, strictly periodic signal this is half
  of the signal's own peak-to-peak; for noisy data it is not inflated by the noise.

Steps 3 and 4 are in :mod:`toolbox.dmp.period_refine`. The two modules depend only on numpy,
scipy and :mod:`toolbox.exceptions` / :mod:`toolbox.demonstration.validation`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import ndimage, signal

from ..demonstration.validation import as_signal, as_time
from ..exceptions import (
    ConstantSignalError,
    DemonstrationError,
    InvalidParameterError,
    ShapeMismatchError,
)
from .period_refine import fit_fourier, mean_period

__all__ = ["NoPeriodError", "PeriodEstimate", "estimate_period"]

#: Fewest samples accepted.
MIN_SAMPLES = 12
#: Uniform signals sampled faster than this are block-averaged down to it first [Hz].
MAX_RATE_HZ = 120.0
#: Autocorrelation peaks are searched at lags up to this fraction of the duration (>= 1.5 periods).
MAX_LAG_FRACTION = 2.0 / 3.0
#: A peak within this fraction of the highest autocorrelation peak is taken if it comes earlier.
PEAK_FRACTION = 0.85
#: Samples whose moving RMS is below this fraction of its 90th percentile are inactive (rest).
ACTIVE_FRACTION = 0.5


class NoPeriodError(ConstantSignalError):
    """The signal shows no repetition from which a period could be estimated."""


class PeriodEstimate(NamedTuple):
    """The result of :func:`estimate_period`.

    Attributes:
        period: mean period of the oscillation [s].
        anchor: centre of oscillation g, the mean over whole periods [units of y].
        amplitude: half the peak-to-peak of the fitted periodic component r [units of y].
        n_periods: number of periods in the active span (evidence; at least 1.5 when accepted).
        correlation: normalised autocorrelation at the coarse period, in [-1, 1] (evidence: near 1
            for a clean repetition).
        r_squared: fraction of the active span's variance the trend + Fourier fit explains.
        coarse_period: the autocorrelation estimate before refinement [s].
        active_start: start of the active span (after the ramp-in from rest) [s].
        active_end: end of the active span [s].
        phase: phase of the fitted fundamental at ``active_start`` [rad], in [0, 2 pi): it is
            ``cos(omega (t - active_start) - phase)`` up to its amplitude, with ``omega`` the
            fitted angular frequency (within 10 %, typically 0.1 %, of ``2 pi / period``).
    """

    period: float
    anchor: float
    amplitude: float
    n_periods: float
    correlation: float
    r_squared: float
    coarse_period: float
    active_start: float
    active_end: float
    phase: float


def as_series(
    t: ArrayLike, y: ArrayLike, *, caller: str, hint: str = ""
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Validate one dimension of a recording: ``t`` and ``y`` as float arrays of shape (T,).

    Args:
        t: time stamps, shape (T,), strictly increasing, at least :data:`MIN_SAMPLES` [s].
        y: values, shape (T,) or (T, 1).
        caller: the function named in the error message.
        hint: appended to the message of a ``y`` with more than one column.

    Returns:
        ``(t, y)``, shapes (T,) and (T,).

    Raises:
        DemonstrationError: (a subclass) non-finite values, too few samples, time not
            increasing, shapes that disagree or more than one dimension.
    """
    tt = as_time(t, min_samples=MIN_SAMPLES)
    yy = as_signal(y, tt.size, what="y")
    if yy.shape[1] != 1:
        raise ShapeMismatchError(
            f"{caller} takes one dimension, shape (T,) or (T, 1); got y of shape {yy.shape}{hint}"
        )
    return tt, yy[:, 0]


#: Most samples :func:`uniform_grid` makes (a resampled recording, not a time outlier's gap).
MAX_UNIFORM_SAMPLES = 1_000_000
#: Most samples :func:`uniform_grid` makes per sample given (dropped frames add a few).
UNIFORM_GROWTH = 4


def uniform_grid(
    t: NDArray[np.float64], y: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The signal on a uniform grid of its median step (unchanged if already uniform).

    Args:
        t: time stamps, shape (T,), strictly increasing [s].
        y: values, shape (T,).

    Returns:
        ``(t, y)`` on the uniform grid, shapes (T',) [s] and (T',).

    Raises:
        DemonstrationError: the grid would exceed :data:`MAX_UNIFORM_SAMPLES`, or
            :data:`UNIFORM_GROWTH` times the samples given (an outlier or a gap in ``t`` many
            times longer than the median step).
    """
    steps = np.diff(t)
    mean_step = float(t[-1] - t[0]) / (t.size - 1)
    if np.max(np.abs(steps - mean_step)) <= 4e-4 * mean_step:
        return t, y  # within 4e-4 of the mean step implies within 1e-3 of the median (below)
    dt = float(np.median(steps))
    if np.max(np.abs(steps - dt)) <= 1e-3 * dt:
        return t, y
    span = float(t[-1] - t[0])
    limit = min(MAX_UNIFORM_SAMPLES, UNIFORM_GROWTH * t.size)
    if span / dt >= limit:
        k = int(np.argmax(steps))
        raise DemonstrationError(
            f"the time stamps cannot be put on a uniform grid of their median step {dt:g} s: "
            f"that takes {span / dt:.3g} samples for {t.size} time stamps (at most {limit}); "
            f"the step from t[{k}] = {t[k]:g} s to t[{k + 1}] = {t[k + 1]:g} s is "
            f"{steps[k] / dt:.3g} times the median (an outlier or a gap in t?)"
        )
    n = int(np.floor(span / dt)) + 1
    tu = t[0] + dt * np.arange(n)
    return tu, np.interp(tu, t, y)


def block_mean(
    t: NDArray[np.float64], y: NDArray[np.float64], rate_hz: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Block means of a uniform signal down to at most ``rate_hz`` (dense signals are slow).

    Args:
        t: uniform time stamps, shape (T,) [s].
        y: values, shape (T,).
        rate_hz: the highest rate kept [Hz]; a signal that would keep fewer than
            :data:`MIN_SAMPLES` samples is returned unchanged.

    Returns:
        ``(t, y)``: the means of blocks of ``floor(1 / (rate_hz dt))`` samples (a trailing partial
        block is dropped), or the input when that is less than 2.
    """
    q = int(np.floor(rate_hz**-1 / float(t[1] - t[0])))
    if q < 2 or t.size // q < MIN_SAMPLES:
        return t, y
    n = (t.size // q) * q
    return t[:n].reshape(-1, q).mean(axis=1), y[:n].reshape(-1, q).mean(axis=1)


def detrend(t: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
    """``y`` minus its least-squares quadratic trend over ``t``, shape (T,)."""
    s = (t - t.mean()) / max(float(np.ptp(t)), 1e-12)
    coeffs = np.polynomial.polynomial.polyfit(s, y, 2)
    return y - np.polynomial.polynomial.polyval(s, coeffs)


def _normalized_autocorrelation(x: NDArray[np.float64], max_lag: int) -> NDArray[np.float64]:
    """rho(k) for k = 0..max_lag, normalised by the energies of the two overlapping parts."""
    n = x.size
    nfft = 1 << int(np.ceil(np.log2(2 * n)))
    spec = np.fft.rfft(x, nfft)
    acf = np.fft.irfft(spec * np.conj(spec), nfft)[: max_lag + 1]
    energy = np.concatenate(([0.0], np.cumsum(x * x)))
    lags = np.arange(max_lag + 1)
    head = energy[n - lags]  # sum of x[0 : n-k]^2
    tail = energy[n] - energy[lags]  # sum of x[k : n]^2
    denom = np.sqrt(np.maximum(head * tail, 1e-300))
    return np.asarray(acf / denom, dtype=float)


def _coarse_lag(
    rho: NDArray[np.float64], min_lag: int, n: int | None = None
) -> tuple[float, float]:
    """The period as a (fractional) lag in samples, and the correlation there.

    The peaks are ranked by ``rho(k) (1 - k / n)`` (the weight of the biased autocorrelation,
    ``n`` the signal's length; none without ``n``): the normalised ``rho`` of a long lag rests on
    a short overlap and can exceed that of the period itself (a pause in the oscillation shifts
    the phase of the part after it), so it must not win over the fundamental.
    """
    negative = np.flatnonzero(rho[min_lag:] < 0.0)
    first = min_lag + int(negative[0]) if negative.size else rho.size
    peaks, _ = signal.find_peaks(rho)
    peaks = peaks[peaks > first]
    peaks = peaks[rho[peaks] > 0.0]
    if peaks.size == 0:
        raise NoPeriodError(
            "no repetition found in the signal (its autocorrelation has no positive peak within "
            "2/3 of the duration); a period needs at least 1.5 cycles of an oscillation"
        )
    score = rho[peaks] * (1.0 - peaks / n if n else 1.0)
    k = int(peaks[np.argmax(score >= PEAK_FRACTION * float(np.max(score)))])
    lag = float(k)
    if 0 < k < rho.size - 1:  # parabolic interpolation of the peak
        a, b, c = rho[k - 1], rho[k], rho[k + 1]
        den = a - 2.0 * b + c
        if den < 0.0:
            lag += float(np.clip(0.5 * (a - c) / den, -0.5, 0.5))
    return lag, float(rho[k])


def coarse_period_lag(x: NDArray[np.float64]) -> tuple[float, float]:
    """Step 1 on a detrended uniform signal: the period as a (fractional) lag and its correlation.

    Args:
        x: detrended values on a uniform grid, shape (T,).

    Returns:
        ``(lag, correlation)``: the lag in samples and the normalised autocorrelation there.

    Raises:
        NoPeriodError: the autocorrelation has no positive peak within 2/3 of the duration.
    """
    max_lag = int(np.floor(MAX_LAG_FRACTION * (x.size - 1)))
    return _coarse_lag(_normalized_autocorrelation(x, max_lag), min_lag=2, n=x.size)


def active_span(x: NDArray[np.float64], window: int) -> tuple[int, int]:
    """First and last index (inclusive) where the moving RMS shows real oscillation."""
    rms = np.sqrt(ndimage.uniform_filter1d(x * x, size=max(window, 1), mode="nearest"))
    ref = float(np.percentile(rms, 90))
    active = np.flatnonzero(rms >= ACTIVE_FRACTION * ref)
    return int(active[0]), int(active[-1])


def estimate_period(
    t: ArrayLike,
    y: ArrayLike,
    *,
    harmonics: int = 4,
    min_periods: float = 1.5,
    min_correlation: float = 0.5,
) -> PeriodEstimate:
    """Estimate the period, anchor and amplitude of a one-dimensional oscillation.

    See the module docstring for the method and the exact definitions of the outputs. This is not
    a classifier: a discrete motion can show a spurious "period" of about 2/3 of its duration; use
    :func:`toolbox.analyze_pattern` to decide whether a signal is rhythmic.

    Args:
        t: time stamps, shape (T,), strictly increasing [s]; need not be uniform.
        y: values, shape (T,) or (T, 1) [m or rad].
        harmonics: number of Fourier terms K of the refinement (1 to 20); limited further so that
            the K-th harmonic stays below half the Nyquist frequency.
        min_periods: fewest periods the active span must hold (at least 1.0).
        min_correlation: lowest autocorrelation peak accepted as a repetition, in (0, 1).

    Returns:
        A :class:`PeriodEstimate` (period [s], anchor, amplitude and the evidence).

    Raises:
        DemonstrationError: (a subclass) bad ``t`` or ``y``: non-finite values, fewer than 12
            samples, time not increasing, shapes that disagree or more than one dimension.
        ConstantSignalError: ``y`` does not move.
        NoPeriodError: no repetition (autocorrelation peak below ``min_correlation``), or fewer
            than ``min_periods`` periods in the signal.
        InvalidParameterError: ``harmonics``, ``min_periods`` or ``min_correlation`` out of range.
    """
    if not isinstance(harmonics, int | np.integer) or not 1 <= int(harmonics) <= 20:
        raise InvalidParameterError(f"harmonics must be an integer in [1, 20], got {harmonics!r}")
    numbers = int | float | np.integer | np.floating
    if not isinstance(min_periods, numbers) or not (np.isfinite(min_periods) and min_periods >= 1):
        raise InvalidParameterError(f"min_periods must be a number >= 1.0, got {min_periods!r}")
    if not isinstance(min_correlation, numbers) or not 0.0 < min_correlation < 1.0:
        raise InvalidParameterError(
            f"min_correlation must be a number in (0, 1), got {min_correlation!r}"
        )
    t_in, y_in = as_series(t, y, caller="estimate_period")
    scale = float(np.ptp(y_in))
    if scale <= 1e-12 * max(1.0, float(np.max(np.abs(y_in)))):
        raise ConstantSignalError("y is constant; a period needs an oscillating signal")
    tu, yu = uniform_grid(t_in, y_in)
    tu, yu = block_mean(tu, yu, MAX_RATE_HZ)
    dt = float(tu[1] - tu[0])
    n = tu.size

    # 1. coarse estimate from the normalised autocorrelation of the detrended signal
    x = detrend(tu, yu)
    lag, corr = coarse_period_lag(x)
    coarse = lag * dt
    if corr < min_correlation:
        raise NoPeriodError(
            f"no clear repetition in the signal: its best autocorrelation peak is {corr:.2f} "
            f"(at {coarse:.3g} s), below min_correlation = {min_correlation:g}"
        )

    # 2. active span: leave out rest before the ramp-in and after the ramp-out
    i0, i1 = active_span(x, round(lag))
    if (i1 - i0) * dt < min_periods * coarse:
        i0, i1 = 0, n - 1

    # 3. refinement: trend + Fourier series with the frequency free (variable projection)
    ts, ys = tu[i0 : i1 + 1], yu[i0 : i1 + 1]
    span = float(ts[-1] - ts[0])
    s = ts - ts[0]
    nyquist_k = int(np.floor(0.25 * coarse / dt))  # K-th harmonic below half the Nyquist frequency
    k_max = max(1, min(int(harmonics), nyquist_k))
    fit = fit_fourier(ts, ys, coarse, k_max)
    # 4. mean period over whole cycles: from the first to the last crossing of the midline
    period = mean_period(ts, ys, fit)
    omega, coef, resid, wave = fit.omega, fit.coef, fit.resid, fit.wave

    n_periods = span / period
    if n_periods < min_periods:
        raise NoPeriodError(
            f"the signal holds only {n_periods:.2f} period(s) of {period:.3g} s in its active "
            f"part; at least {min_periods:g} are needed to estimate a period"
        )

    total = float(np.sum((ys - ys.mean()) ** 2))
    r_squared = 1.0 - float(resid @ resid) / total if total > 0 else 0.0

    # anchor: mean over the largest whole number of periods of the active span
    whole = max(int(np.floor(n_periods)), 1)
    anchor = float(np.mean(ys[s <= whole * period]))

    # amplitude: half peak-to-peak of the fitted periodic component (at mid-span) over one period
    amplitude = 0.5 * float(np.ptp(wave))
    phase_mid = float(np.arctan2(coef[3], coef[2]))
    phase = float(np.mod(phase_mid + 0.5 * omega * span, 2.0 * np.pi))

    return PeriodEstimate(
        period=float(period),
        anchor=anchor,
        amplitude=amplitude,
        n_periods=float(n_periods),
        correlation=corr,
        r_squared=float(r_squared),
        coarse_period=float(coarse),
        active_start=float(ts[0]),
        active_end=float(ts[-1]),
        phase=phase,
    )
