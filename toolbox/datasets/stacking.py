"""Synthetic demonstrations of the box-stacking task (Sec. III-B, Table III), 8 in all.

One box (a 5 cm cube) is moved from a start on the table onto another box at the goal. The
coordinates are those of the moved box's centre in the table frame [m]: x and y on the table
top, z up from it. The box starts at z = 0.025 (on the table) and ends at z = 0.075 (on the
other box: one box height higher). x and y follow minimum-jerk reaches; z lifts, carries the
box over at a clearance height and lowers it onto the other box. All three are discrete.

The hand sways by about a millimetre and the samples carry ``noise_m`` of noise. The geometry and
timing depend only on ``index``; ``seed`` draws the noise only.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..demonstration import Demonstration
from ..exceptions import InvalidParameterError
from .profiles import minimum_jerk, time_base
from .signals import _noisy
from .whiteboard import _check_sampling

__all__ = ["BOX_SIZE", "stacking_demo"]

#: Edge of the cubic boxes [m].
BOX_SIZE = 0.05


class _Move(NamedTuple):
    """One demonstration: start and goal on the table, clearance height, transport time."""

    x0: float
    y0: float
    x1: float
    y1: float
    peak: float  # highest z of the box centre [m]
    transport: float  # duration of the x, y reach [s]


_MOVES = (
    _Move(-0.15, -0.10, 0.10, 0.12, 0.16, 2.0),
    _Move(0.12, -0.15, -0.10, 0.08, 0.15, 1.8),
    _Move(-0.18, 0.15, 0.15, -0.05, 0.18, 2.4),
    _Move(0.05, 0.18, -0.15, -0.12, 0.17, 2.2),
    _Move(-0.05, -0.18, 0.18, 0.10, 0.15, 2.1),
    _Move(0.18, 0.05, -0.12, 0.15, 0.16, 1.9),
    _Move(-0.12, 0.00, 0.16, -0.16, 0.17, 2.3),
    _Move(0.02, -0.15, 0.03, 0.15, 0.16, 2.0),  # x barely moves: a near-still dimension
)
_REST = 0.5  # at rest before and after [s]
_LIFT = 0.8  # duration of the lift and of the descent [s]
_LEAD = 0.4  # the reach starts this long after the lift starts, ends this long before landing [s]


def stacking_demo(
    index: int,
    *,
    rate_hz: float = 30.0,
    noise_m: float = 0.001,
    seed: int | None = None,
) -> Demonstration:
    """One synthetic demonstration of putting a box onto another.

    Args:
        index: which of the eight demonstrations, 0 to 7 (different start and goal positions,
            within x, y in [-0.2, 0.2]).
        rate_hz: sampling rate [Hz], in (0, 10000].
        noise_m: standard deviation of the Gaussian noise per coordinate [m], >= 0 (0: clean).
        seed: seed of the noise; None uses a fixed seed per index.

    Returns:
        A :class:`~toolbox.demonstration.Demonstration` with names ("x", "y", "z") [m], about
        3.5-4 s long: at rest, lift, carry, lower onto the other box, at rest.

    Raises:
        InvalidParameterError: ``index``, ``rate_hz`` or ``noise_m`` out of range.
    """
    if not isinstance(index, int | np.integer) or isinstance(index, bool) or not 0 <= index <= 7:
        raise InvalidParameterError(f"index must be an integer 0 to 7, got {index!r}")
    _check_sampling(rate_hz, noise_m)
    mv = _MOVES[int(index)]
    reach_start = _REST + _LEAD
    reach_end = reach_start + mv.transport
    land = reach_end + _LEAD  # the box touches down at this time
    t = time_base(land + _REST, rate_hz)
    u = minimum_jerk((t - reach_start) / mv.transport)
    rng_geo = np.random.default_rng(2000 + int(index))
    sway = [
        0.001 * np.sin(2.0 * np.pi * t / rng_geo.uniform(2.0, 4.0) + rng_geo.uniform(0, 2 * np.pi))
        for _ in range(3)
    ]
    z_start, z_goal = 0.5 * BOX_SIZE, 1.5 * BOX_SIZE
    up = minimum_jerk((t - _REST) / _LIFT)
    down = minimum_jerk((t - (land - _LIFT)) / _LIFT)
    air = up * (1.0 - down)  # the hand sways only while the box is in the air
    x = mv.x0 + (mv.x1 - mv.x0) * u + sway[0] * air
    y = mv.y0 + (mv.y1 - mv.y0) * u + sway[1] * air
    z = z_start + (mv.peak - z_start) * up + (z_goal - mv.peak) * down + sway[2] * air
    xyz = np.column_stack([x, y, z])
    rng = np.random.default_rng(2000 + int(index) if seed is None else seed)
    return Demonstration(t, _noisy(xyz, noise_m, rng), names=("x", "y", "z"))
