"""Shared helpers for the robot tests (no tests here): cached robots and short Cartesian paths."""

from __future__ import annotations

import functools

import numpy as np

from toolbox.robot import Robot


@functools.cache
def robot(name: str = "ur5", task_frame: str | None = "whiteboard") -> Robot:
    return Robot.for_task(name, task_frame)


def board_path(
    duration: float = 2.0, rate: float = 500.0, depth: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """A wiping stroke on the whiteboard: x across, y up and down [m], z = -depth."""
    t = np.arange(round(duration * rate) + 1) / rate
    x = 0.3 + 0.15 * np.sin(2 * np.pi * t / duration)
    y = 0.2 + 0.08 * np.sin(2 * np.pi * t / (duration / 2))
    return t, np.column_stack([x, y, np.full_like(t, -depth)])
