"""The mixed search space of (alpha_z, nfs) and its map onto the unit square the GP works in.

The Gaussian process sees ``x = (x_alpha, x_nfs)`` in ``[0, 1]^2``:

* ``x_alpha = (log alpha_z - log alpha_lo) / (log alpha_hi - log alpha_lo)``: alpha_z is searched in
  log scale, as the design asks, because its effect spans orders of magnitude;
* ``x_nfs = (log nfs - log nfs_lo) / (log nfs_hi - log nfs_lo)``: nfs is an integer, also placed
  in log scale, since the fit improves quickly over the first few basis functions and slowly after.

Only integer nfs are ever proposed or evaluated: ``x_nfs`` takes one of ``nfs_hi - nfs_lo + 1``
values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .exceptions import InvalidBoundsError

__all__ = ["SearchSpace"]


def _finite_number(value: object, what: str) -> float:
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError) as exc:
        raise InvalidBoundsError(f"{what} must be a number, got {value!r}") from exc
    if not math.isfinite(number):
        raise InvalidBoundsError(f"{what} must be finite, got {number!r}")
    return number


@dataclass(frozen=True)
class SearchSpace:
    """Bounds of the search, validated on construction.

    Attributes:
        alpha_bounds: ``(lo, hi)`` of alpha_z, ``0 < lo < hi`` (the paper's ``(0.01, 50)``) [1/s].
        nfs_bounds: ``(lo, hi)`` of the number of basis functions, integers ``2 <= lo <= hi``
            (the paper's ``(2, 200)``).

    Raises:
        InvalidBoundsError: a bound is not a finite number, alpha_z bounds not positive or not
            increasing, nfs bounds not integers, below 2 or reversed.
    """

    alpha_bounds: tuple[float, float] = (0.01, 50.0)
    nfs_bounds: tuple[int, int] = (2, 200)

    def __post_init__(self) -> None:
        try:
            a_lo, a_hi = self.alpha_bounds
            n_lo, n_hi = self.nfs_bounds
        except (TypeError, ValueError) as exc:
            raise InvalidBoundsError(
                "alpha_bounds and nfs_bounds must each be a pair (lo, hi), got "
                f"{self.alpha_bounds!r} and {self.nfs_bounds!r}"
            ) from exc
        a_lo = _finite_number(a_lo, "alpha_bounds[0]")
        a_hi = _finite_number(a_hi, "alpha_bounds[1]")
        if a_lo <= 0.0:
            raise InvalidBoundsError(
                "alpha_bounds must be positive (alpha_z is a spring gain), "
                f"got ({a_lo:g}, {a_hi:g})"
            )
        if not a_lo < a_hi:
            raise InvalidBoundsError(
                f"alpha_bounds must be (lo, hi) with lo < hi, got ({a_lo:g}, {a_hi:g})"
            )
        ints = []
        for i, value in enumerate((n_lo, n_hi)):
            number = _finite_number(value, f"nfs_bounds[{i}]")
            if number != round(number):
                raise InvalidBoundsError(f"nfs_bounds must be integers, got {self.nfs_bounds!r}")
            ints.append(round(number))
        if ints[0] < 2:
            raise InvalidBoundsError(
                f"nfs_bounds[0] must be at least 2 basis functions, got {ints[0]}"
            )
        if ints[0] > ints[1]:
            raise InvalidBoundsError(
                f"nfs_bounds must be (lo, hi) with lo <= hi, got ({ints[0]}, {ints[1]})"
            )
        object.__setattr__(self, "alpha_bounds", (a_lo, a_hi))
        object.__setattr__(self, "nfs_bounds", (ints[0], ints[1]))

    # --- the unit square ----------------------------------------------------------------------
    @property
    def log_alpha_bounds(self) -> tuple[float, float]:
        """``(log lo, log hi)`` of alpha_z."""
        return math.log(self.alpha_bounds[0]), math.log(self.alpha_bounds[1])

    @property
    def nfs_values(self) -> NDArray[np.int64]:
        """Every admissible nfs, increasing, shape (N,)."""
        return np.arange(self.nfs_bounds[0], self.nfs_bounds[1] + 1, dtype=np.int64)

    def alpha_to_unit(self, alpha_z: ArrayLike) -> NDArray[np.float64]:
        """Map alpha_z [1/s] to ``x_alpha`` in [0, 1] (log scale), same shape."""
        lo, hi = self.log_alpha_bounds
        return (np.log(np.asarray(alpha_z, dtype=float)) - lo) / (hi - lo)

    def unit_to_alpha(self, x: ArrayLike) -> NDArray[np.float64]:
        """Map ``x_alpha`` in [0, 1] back to alpha_z [1/s], clipped into the bounds, same shape."""
        lo, hi = self.log_alpha_bounds
        unit = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
        alpha = np.clip(np.exp(lo + unit * (hi - lo)), *self.alpha_bounds)
        return np.where(
            unit >= 1.0, self.alpha_bounds[1], np.where(unit <= 0.0, self.alpha_bounds[0], alpha)
        )

    def nfs_to_unit(self, nfs: ArrayLike) -> NDArray[np.float64]:
        """Map nfs to ``x_nfs`` in [0, 1] (log scale; 0 when the bounds are equal), same shape."""
        lo, hi = self.nfs_bounds
        arr = np.asarray(nfs, dtype=float)
        if hi == lo:
            return np.zeros_like(arr)
        return (np.log(arr) - math.log(lo)) / (math.log(hi) - math.log(lo))

    def unit_to_nfs(self, x: ArrayLike) -> NDArray[np.int64]:
        """Map ``x_nfs`` in [0, 1] to the nearest admissible integer nfs, same shape."""
        grid = self.nfs_to_unit(self.nfs_values)
        arr = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
        idx = np.abs(arr[..., None] - grid).argmin(axis=-1)
        return self.nfs_values[idx]

    def to_unit(self, alpha_z: ArrayLike, nfs: ArrayLike) -> NDArray[np.float64]:
        """Points (alpha_z, nfs), shapes (n,), to the unit square, shape (n, 2)."""
        return np.stack([self.alpha_to_unit(alpha_z), self.nfs_to_unit(nfs)], axis=-1)
