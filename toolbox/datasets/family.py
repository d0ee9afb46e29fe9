"""Seeded families of synthetic signals spanning the cases a pattern analyser must get right.

The cases (each a generator of :mod:`toolbox.datasets.signals` with randomised parameters):

==================  ========  ==============================================================
case                pattern   what it is
==================  ========  ==============================================================
``rhythmic``        rhythmic  strokes from rest: jitter, amplitude drift, harmonics, ramp-in
``rhythmic_drift``  rhythmic  the same with a drifting, swaying anchor
``reach``           discrete  minimum-jerk reach between rests, slow wobble
``lift``            discrete  rise and fall: lift, hold, lower onto a different height
``still``           discrete  near-still: a tiny reach and sway buried in the noise
``coupled_reach``   discrete  slow reach with a small oscillation from another dimension
==================  ========  ==============================================================

A rhythmic signal shows at least :data:`MIN_CYCLES` (4) periods at full amplitude after its
ramp-in: the whole cycles a rhythmic demonstration must show to be called rhythmic by
:func:`~toolbox.analysis.analyze_pattern` (a single stroke that wiggles shows up to three).
Before, the families started at 2.2 periods; ``min_cycles=2.2`` gives them back.
"""

from __future__ import annotations

import numpy as np

from ..exceptions import InvalidParameterError
from .signals import (
    SyntheticSignal,
    coupled_reach_signal,
    lift_signal,
    reach_signal,
    rhythmic_signal,
    still_signal,
)

__all__ = ["CASES", "pattern_family", "rhythmic_family"]

#: The case names of :func:`pattern_family`, in the order they cycle.
CASES: tuple[str, ...] = ("rhythmic", "reach", "rhythmic_drift", "lift", "still", "coupled_reach")
#: Fewest periods at full amplitude (after the ramp-in) of a rhythmic signal, by default.
MIN_CYCLES = 4.0


def _rhythmic(
    rng: np.random.Generator,
    *,
    drift: bool,
    rate_hz: float,
    noise_m: float,
    min_cycles: float,
    max_jitter: float = 0.03,
) -> SyntheticSignal:
    period = rng.uniform(0.6, 2.0)
    amplitude = rng.uniform(0.02, 0.15)
    ramp = rng.choice([0.0, rng.uniform(0.2, 0.75)])
    phase = rng.choice([0.0, np.pi]) if ramp == 0.0 else rng.uniform(0.0, 2.0 * np.pi)
    sig = rhythmic_signal(
        period=period,
        cycles=float(ramp) + rng.uniform(min_cycles, 8.0),
        amplitude=amplitude,
        anchor=rng.uniform(-0.3, 0.3),
        rest=rng.uniform(0.0, 1.0),
        ramp=float(ramp),
        phase=float(phase),
        harmonics=(rng.uniform(0.0, 0.25), rng.uniform(0.0, 0.1)),
        jitter=rng.uniform(0.0, max_jitter),
        amplitude_drift=rng.uniform(-0.05, 0.05),
        anchor_drift=rng.uniform(-0.3, 0.3) * amplitude if drift else 0.0,
        wobble=rng.uniform(0.0, 0.1) * amplitude if drift else 0.0,
        wobble_period=rng.uniform(4.0, 8.0),
        rate_hz=rate_hz,
        noise_m=noise_m,
        seed=int(rng.integers(2**31)),
    )
    return sig._replace(case="rhythmic_drift" if drift else "rhythmic")


def _one(
    rng: np.random.Generator, case: str, rate_hz: float, noise_m: float, min_cycles: float
) -> SyntheticSignal:
    seed = int(rng.integers(2**31))
    if case in ("rhythmic", "rhythmic_drift"):
        return _rhythmic(
            rng,
            drift=case == "rhythmic_drift",
            rate_hz=rate_hz,
            noise_m=noise_m,
            min_cycles=min_cycles,
        )
    if case == "reach":
        start = rng.uniform(-0.3, 0.3)
        return reach_signal(
            start=start,
            goal=start + rng.choice([-1.0, 1.0]) * rng.uniform(0.03, 0.4),
            duration=rng.uniform(0.8, 4.0),
            rest_before=rng.uniform(0.0, 1.5),
            rest_after=rng.uniform(0.0, 1.5),
            wobble=rng.uniform(0.0, 0.003),
            wobble_period=rng.uniform(1.5, 5.0),
            rate_hz=rate_hz,
            noise_m=noise_m,
            seed=seed,
        )
    if case == "lift":
        start = rng.uniform(0.0, 0.1)
        peak = start + rng.uniform(0.08, 0.25)
        return lift_signal(
            start=start,
            peak=peak,
            goal=start + rng.uniform(-0.02, 0.6) * (peak - start),
            up=rng.uniform(0.6, 2.0),
            down=rng.uniform(0.6, 2.0),
            hold=rng.uniform(0.0, 1.0),
            rest_before=rng.uniform(0.0, 1.0),
            rest_after=rng.uniform(0.0, 1.0),
            rate_hz=rate_hz,
            noise_m=noise_m,
            seed=seed,
        )
    if case == "still":
        return still_signal(
            duration=rng.uniform(3.0, 10.0),
            position=rng.uniform(-0.3, 0.3),
            shift=rng.choice([-1.0, 1.0]) * rng.uniform(0.0, 0.004),
            wobble=rng.uniform(0.0, 0.002),
            wobble_period=rng.uniform(0.8, 4.0),
            rate_hz=rate_hz,
            noise_m=noise_m,
            seed=seed,
        )
    if case == "coupled_reach":
        start = rng.uniform(-0.3, 0.3)
        return coupled_reach_signal(
            start=start,
            goal=start + rng.choice([-1.0, 1.0]) * rng.uniform(0.1, 0.4),
            duration=rng.uniform(4.0, 9.0),
            rest_before=rng.uniform(0.0, 1.0),
            rest_after=rng.uniform(0.0, 1.0),
            coupling=rng.uniform(0.001, 0.006),
            period=rng.uniform(0.6, 1.5),
            rate_hz=rate_hz,
            noise_m=noise_m,
            seed=seed,
        )
    raise InvalidParameterError(f"unknown case {case!r}; known: {', '.join(CASES)}")


def pattern_family(
    n: int,
    *,
    seed: int = 0,
    rate_hz: float = 30.0,
    noise_m: float = 0.001,
    min_cycles: float = MIN_CYCLES,
) -> list[SyntheticSignal]:
    """``n`` signals cycling through :data:`CASES`, with randomised parameters.

    Args:
        n: number of signals.
        seed: seed of the random generator (same seed, same signals).
        rate_hz: sampling rate [Hz].
        noise_m: standard deviation of the noise [m].
        min_cycles: fewest periods of the rhythmic cases after the ramp-in (at full
            amplitude), < 8; each draws its number uniformly from [min_cycles, 8).

    Returns:
        The signals; ``.pattern`` holds the true label and ``.case`` the generator.

    Raises:
        InvalidParameterError: ``n`` negative or not an integer, ``min_cycles`` outside (0, 8).
    """
    if not isinstance(n, int | np.integer) or n < 0:
        raise InvalidParameterError(f"n must be a non-negative integer, got {n!r}")
    _check_min_cycles(min_cycles)
    rng = np.random.default_rng(seed)
    return [_one(rng, CASES[i % len(CASES)], rate_hz, noise_m, min_cycles) for i in range(n)]


def _check_min_cycles(min_cycles: float) -> None:
    """Raise InvalidParameterError unless ``min_cycles`` is a number of periods in (0, 8)."""
    ok = isinstance(min_cycles, int | float | np.floating) and 0.0 < float(min_cycles) < 8.0
    if not ok:
        raise InvalidParameterError(
            f"min_cycles must be a number of periods in (0, 8), got {min_cycles!r}"
        )


def rhythmic_family(
    n: int,
    *,
    seed: int = 0,
    rate_hz: float = 30.0,
    noise_m: float = 0.001,
    min_cycles: float = MIN_CYCLES,
    max_jitter: float = 0.03,
) -> list[SyntheticSignal]:
    """``n`` rhythmic signals (half with a drifting anchor), randomised like :func:`pattern_family`.

    Args:
        n: number of signals.
        seed: seed of the random generator.
        rate_hz: sampling rate [Hz].
        noise_m: standard deviation of the noise [m].
        min_cycles: fewest periods after the ramp-in (at full amplitude), < 8.
        max_jitter: the jitter (relative standard deviation of the cycle durations) is drawn
            uniformly from [0, max_jitter].

    Returns:
        The signals, each with its true mean ``period``.

    Raises:
        InvalidParameterError: ``min_cycles`` outside (0, 8).
    """
    _check_min_cycles(min_cycles)
    rng = np.random.default_rng(seed)
    return [
        _rhythmic(
            rng,
            drift=bool(i % 2),
            rate_hz=rate_hz,
            noise_m=noise_m,
            min_cycles=min_cycles,
            max_jitter=max_jitter,
        )
        for i in range(n)
    ]
