"""Shared assertion helpers (one place for tolerances and their messages)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def assert_close(
    actual: ArrayLike, desired: ArrayLike, *, rtol: float = 0.0, atol: float = 0.0, what: str = ""
) -> None:
    """Assert |actual - desired| <= atol + rtol |desired| elementwise; report the worst entry."""
    a, d = np.asarray(actual, dtype=float), np.asarray(desired, dtype=float)
    assert a.shape == d.shape, f"{what}: shapes differ, {a.shape} vs {d.shape}"
    err = np.abs(a - d)
    bound = atol + rtol * np.abs(d)
    if not np.all(err <= bound):
        k = int(np.argmax(err - bound))
        raise AssertionError(
            f"{what}: worst |diff| {err.flat[k]:.3g} > bound {bound.flat[k]:.3g} at flat index {k} "
            f"(actual {a.flat[k]:.10g}, desired {d.flat[k]:.10g}); max |diff| {err.max():.3g}"
        )


def rel_rmse(actual: ArrayLike, desired: ArrayLike) -> float:
    """RMSE of actual vs desired, relative to the peak-to-peak range of desired."""
    a, d = np.asarray(actual, dtype=float).ravel(), np.asarray(desired, dtype=float).ravel()
    return float(np.sqrt(np.mean((a - d) ** 2)) / np.ptp(d))


# --- demonstrations -----------------------------------------------------------------------------
def discrete_demo(n: int = 1001, duration: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """A smooth point-to-point movement from 0.1 to 0.5 with a bump, starting and ending at rest."""
    t = np.linspace(0.0, duration, n)
    u = t / duration
    ramp = u**3 * (10 - 15 * u + 6 * u**2)  # minimum-jerk profile
    y = 0.1 + 0.4 * ramp + 0.08 * np.sin(np.pi * u) ** 2 * np.sin(2 * np.pi * u)
    return t, y


def wipe_demo(n: int = 1001, duration: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """A wipe that returns exactly to its start (start == goal)."""
    t = np.linspace(0.0, duration, n)
    u = t / duration
    return t, 0.2 + 0.3 * np.sin(np.pi * u) ** 2 + 0.05 * np.sin(2 * np.pi * u) * np.sin(np.pi * u)


def rhythmic_demo(
    n: int = 2001, duration: float = 2.0, period: float = 0.5
) -> tuple[np.ndarray, np.ndarray]:
    """Two harmonics about an anchor of 0.3 (4 periods)."""
    t = np.linspace(0.0, duration, n)
    w = 2 * np.pi / period
    return t, 0.3 + 0.2 * np.sin(w * t) + 0.05 * np.sin(2 * w * t + 0.4)
