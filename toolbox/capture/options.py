"""The checked settings of one capture (see :func:`toolbox.capture.capture_video`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .exceptions import CaptureParameterError

__all__ = ["DEFAULT_MAX_GAP_S", "CaptureOptions"]

#: Longest gap filled by default [s]: the time between the detections around it. A hand passing
#: in front of the tag for a few hundred milliseconds (up to 11 missing frames at 30 Hz) is
#: bridged, with a warning that lists the gap; the spline is within millimetres there.
DEFAULT_MAX_GAP_S = 0.4


def _number(value: object, what: str, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.number):
        raise CaptureParameterError(f"{what} must be a number [{unit}], got {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise CaptureParameterError(f"{what} must be finite [{unit}], got {value!r}")
    return number


def _size(value: object, what: str) -> float:
    size = _number(value, what, "m")
    if not 0 < size <= 10:
        raise CaptureParameterError(
            f"{what} must be in (0, 10] m (the black square edge), got {size}"
        )
    return size


def _tag_id(value: object, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 0:
        raise CaptureParameterError(f"{what} must be a non-negative integer, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class CaptureOptions:
    """Validated capture settings; the arguments are those of :func:`capture_video`.

    Raises:
        CaptureParameterError: a value out of range, or reference settings without a reference tag.
    """

    tag_size: float
    tag_id: int = 0
    reference_tag_id: int | None = None
    reference_tag_size: float | None = None
    reference_origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    max_gap_s: float = DEFAULT_MAX_GAP_S
    long_gaps: Literal["fail", "split"] = "fail"
    orientation: bool = False
    origin: NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "tag_size", _size(self.tag_size, "tag_size"))
        set_(self, "tag_id", _tag_id(self.tag_id, "tag_id"))
        try:
            origin = np.asarray(self.reference_origin, dtype=float)
        except (TypeError, ValueError):
            origin = np.full(0, np.nan)
        if origin.shape != (3,) or not np.all(np.isfinite(origin)):
            raise CaptureParameterError(
                f"reference_origin must be 3 finite numbers [m], got {self.reference_origin!r}"
            )
        set_(self, "origin", origin)
        set_(self, "reference_origin", tuple(float(v) for v in origin))
        if self.reference_tag_id is None:
            if self.reference_tag_size is not None or np.any(origin != 0):
                raise CaptureParameterError(
                    "reference_tag_size and reference_origin need a reference_tag_id"
                )
        else:
            ref_id = _tag_id(self.reference_tag_id, "reference_tag_id")
            if ref_id == self.tag_id:
                raise CaptureParameterError(
                    f"the reference tag id must differ from the tool's ({self.tag_id})"
                )
            set_(self, "reference_tag_id", ref_id)
            ref_size = self.tag_size if self.reference_tag_size is None else self.reference_tag_size
            set_(self, "reference_tag_size", _size(ref_size, "reference_tag_size"))
        gap = _number(self.max_gap_s, "max_gap_s", "s")
        if gap < 0:
            raise CaptureParameterError(f"max_gap_s must be a non-negative time [s], got {gap}")
        set_(self, "max_gap_s", gap)
        if self.long_gaps not in ("fail", "split"):
            raise CaptureParameterError(
                f"long_gaps must be 'fail' or 'split', got {self.long_gaps!r}"
            )
