"""Coverage of a rectangle on a surface by a tool's footprint (the eraser on the whiteboard)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidParameterError

if TYPE_CHECKING:
    from .check import CheckReport
    from .model import Robot

__all__ = ["coverage", "coverage_mask", "wiped_fraction"]


def coverage_mask(
    rectangle: Sequence[float],
    positions: ArrayLike,
    angles: ArrayLike,
    footprint: Sequence[float],
    *,
    touching: ArrayLike | None = None,
    resolution: float = 0.002,
) -> NDArray[np.bool_]:
    """Which cells of a rectangle the footprint swept over, on a grid of ``resolution``.

    Args:
        rectangle: ``(x_min, y_min, x_max, y_max)`` in surface coordinates (whiteboard frame) [m].
        positions: footprint centres (N, 2) or (N, 3) in the same frame (z ignored) [m].
        angles: footprint rotation about the surface normal (N,) [rad]: the angle of the footprint's
            first axis from the x axis.
        footprint: ``(length, width)`` of the rectangular footprint, along its first and second
            axis [m] (the eraser's ``size[:2]``).
        touching: (N,) mask of the samples in contact; others do not wipe. Default: all.
        resolution: grid cell size [m]; a cell counts when its centre lies inside a footprint.

    Returns:
        Boolean grid (ny, nx), rows along y.
    """
    x0, y0, x1, y1 = (float(v) for v in rectangle)
    if not (x1 > x0 and y1 > y0) or not resolution > 0:
        raise InvalidParameterError(
            "rectangle must be (x_min, y_min, x_max, y_max) with max > min and resolution > 0, "
            f"got {rectangle}"
        )
    P = np.asarray(positions, dtype=float)
    if P.ndim != 2 or P.shape[1] not in (2, 3):
        raise InvalidParameterError(f"positions must have shape (N, 2) or (N, 3), got {P.shape}")
    a = np.broadcast_to(np.asarray(angles, dtype=float), (P.shape[0],))
    keep = np.ones(P.shape[0], bool) if touching is None else np.asarray(touching, dtype=bool)
    if keep.shape != (P.shape[0],):
        raise InvalidParameterError(f"touching must have shape ({P.shape[0]},), got {keep.shape}")
    half = np.asarray(footprint, dtype=float)[:2] / 2.0
    if not np.all(half > 0):
        raise InvalidParameterError(f"footprint must be two positive lengths, got {footprint}")
    nx, ny = max(1, round((x1 - x0) / resolution)), max(1, round((y1 - y0) / resolution))
    xs = x0 + (np.arange(nx) + 0.5) * (x1 - x0) / nx
    ys = y0 + (np.arange(ny) + 0.5) * (y1 - y0) / ny
    covered = np.zeros((ny, nx), dtype=bool)
    # samples closer than a quarter cell and a milliradian apart sweep the same cells: skip them
    key = np.column_stack([np.round(P[keep, :2] / (resolution / 4)), np.round(a[keep] / 1e-3)])
    _, first = np.unique(key, axis=0, return_index=True)
    reach = float(np.hypot(*half))
    for (px, py), ang in zip(P[keep, :2][first], a[keep][first], strict=True):
        ix = np.flatnonzero(np.abs(xs - px) <= reach)
        iy = np.flatnonzero(np.abs(ys - py) <= reach)
        if ix.size == 0 or iy.size == 0:
            continue
        dx, dy = xs[ix][None, :] - px, ys[iy][:, None] - py
        c, s = np.cos(ang), np.sin(ang)
        inside = (np.abs(c * dx + s * dy) <= half[0]) & (np.abs(-s * dx + c * dy) <= half[1])
        covered[np.ix_(iy, ix)] |= inside
    return covered


def coverage(
    rectangle: Sequence[float],
    positions: ArrayLike,
    angles: ArrayLike,
    footprint: Sequence[float],
    *,
    touching: ArrayLike | None = None,
    resolution: float = 0.002,
) -> float:
    """Fraction in [0, 1] of ``rectangle`` that the footprint covered; see :func:`coverage_mask`."""
    return float(
        coverage_mask(
            rectangle, positions, angles, footprint, touching=touching, resolution=resolution
        ).mean()
    )


def wiped_fraction(
    report: CheckReport,
    robot: Robot,
    rectangle: Sequence[float],
    *,
    task_frame: str = "whiteboard",
    resolution: float = 0.002,
) -> float:
    """Fraction of ``rectangle`` (task-frame x, y [m]) the robot's tool wiped in a MuJoCo check.

    Uses the simulated tool face poses and the ``touching`` flags of ``report`` and the tool's
    footprint ``size[:2]`` (the eraser's 12 x 6 cm); the footprint's angle is that of the tool's x
    axis in the surface plane.

    Raises:
        InvalidParameterError: the robot has no tool (nothing to wipe with).
    """
    if robot.tool is None:
        raise InvalidParameterError("the robot has no tool mounted; load it with Robot.for_task")
    P, R = robot.to_task_frame(task_frame, report.tool_positions, report.tool_rotations)
    assert R is not None  # rotations were given
    angles = np.arctan2(R[:, 1, 0], R[:, 0, 0])
    return coverage(
        rectangle, P, angles, robot.tool.size[:2], touching=report.touching, resolution=resolution
    )
