"""Building blocks of human-like synthetic motion: minimum-jerk profiles, ramps, jittered phase.

All functions are pure NumPy and deterministic; the randomness of the generators that use them
comes from a :class:`numpy.random.Generator` made from a ``seed``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import PchipInterpolator

__all__ = ["jittered_phase", "minimum_jerk", "smoothstep", "time_base"]


def time_base(duration: float, rate_hz: float) -> NDArray[np.float64]:
    """Sample times ``0, 1/rate_hz, ...`` up to and including ``duration`` (within half a step).

    Args:
        duration: length of the recording [s].
        rate_hz: sampling rate [Hz].

    Returns:
        Time stamps, shape (T,) [s].
    """
    n = int(np.floor(duration * rate_hz + 0.5)) + 1
    return np.arange(n, dtype=float) / rate_hz


def minimum_jerk(u: NDArray[np.float64]) -> NDArray[np.float64]:
    """The minimum-jerk position profile 10 u^3 - 15 u^4 + 6 u^5, clipped to u in [0, 1].

    Args:
        u: normalised time, any shape (values outside [0, 1] are clipped: rest before and after).

    Returns:
        Progress from 0 to 1, same shape as ``u``; zero velocity and acceleration at both ends.
    """
    v = np.clip(u, 0.0, 1.0)
    return np.asarray(v**3 * (10.0 - 15.0 * v + 6.0 * v * v), dtype=float)


def smoothstep(u: NDArray[np.float64]) -> NDArray[np.float64]:
    """The C1 ramp 3 u^2 - 2 u^3 from 0 to 1, clipped to u in [0, 1]: an envelope starting at rest.

    Args:
        u: normalised time, any shape.

    Returns:
        The ramp, same shape as ``u``.
    """
    v = np.clip(u, 0.0, 1.0)
    return np.asarray(v * v * (3.0 - 2.0 * v), dtype=float)


def jittered_phase(
    t: NDArray[np.float64],
    *,
    start: float,
    period: float,
    jitter: float,
    rng: np.random.Generator,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """A smooth phase whose cycles last ``period * (1 + jitter * N(0, 1))`` each.

    The phase is 0 up to ``start``, then passes 2 pi k at the cycle edges and is interpolated
    between them by a monotone cubic (PCHIP), so it is C1 and strictly increasing after ``start``.

    Args:
        t: time stamps, shape (T,) [s].
        start: time the oscillation starts [s].
        period: nominal period [s].
        jitter: relative standard deviation of the cycle durations (clipped to +-3 sigma).
        rng: the random generator.

    Returns:
        ``(theta, edges)``: the phase, shape (T,) [rad], and the cycle edge times [s] (the first is
        ``start``; they extend past the end of ``t``).
    """
    span = max(float(t[-1]) - start, 0.0)
    n_cycles = int(np.ceil(span / (period * 0.8))) + 2
    noise = np.clip(rng.standard_normal(n_cycles), -3.0, 3.0)
    durations = period * (1.0 + jitter * noise)
    edges = start + np.concatenate(([0.0], np.cumsum(durations)))
    phase_at_edges = 2.0 * np.pi * np.arange(edges.size)
    theta = PchipInterpolator(edges, phase_at_edges, extrapolate=True)(np.maximum(t, start))
    theta = np.where(t < start, 0.0, theta)
    return np.asarray(theta, dtype=float), edges
