"""Generic one-dimensional synthetic signals with known ground truth, for tests and benchmarks.

Each generator returns a :class:`SyntheticSignal`: the samples, the pattern that generated them
("discrete" or "rhythmic") and, for rhythmic signals, the true mean period, anchor and amplitude.
Recordings are human-like: strokes start from rest, periods jitter by a few percent, amplitudes and
anchors drift slowly, a slow wobble rides on top, and the samples (30 Hz by default) carry
Gaussian noise of ``noise_m`` [m].
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError
from .profiles import jittered_phase, minimum_jerk, smoothstep, time_base

__all__ = [
    "SyntheticSignal",
    "coupled_reach_signal",
    "lift_signal",
    "reach_signal",
    "rhythmic_signal",
    "still_signal",
]


class SyntheticSignal(NamedTuple):
    """A generated one-dimensional signal and its ground truth.

    Attributes:
        t: time stamps, shape (T,) [s].
        y: noisy samples, shape (T,) [m].
        clean: the same signal without noise, shape (T,) [m].
        pattern: "discrete" or "rhythmic".
        case: the generator's name (for reports).
        period: rhythmic only: the mean duration of the whole cycles in the part at full
            amplitude (after the ramp-in), timed between passes of the phase through the anchor,
            both directions pooled [s]; else None.
        anchor: rhythmic only: the mean centre of oscillation over the part at full amplitude
            [m]; else None.
        amplitude: rhythmic only: the nominal half peak-to-peak at mid-recording [m]; else None.
    """

    t: NDArray[np.float64]
    y: NDArray[np.float64]
    clean: NDArray[np.float64]
    pattern: str
    case: str
    period: float | None = None
    anchor: float | None = None
    amplitude: float | None = None


def _check(*, positive: dict[str, float], nonneg: dict[str, float]) -> None:
    """Raise InvalidParameterError unless every ``positive`` value is > 0 and ``nonneg`` >= 0."""
    for name, value in (*positive.items(), *nonneg.items()):
        if not isinstance(value, int | float | np.floating) or not np.isfinite(value):
            raise InvalidParameterError(f"{name} must be a finite number, got {value!r}")
    for name, value in positive.items():
        if value <= 0:
            raise InvalidParameterError(f"{name} must be > 0, got {value!r}")
    for name, value in nonneg.items():
        if value < 0:
            raise InvalidParameterError(f"{name} must be >= 0, got {value!r}")


def _wobble(
    t: NDArray[np.float64], amplitude: float, period: float, rng: np.random.Generator
) -> NDArray[np.float64]:
    """A slow sinusoidal sway of the hand, random phase."""
    return amplitude * np.sin(2.0 * np.pi * t / period + rng.uniform(0.0, 2.0 * np.pi))


def _noisy(
    clean: NDArray[np.float64], noise_m: float, rng: np.random.Generator
) -> NDArray[np.float64]:
    """``clean`` (any shape) plus Gaussian measurement noise of standard deviation ``noise_m``."""
    return clean + noise_m * rng.standard_normal(clean.shape)


def rhythmic_signal(
    *,
    period: float = 1.0,
    cycles: float = 4.0,
    amplitude: float = 0.05,
    anchor: float = 0.2,
    rest: float = 0.5,
    ramp: float = 0.5,
    phase: float = -0.5 * np.pi,
    harmonics: tuple[float, float] = (0.0, 0.0),
    jitter: float = 0.02,
    amplitude_drift: float = 0.03,
    anchor_drift: float = 0.0,
    wobble: float = 0.0,
    wobble_period: float = 6.0,
    rate_hz: float = 30.0,
    noise_m: float = 0.001,
    seed: int | None = None,
) -> SyntheticSignal:
    r"""Strokes that start from rest: :math:`y = g(t) + r(t)\, w(\theta(t) + \varphi)`.

    ``w`` is :math:`\cos` plus the given 2nd and 3rd harmonics, scaled to half peak-to-peak 1;
    :math:`\theta` is a jittered phase (:func:`~toolbox.datasets.profiles.jittered_phase`) that
    starts at ``rest``; the amplitude :math:`r(t)` rises from 0 over ``ramp`` periods (smoothstep)
    and drifts linearly by ``amplitude_drift`` (relative, over the recording); the anchor
    :math:`g(t)` drifts by ``anchor_drift`` [m] over the recording and sways by ``wobble``
    (both fade in over the first period: the signal is still before ``rest``).
    With ``ramp=0`` and ``phase`` = 0 or pi the stroke starts at rest at an extreme.

    Args:
        period: nominal period [s].
        cycles: number of periods after the rest.
        amplitude: half peak-to-peak at mid-recording [m].
        anchor: centre of oscillation at rest, before the drift and sway [m].
        rest: time at rest before the first stroke [s].
        ramp: duration of the amplitude ramp-in [periods].
        phase: phase offset :math:`\varphi` [rad]; -pi/2 starts at the anchor moving up.
        harmonics: relative amplitudes of the 2nd and 3rd harmonic.
        jitter: relative standard deviation of the cycle durations.
        amplitude_drift: relative change of the amplitude over the recording.
        anchor_drift: change of the anchor over the recording [m].
        wobble: amplitude of a slow sway of the anchor [m].
        wobble_period: period of the sway [s].
        rate_hz: sampling rate [Hz].
        noise_m: standard deviation of the measurement noise [m].
        seed: seed of the random generator.

    Returns:
        The :class:`SyntheticSignal` (pattern "rhythmic") with its true period, anchor, amplitude.
    """
    _check(
        positive=dict(period=period, cycles=cycles, rate_hz=rate_hz),
        nonneg=dict(
            amplitude=amplitude,
            rest=rest,
            ramp=ramp,
            jitter=jitter,
            wobble=wobble,
            wobble_period=wobble_period,
            noise_m=noise_m,
        ),
    )
    rng = np.random.default_rng(seed)
    duration = rest + cycles * period
    t = time_base(duration, rate_hz)
    theta, _ = jittered_phase(t, start=rest, period=period, jitter=jitter, rng=rng)
    h2, h3 = harmonics
    psi2, psi3 = rng.uniform(0.0, 2.0 * np.pi, size=2)
    grid = np.linspace(0.0, 2.0 * np.pi, 721)
    norm = 0.5 * float(
        np.ptp(np.cos(grid) + h2 * np.cos(2 * grid + psi2) + h3 * np.cos(3 * grid + psi3))
    )
    x = theta + phase
    wave = (np.cos(x) + h2 * np.cos(2 * x + psi2) + h3 * np.cos(3 * x + psi3)) / norm
    mid = 0.5 * duration
    ramp_s = ramp * period
    envelope = smoothstep((t - rest) / ramp_s) if ramp_s > 0 else np.ones_like(t)
    r = amplitude * (1.0 + amplitude_drift * (t - mid) / duration) * envelope
    # drift and sway fade in over the first period, so that the hand is still at rest before
    fade = smoothstep((t - rest) / period)
    slow = anchor_drift * (t - mid) / duration + _wobble(t, wobble, wobble_period, rng)
    g = anchor + fade * (slow - slow[0])
    clean = g + r * wave
    # true mean period: the mean of the whole cycles in the part at full amplitude, measured
    # between the passes of the phase through the anchor (both directions pooled)
    settled = t >= rest + ramp_s
    x0, x1 = float(x[settled][0]), float(x[-1])
    passes = np.arange(
        np.ceil((x0 - 0.5 * np.pi) / np.pi), np.floor((x1 - 0.5 * np.pi) / np.pi) + 1
    )
    true_period = period
    if passes.size >= 3:
        times = np.interp(0.5 * np.pi + np.pi * passes, x[settled], t[settled])
        true_period = float(times[-1] - times[0]) / (0.5 * (passes.size - 1))
    return SyntheticSignal(
        t,
        _noisy(clean, noise_m, rng),
        clean,
        "rhythmic",
        "rhythmic",
        true_period,
        float(np.mean(g[settled])),
        amplitude,
    )


def reach_signal(
    *,
    start: float = 0.0,
    goal: float = 0.2,
    duration: float = 2.0,
    rest_before: float = 0.5,
    rest_after: float = 0.5,
    wobble: float = 0.0,
    wobble_period: float = 3.0,
    rate_hz: float = 30.0,
    noise_m: float = 0.001,
    seed: int | None = None,
) -> SyntheticSignal:
    """A minimum-jerk point-to-point reach from rest to rest, with an optional slow wobble.

    Args:
        start: start position [m].
        goal: goal position [m].
        duration: duration of the reach [s].
        rest_before: time at rest before it [s].
        rest_after: time at rest after it [s].
        wobble: amplitude of a slow sway [m].
        wobble_period: period of the sway [s].
        rate_hz: sampling rate [Hz].
        noise_m: standard deviation of the noise [m].
        seed: seed of the random generator.

    Returns:
        The :class:`SyntheticSignal` (pattern "discrete").
    """
    _check(
        positive=dict(duration=duration, rate_hz=rate_hz, wobble_period=wobble_period),
        nonneg=dict(rest_before=rest_before, rest_after=rest_after, wobble=wobble, noise_m=noise_m),
    )
    rng = np.random.default_rng(seed)
    t = time_base(rest_before + duration + rest_after, rate_hz)
    clean = start + (goal - start) * minimum_jerk((t - rest_before) / duration)
    clean = clean + _wobble(t, wobble, wobble_period, rng)
    return SyntheticSignal(t, _noisy(clean, noise_m, rng), clean, "discrete", "reach")


def lift_signal(
    *,
    start: float = 0.0,
    peak: float = 0.15,
    goal: float = 0.05,
    up: float = 1.0,
    down: float = 1.0,
    hold: float = 0.3,
    rest_before: float = 0.5,
    rest_after: float = 0.5,
    rate_hz: float = 30.0,
    noise_m: float = 0.001,
    seed: int | None = None,
) -> SyntheticSignal:
    """A point-to-point motion that rises and falls: lift to ``peak``, hold, lower onto ``goal``.

    The height of a box that is picked up and placed higher (on another box) is like this.

    Args:
        start: start height [m].
        peak: highest point [m].
        goal: final height [m].
        up: duration of the lift [s].
        down: duration of the descent [s].
        hold: pause at the top [s].
        rest_before: time at rest before the lift [s].
        rest_after: time at rest after the descent [s].
        rate_hz: sampling rate [Hz].
        noise_m: standard deviation of the noise [m].
        seed: seed of the random generator.

    Returns:
        The :class:`SyntheticSignal` (pattern "discrete").
    """
    _check(
        positive=dict(up=up, down=down, rate_hz=rate_hz),
        nonneg=dict(hold=hold, rest_before=rest_before, rest_after=rest_after, noise_m=noise_m),
    )
    rng = np.random.default_rng(seed)
    t = time_base(rest_before + up + hold + down + rest_after, rate_hz)
    rise = (peak - start) * minimum_jerk((t - rest_before) / up)
    fall = (goal - peak) * minimum_jerk((t - rest_before - up - hold) / down)
    clean = start + rise + fall
    return SyntheticSignal(t, _noisy(clean, noise_m, rng), clean, "discrete", "lift")


def still_signal(
    *,
    duration: float = 6.0,
    position: float = 0.1,
    shift: float = 0.002,
    wobble: float = 0.001,
    wobble_period: float = 2.0,
    rate_hz: float = 30.0,
    noise_m: float = 0.001,
    seed: int | None = None,
) -> SyntheticSignal:
    """A near-still dimension whose motion is mostly noise: a tiny reach and sway.

    A box lifted straight up barely moves sideways; its sideways coordinate looks like this.

    Args:
        duration: length [s].
        position: where it stays [m].
        shift: size of the tiny reach over the recording [m].
        wobble: amplitude of the sway [m].
        wobble_period: period of the sway [s].
        rate_hz: sampling rate [Hz].
        noise_m: standard deviation of the noise [m].
        seed: seed of the random generator.

    Returns:
        The :class:`SyntheticSignal` (pattern "discrete").
    """
    _check(
        positive=dict(duration=duration, rate_hz=rate_hz, wobble_period=wobble_period),
        nonneg=dict(wobble=wobble, noise_m=noise_m),
    )
    rng = np.random.default_rng(seed)
    t = time_base(duration, rate_hz)
    clean = position + shift * minimum_jerk((t - 0.2 * duration) / (0.6 * duration))
    clean = clean + _wobble(t, wobble, wobble_period, rng)
    return SyntheticSignal(t, _noisy(clean, noise_m, rng), clean, "discrete", "still")


def coupled_reach_signal(
    *,
    start: float = 0.1,
    goal: float = 0.45,
    duration: float = 6.0,
    rest_before: float = 0.5,
    rest_after: float = 0.5,
    coupling: float = 0.004,
    period: float = 1.0,
    jitter: float = 0.02,
    rate_hz: float = 30.0,
    noise_m: float = 0.001,
    seed: int | None = None,
) -> SyntheticSignal:
    """A slow reach with a small oscillation at the stroke frequency of another dimension.

    While the eraser wipes up and down, the hand drifts across the board and its sideways position
    picks up a little of the stroke: that dimension is still discrete.

    Args:
        start: start position [m].
        goal: goal position [m].
        duration: duration of the reach [s].
        rest_before: time at rest before it [s].
        rest_after: time at rest after it [s].
        coupling: amplitude of the coupled oscillation [m].
        period: period of the coupled oscillation [s].
        jitter: relative jitter of its cycles.
        rate_hz: sampling rate [Hz].
        noise_m: standard deviation of the noise [m].
        seed: seed of the random generator.

    Returns:
        The :class:`SyntheticSignal` (pattern "discrete").
    """
    _check(
        positive=dict(duration=duration, period=period, rate_hz=rate_hz),
        nonneg=dict(
            rest_before=rest_before,
            rest_after=rest_after,
            coupling=coupling,
            jitter=jitter,
            noise_m=noise_m,
        ),
    )
    rng = np.random.default_rng(seed)
    t = time_base(rest_before + duration + rest_after, rate_hz)
    u = (t - rest_before) / duration
    theta, _ = jittered_phase(t, start=rest_before, period=period, jitter=jitter, rng=rng)
    active = smoothstep(4.0 * u) * smoothstep(4.0 * (1.0 - u))
    clean = start + (goal - start) * minimum_jerk(u) + coupling * active * np.sin(theta)
    return SyntheticSignal(t, _noisy(clean, noise_m, rng), clean, "discrete", "coupled_reach")
