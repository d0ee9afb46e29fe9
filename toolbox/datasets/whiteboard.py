"""Synthetic demonstrations of the whiteboard task (Sec. III-A, Table I), 5 per mode.

The task frame of the board [m]: x to the right, y up, origin at the lower left corner of the
working area; every demonstration stays within x in [0.05, 0.55], y in [0.05, 0.40].

- Mode 1: x moves across the board (discrete) while y wipes up and down (rhythmic).
- Mode 2: x wipes left and right (rhythmic) while y moves down the board (discrete).

The strokes start from rest (a ramp-in of half a period), their periods jitter by about 2 %,
their amplitude drifts by a few percent, the anchor sways slowly, and the discrete dimension
picks up a few millimetres of the stroke (the hand is not a perfect decoupler). The geometry and
timing depend only on (mode, index); ``seed`` draws the measurement noise only.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..demonstration import Demonstration
from ..exceptions import InvalidParameterError
from .signals import _noisy, coupled_reach_signal, rhythmic_signal

__all__ = ["BOARD_X", "BOARD_Y", "whiteboard_demo"]

#: The working area of the board along x and y [m].
BOARD_X = (0.05, 0.55)
BOARD_Y = (0.05, 0.40)


class _Wipe(NamedTuple):
    """One demonstration: the discrete move and the rhythmic stroke."""

    start: float  # discrete dimension: start [m]
    goal: float  # discrete dimension: goal [m]
    anchor: float  # rhythmic dimension: centre of the strokes [m]
    amplitude: float  # rhythmic dimension: half peak-to-peak [m]
    period: float  # [s]
    cycles: float  # number of strokes


#: mode 1: x across (start, goal), y wipes (anchor, amplitude)
_MODE_1 = (
    _Wipe(0.10, 0.45, 0.22, 0.090, 1.20, 6.0),
    _Wipe(0.12, 0.48, 0.24, 0.080, 1.00, 7.0),
    _Wipe(0.08, 0.40, 0.21, 0.100, 1.35, 5.0),
    _Wipe(0.15, 0.50, 0.23, 0.085, 1.10, 6.0),
    _Wipe(0.10, 0.42, 0.25, 0.075, 0.95, 8.0),
)
#: mode 2: y down (start, goal), x wipes (anchor, amplitude)
_MODE_2 = (
    _Wipe(0.35, 0.12, 0.30, 0.120, 1.25, 6.0),
    _Wipe(0.36, 0.10, 0.28, 0.140, 1.40, 5.0),
    _Wipe(0.34, 0.14, 0.32, 0.110, 1.05, 7.0),
    _Wipe(0.37, 0.11, 0.30, 0.130, 1.15, 6.0),
    _Wipe(0.33, 0.10, 0.29, 0.120, 0.90, 8.0),
)
_REST = 0.5  # at rest before the first stroke [s]
_SETTLE = 0.6  # the discrete move ends this long before the recording [s]


def whiteboard_demo(
    mode: int,
    index: int,
    *,
    rate_hz: float = 30.0,
    noise_m: float = 0.001,
    seed: int | None = None,
) -> Demonstration:
    """One synthetic demonstration of wiping the whiteboard.

    Args:
        mode: 1 (x discrete, y rhythmic) or 2 (x rhythmic, y discrete).
        index: which of the five demonstrations of the mode, 0 to 4.
        rate_hz: sampling rate [Hz] (the paper's camera: 30 Hz), in (0, 10000].
        noise_m: standard deviation of the Gaussian measurement noise per coordinate [m], >= 0;
            0 gives the clean path.
        seed: seed of the noise; None uses a fixed seed per (mode, index), so the default
            demonstrations are reproducible.

    Returns:
        A :class:`~toolbox.demonstration.Demonstration` with names ("x", "y") in the board's task
        frame [m], 6-10 s long, with 5 to 8 strokes.

    Raises:
        InvalidParameterError: ``mode``, ``index``, ``rate_hz`` or ``noise_m`` out of range.
    """
    if mode not in (1, 2) or isinstance(mode, bool):
        raise InvalidParameterError(f"mode must be 1 or 2, got {mode!r}")
    if not isinstance(index, int | np.integer) or isinstance(index, bool) or not 0 <= index <= 4:
        raise InvalidParameterError(f"index must be an integer 0 to 4, got {index!r}")
    _check_sampling(rate_hz, noise_m)
    wipe = (_MODE_1 if mode == 1 else _MODE_2)[int(index)]
    geometry_seed = 1000 * mode + int(index)
    stroke = rhythmic_signal(
        period=wipe.period,
        cycles=wipe.cycles,
        amplitude=wipe.amplitude,
        anchor=wipe.anchor,
        rest=_REST,
        ramp=0.5,
        phase=-0.5 * np.pi,
        harmonics=(0.08, 0.03),
        jitter=0.02,
        amplitude_drift=0.04 if index % 2 else -0.04,
        anchor_drift=0.004,
        wobble=0.003,
        wobble_period=5.0,
        rate_hz=rate_hz,
        noise_m=0.0,
        seed=geometry_seed,
    )
    move = coupled_reach_signal(
        start=wipe.start,
        goal=wipe.goal,
        duration=wipe.cycles * wipe.period - _SETTLE,
        rest_before=_REST,
        rest_after=_SETTLE,
        coupling=0.003,
        period=wipe.period,
        jitter=0.02,
        rate_hz=rate_hz,
        noise_m=0.0,
        seed=geometry_seed + 500,
    )
    n = min(stroke.t.size, move.t.size)
    discrete, rhythmic = move.clean[:n], stroke.clean[:n]
    xy = np.column_stack([discrete, rhythmic] if mode == 1 else [rhythmic, discrete])
    rng = np.random.default_rng(geometry_seed if seed is None else seed)
    return Demonstration(stroke.t[:n], _noisy(xy, noise_m, rng), names=("x", "y"))


def _check_sampling(rate_hz: float, noise_m: float) -> None:
    """Validate the sampling arguments shared by the demonstration generators."""
    if not isinstance(rate_hz, int | float | np.floating) or not 0.0 < float(rate_hz) <= 1e4:
        raise InvalidParameterError(f"rate_hz must be a number in (0, 10000] Hz, got {rate_hz!r}")
    if not isinstance(noise_m, int | float | np.floating) or not 0.0 <= float(noise_m) <= 0.1:
        raise InvalidParameterError(f"noise_m must be a number in [0, 0.1] m, got {noise_m!r}")
