"""Checks shared by every stage that accepts time series from a user."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import (
    NamesMismatchError,
    NonFiniteError,
    ShapeMismatchError,
    TimeNotIncreasingError,
    TooFewSamplesError,
)

__all__ = ["as_signal", "as_time", "check_names"]


def _as_float_array(value: ArrayLike, what: str) -> NDArray[np.float64]:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ShapeMismatchError(f"{what} must be numeric: {exc}") from exc
    if not np.all(np.isfinite(arr)):
        bad = int(np.size(arr) - np.count_nonzero(np.isfinite(arr)))
        raise NonFiniteError(f"{what} holds {bad} NaN or infinite value(s); all must be finite")
    return arr


def as_time(t: ArrayLike, *, min_samples: int = 2) -> NDArray[np.float64]:
    """Validate a time base.

    Args:
        t: time stamps, shape (T,) [s].
        min_samples: the fewest samples accepted.

    Returns:
        ``t`` as a float array of shape (T,).

    Raises:
        ShapeMismatchError: ``t`` is not one-dimensional.
        NonFiniteError: NaN or inf in ``t``.
        TooFewSamplesError: fewer than ``min_samples`` samples.
        TimeNotIncreasingError: the stamps do not strictly increase.
    """
    arr = _as_float_array(t, "time t")
    if arr.ndim != 1:
        raise ShapeMismatchError(f"time t must have shape (T,), got {arr.shape}")
    if arr.size < min_samples:
        raise TooFewSamplesError(f"need at least {min_samples} samples, got {arr.size}")
    steps = np.diff(arr)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        if steps[k] == 0:
            raise TimeNotIncreasingError(
                f"time stamps repeat: t[{k}] = t[{k + 1}] = {arr[k]:g} s; each stamp must be "
                "given once: merge such samples (toolbox.demonstration.merge_repeated_stamps "
                "averages them; Demonstration.from_csv does it when reading a file)"
            )
        raise TimeNotIncreasingError(
            f"time must increase strictly; t[{k + 1}] = {arr[k + 1]:g} s follows "
            f"t[{k}] = {arr[k]:g} s"
        )
    _check_time_range(arr, steps)
    return arr


#: Largest accepted time stamp magnitude [s] (Unix time stamps are about 1.8e9 s).
MAX_TIME_S = 1e10
#: Shortest accepted time step [s]: 1 MHz sampling, beyond any motion recording.
MIN_STEP_S = 1e-6


def _check_time_range(t: NDArray[np.float64], steps: NDArray[np.float64]) -> None:
    """Refuse time stamps whose magnitude or steps no derivative can use (1e308 s, 1e-300 s)."""
    if t.size and float(np.max(np.abs(t))) > MAX_TIME_S:
        raise TimeNotIncreasingError(
            f"time stamps must lie within +-{MAX_TIME_S:g} s, got {float(np.max(np.abs(t))):g} s; "
            "are they in seconds?"
        )
    if steps.size and float(steps.min()) < MIN_STEP_S:
        raise TimeNotIncreasingError(
            f"time steps must be at least {MIN_STEP_S:g} s (1 MHz sampling), got "
            f"{float(steps.min()):g} s; are the time stamps in seconds?"
        )


def as_signal(y: ArrayLike, n_samples: int, *, what: str = "Y") -> NDArray[np.float64]:
    """Validate a signal against a time base of ``n_samples`` samples.

    Args:
        y: values, shape (T,) or (T, D).
        n_samples: T, the length of the time base.
        what: the argument's name, for messages.

    Returns:
        The values as a float array of shape (T, D).
    """
    arr = _as_float_array(y, what)
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2:
        raise ShapeMismatchError(f"{what} must have shape (T,) or (T, D), got {arr.shape}")
    if arr.shape[0] != n_samples:
        raise ShapeMismatchError(
            f"{what} has {arr.shape[0]} samples but the time base t has {n_samples}; "
            "they must agree (time-major arrays: (T,) or (T, D))"
        )
    if arr.shape[1] == 0:
        raise ShapeMismatchError(f"{what} has no dimensions (shape {arr.shape})")
    return arr


#: Longest accepted dimension name [characters].
MAX_NAME_LENGTH = 200


def check_names(names: Sequence[str] | None, n_dims: int) -> tuple[str, ...]:
    """Validate dimension names, or make the defaults ``y0, y1, ...``.

    Raises:
        NamesMismatchError: wrong count, empty, duplicated or non-string names.
    """
    if names is None:
        return tuple(f"y{i}" for i in range(n_dims)) if n_dims > 1 else ("y",)
    if isinstance(names, str):
        names = (names,)
    out = tuple(names)
    if len(out) != n_dims:
        raise NamesMismatchError(f"{len(out)} name(s) {list(out)} given for {n_dims} column(s)")
    for name in out:
        if not isinstance(name, str) or not name.strip():
            raise NamesMismatchError(f"names must be non-empty strings, got {name!r}")
        if name == "t":
            raise NamesMismatchError("'t' is reserved for the time column")
        if len(name) > MAX_NAME_LENGTH or not name.isprintable():
            raise NamesMismatchError(
                f"names must be printable text of at most {MAX_NAME_LENGTH} characters "
                f"(no control characters or lone surrogates), got {name[:40]!r}"
            )
    if len(set(out)) != len(out):
        raise NamesMismatchError(f"names must be unique, got {list(out)}")
    return out
