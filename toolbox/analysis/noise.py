"""Preparing a raw recording for the pattern analysis: uniform grid, smoothing, noise level.

- :func:`estimate_noise` measures the measurement noise of a raw (unsmoothed) recording; the
  noise floor of :func:`~toolbox.analysis.analyze_pattern` is a multiple of it.
- The private helpers smooth with a zero-phase Butterworth filter and measure the noise; the
  uniform grid and the block means of dense signals are those of :mod:`toolbox.dmp.period`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal

from ..dmp.period import as_series, uniform_grid

__all__ = ["estimate_noise"]

#: The noise is measured on the signal subsampled to at most this rate [Hz] (camera rates).
NOISE_RATE_HZ = 30.0
#: Order of the local polynomial whose residual measures the noise (over ~0.3 s, >= 9 samples).
NOISE_ORDER = 4


def noise_sigma(y: NDArray[np.float64], dt: float) -> float:
    """Noise standard deviation of a uniform signal.

    The signal is first subsampled (every k-th sample) to at most :data:`NOISE_RATE_HZ`: a camera
    recording resampled to 1 kHz by a spline has its noise correlated over the original steps, and
    the original rate is the one where the noise is white. Then the median absolute residual from
    a local quartic fit over ~0.3 s (at least 9 samples), scaled to a Gaussian sigma.
    """
    k = max(int(np.floor(1.0 / (NOISE_RATE_HZ * dt))), 1)
    y, dt = y[::k], dt * k
    w = max(9, round(0.3 / dt) | 1)
    if y.size <= w:
        return 0.0
    resid = y - signal.savgol_filter(y, w, NOISE_ORDER, mode="interp")
    centre = float(signal.savgol_coeffs(w, NOISE_ORDER)[w // 2])
    mad = float(np.median(np.abs(resid - np.median(resid))))
    return 1.4826 * mad / float(np.sqrt(max(1.0 - centre, 1e-6)))


def unrepeated_noise(y: NDArray[np.float64], dt: float, lag: float) -> float:
    """Noise standard deviation of the part of a uniform signal that does not repeat after ``lag``.

    A sensor signal (an accelerometer's heel strikes, a gyroscope's jerks) carries fast content
    that :func:`noise_sigma` counts as noise. What repeats from one cycle to the next is motion:
    the noise of the difference ``y(t + lag) - y(t)`` (two independent noise samples, hence the
    division by the square root of 2) keeps the noise and the cycle-to-cycle variation, and drops
    the fast content that every cycle shares. For white noise it equals :func:`noise_sigma`.

    Args:
        y: uniform raw (unsmoothed) values, shape (T,).
        dt: the sample spacing [s].
        lag: one cycle [samples] (fractional: rounded).

    Returns:
        The standard deviation [units of y]; inf when the signal is shorter than two lags.
    """
    k = max(round(lag), 1)
    if y.size < 2 * k:
        return float("inf")
    return noise_sigma(y[k:] - y[:-k], dt) / float(np.sqrt(2.0))


def estimate_noise(t: ArrayLike, y: ArrayLike) -> float:
    """Estimate the measurement noise of a raw (unsmoothed) recording.

    The signal is put on a uniform grid, subsampled to at most 30 Hz (a camera rate; the noise of
    a recording resampled by a spline is white only at its original rate), and the median absolute
    residual from a local quartic fit over about 0.3 s is scaled to a Gaussian standard
    deviation. Use it on the raw demonstration and pass the result as ``noise`` to
    :func:`analyze_pattern` when analysing a smoothed copy.

    Args:
        t: time stamps, shape (T,), strictly increasing [s].
        y: values, shape (T,) or (T, 1) [m or rad].

    Returns:
        The noise standard deviation [units of y]; 0 for a signal too short to tell.

    Raises:
        DemonstrationError: (a subclass) bad ``t`` or ``y``.
    """
    tu, yu = uniform_grid(*as_series(t, y, caller="estimate_noise"))
    return noise_sigma(yu, float(tu[1] - tu[0]))


def smooth(y: NDArray[np.float64], dt: float, cutoff_hz: float) -> NDArray[np.float64]:
    nyquist = 0.5 / dt
    if cutoff_hz >= 0.9 * nyquist or y.size < 15:
        return y.copy()
    sos = signal.butter(2, cutoff_hz / nyquist, output="sos")
    return np.asarray(signal.sosfiltfilt(sos, y), dtype=float)
