"""Validation of model parameters and of the data a model is fitted to."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..demonstration.validation import as_signal, as_time
from ..exceptions import (
    ConstantSignalError,
    InvalidParameterError,
    NotFittedError,
    ShapeMismatchError,
)
from ..validation import check_count, check_number

__all__ = [
    "MIN_SAMPLES",
    "check_alpha_z",
    "check_factor",
    "check_fit_data",
    "check_goal_tolerance",
    "check_grid_size",
    "check_nfs",
    "check_positive",
    "check_substeps",
    "require_fitted",
]

#: Fewest samples a DMP can be fitted to (second-order derivatives at both ends need 3, and a
#: forcing term needs a few more to be determined at all).
MIN_SAMPLES = 5
#: A signal whose peak-to-peak is below this (relative to ``max(1, |y|)``) is constant.
CONSTANT_RTOL = 1e-12
#: Accepted spring gains: far beyond the paper's search range [0.01, 50], short of overflow.
MIN_ALPHA_Z, MAX_ALPHA_Z = 1e-4, 1e4
#: Most basis functions (the paper's search goes to 200).
MAX_NFS = 10_000
#: Accepted durations and periods [s]: a millisecond to 11 days.
MIN_SECONDS, MAX_SECONDS = 1e-3, 1e6
#: Largest magnitude of a goal, a start, an anchor or a factor, and of a positive parameter.
MAX_MAGNITUDE = 1e9
#: Parameters checked by :func:`check_positive` whose range is narrower, by name.
POSITIVE_RANGES = {"duration": (MIN_SECONDS, MAX_SECONDS), "period": (MIN_SECONDS, MAX_SECONDS)}


def check_alpha_z(alpha_z: Any) -> float:
    """alpha_z as a float; raises InvalidParameterError unless in [MIN_ALPHA_Z, MAX_ALPHA_Z]."""
    return check_number(alpha_z, "alpha_z", lo=MIN_ALPHA_Z, hi=MAX_ALPHA_Z)


def check_goal_tolerance(goal_tolerance: Any) -> float:
    """``goal_tolerance`` of a discrete DMP; raises InvalidParameterError unless in [0, 1)."""
    tol = check_factor(goal_tolerance, "goal_tolerance")
    if not 0.0 <= tol < 1.0:
        raise InvalidParameterError(f"goal_tolerance must lie in [0, 1), got {goal_tolerance!r}")
    return tol


def check_nfs(nfs: Any) -> int:
    """Nfs as an int; raises InvalidParameterError unless an integer in [2, MAX_NFS]."""
    return check_count(nfs, "nfs", minimum=2, maximum=MAX_NFS)


def check_positive(value: Any, what: str) -> float:
    """A finite, strictly positive float of at most :data:`MAX_MAGNITUDE` (a ridge, a period...).

    A ``duration`` or a ``period`` must lie in [:data:`MIN_SECONDS`, :data:`MAX_SECONDS`] s.
    """
    low, high = POSITIVE_RANGES.get(what, (0.0, MAX_MAGNITUDE))
    return check_number(value, what, lo=low, hi=high, open_lo=low == 0.0)


def check_factor(value: Any, what: str) -> float:
    """A finite float of magnitude at most :data:`MAX_MAGNITUDE` (a goal, a start, a factor)."""
    return check_number(value, what, lo=-MAX_MAGNITUDE, hi=MAX_MAGNITUDE)


def check_substeps(substeps: Any) -> int | None:
    """None (automatic) or an integer >= 1."""
    return None if substeps is None else check_count(substeps, "substeps (None or)", minimum=1)


#: Most points of an integration grid (samples times substeps): 8 MB per array, 33 min at 2 ms.
MAX_GRID_POINTS = 1_000_000


def check_grid_size(t: NDArray[np.float64], substeps: int) -> int:
    """The number of integration points ``(T - 1) * substeps + 1``, if at most the bound.

    Args:
        t: the sample times, shape (T,) [s].
        substeps: integration steps per sample interval.

    Raises:
        InvalidParameterError: more than :data:`MAX_GRID_POINTS` points; the message says when
            the time stamps look like milliseconds (steps of a second or more over many minutes).
    """
    n = (t.size - 1) * substeps + 1
    if n <= MAX_GRID_POINTS:
        return n
    steps = np.diff(t)
    median = float(np.median(steps)) if steps.size else 0.0
    duration = float(t[-1] - t[0]) if t.size else 0.0
    hint = ""
    if median >= 0.5 and duration >= 600.0:
        hint = (
            f" The time stamps look like milliseconds (median step {median:g}, duration "
            f"{duration:g}): give t in seconds (divide by 1000)."
        )
    raise InvalidParameterError(
        f"the rollout needs {n} integration points ({t.size} samples over {duration:g} s, "
        f"{substeps} substeps each); at most {MAX_GRID_POINTS} are computed.{hint}"
    )


def check_fit_data(t: ArrayLike, y: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Validate one dimension of a demonstration.

    Returns:
        ``t`` and ``y`` as float arrays of shape (T,).

    Raises:
        DemonstrationError: (subclasses) NaN/inf, fewer than :data:`MIN_SAMPLES` samples, time not
            strictly increasing, shapes that disagree, a constant signal.
    """
    tt = as_time(t, min_samples=MIN_SAMPLES)
    yy = as_signal(y, tt.size, what="y")
    if yy.shape[1] != 1:
        raise ShapeMismatchError(
            f"a DMP models one dimension: y must have shape (T,) or (T, 1), got {yy.shape}; "
            "fit one model per column"
        )
    col = yy[:, 0]
    if np.ptp(col) <= CONSTANT_RTOL * max(1.0, float(np.max(np.abs(col)))):
        raise ConstantSignalError(
            f"y is constant (peak-to-peak {np.ptp(col):g}); a DMP needs a moving signal"
        )
    return tt, col


def require_fitted(model: Any) -> None:
    """Raise NotFittedError if ``fit`` has not been called on ``model``."""
    if getattr(model, "weights_", None) is None:
        raise NotFittedError(f"this {type(model).__name__} is not fitted yet; call fit(t, y) first")
