"""Validation of model parameters and of the data a model is fitted to."""

from __future__ import annotations

import math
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

__all__ = [
    "MIN_SAMPLES",
    "check_alpha_z",
    "check_factor",
    "check_fit_data",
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


def check_alpha_z(alpha_z: Any) -> float:
    """alpha_z as a float; raises InvalidParameterError unless finite and > 0."""
    if isinstance(alpha_z, bool) or not isinstance(alpha_z, int | float | np.number):
        raise InvalidParameterError(f"alpha_z must be a positive number, got {alpha_z!r}")
    value = float(alpha_z)
    if not math.isfinite(value) or value <= 0:
        raise InvalidParameterError(f"alpha_z must be finite and > 0, got {alpha_z!r}")
    return value


def check_nfs(nfs: Any) -> int:
    """Nfs as an int; raises InvalidParameterError unless an integer >= 2."""
    if isinstance(nfs, bool) or not isinstance(nfs, int | np.integer):
        raise InvalidParameterError(f"nfs must be an integer >= 2, got {nfs!r}")
    if nfs < 2:
        raise InvalidParameterError(f"nfs must be an integer >= 2, got {nfs}")
    return int(nfs)


def check_positive(value: Any, what: str) -> float:
    """A finite, strictly positive float (a duration, a period...)."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{what} must be a positive number, got {value!r}") from None
    if not math.isfinite(out) or out <= 0:
        raise InvalidParameterError(f"{what} must be finite and > 0, got {value!r}")
    return out


def check_factor(value: Any, what: str) -> float:
    """A finite float (a goal, a start, an amplitude factor)."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{what} must be a finite number, got {value!r}") from None
    if not math.isfinite(out):
        raise InvalidParameterError(f"{what} must be finite, got {value!r}")
    return out


def check_substeps(substeps: Any) -> int | None:
    """None (automatic) or an integer >= 1."""
    if substeps is None:
        return None
    if isinstance(substeps, bool) or not isinstance(substeps, int | np.integer) or substeps < 1:
        raise InvalidParameterError(f"substeps must be None or an integer >= 1, got {substeps!r}")
    return int(substeps)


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
