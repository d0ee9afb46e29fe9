"""The paper's preprocessing of a recording (its Sec. III): low-pass filter, then spline to 1 kHz.

The paper smooths the camera samples "via a second order Butterworth filter" and transforms them
"into 1000Hz via spline interpolation"; it does not give the cutoff. Here the default cutoff is
:data:`DEFAULT_CUTOFF_HZ` = 5 Hz: hand motions of the whiteboard and box tasks have their energy
below about 2 Hz, and camera noise is white up to the 15 Hz Nyquist frequency of a 30 Hz camera. On
slow recordings the cutoff is capped at a quarter of the sampling rate (half the Nyquist
frequency), so the filter stays well conditioned.

Order of the two steps: a uniformly sampled recording is filtered at its own rate and then resampled
(the paper's order); a non-uniformly sampled one (dropped camera frames, stamps that jitter by a few
milliseconds or are rounded to milliseconds) is first resampled onto the uniform grid, because a
digital filter needs uniform steps. The grid of :meth:`Demonstration.resample` is uniform by
construction, so the filter always runs on it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from ..demonstration import Demonstration, NonUniformSamplingError
from ..exceptions import InvalidParameterError

__all__ = [
    "DEFAULT_CUTOFF_HZ",
    "DEFAULT_RATE_HZ",
    "Preprocessing",
    "preprocess",
]

#: Default -3 dB cutoff of the zero-phase Butterworth filter [Hz].
DEFAULT_CUTOFF_HZ = 5.0
#: Default rate of the spline resampling [Hz] (the paper's 1 kHz).
DEFAULT_RATE_HZ = 1000.0


@dataclass(frozen=True)
class Preprocessing:
    """What was done to a demonstration before learning; stored in the skill file.

    Attributes:
        enabled: whether any preprocessing ran (``learn(preprocess=False)`` stores ``False``).
        cutoff_hz: requested filter cutoff [Hz]; ``None`` for no filter.
        order: Butterworth order (the paper: 2); applied forwards and backwards (zero phase).
        rate_hz: rate of the spline resampling [Hz]; ``None`` for no resampling.
        applied_cutoff_hz: the cutoff actually used after capping at a quarter of the sampling rate
            [Hz]; ``None`` until :func:`preprocess` has run or when there is no filter.
    """

    enabled: bool = True
    cutoff_hz: float | None = DEFAULT_CUTOFF_HZ
    order: int = 2
    rate_hz: float | None = DEFAULT_RATE_HZ
    applied_cutoff_hz: float | None = None

    def __post_init__(self) -> None:
        for name in ("cutoff_hz", "rate_hz", "applied_cutoff_hz"):
            value = getattr(self, name)
            if value is not None and (
                isinstance(value, bool) or not isinstance(value, int | float) or not value > 0
            ):
                raise InvalidParameterError(
                    f"preprocessing {name} must be a positive number of Hz or None, got {value!r}"
                )
            if value is not None and not math.isfinite(value):
                raise InvalidParameterError(f"preprocessing {name} must be finite, got {value!r}")
        if isinstance(self.order, bool) or not isinstance(self.order, int) or self.order < 1:
            raise InvalidParameterError(
                f"preprocessing order must be a positive integer, got {self.order!r}"
            )
        if not isinstance(self.enabled, bool):
            raise InvalidParameterError(
                f"preprocessing enabled must be a bool, got {self.enabled!r}"
            )

    @classmethod
    def off(cls) -> Preprocessing:
        """No filter, no resampling: learn on the samples as given."""
        return cls(enabled=False, cutoff_hz=None, rate_hz=None)

    def to_dict(self) -> dict[str, Any]:
        """Plain values, for JSON."""
        return asdict(self)


def _cutoff_for(settings: Preprocessing, rate_hz: float) -> float | None:
    if settings.cutoff_hz is None:
        return None
    return float(min(settings.cutoff_hz, rate_hz / 4.0))


def preprocess(demo: Demonstration, settings: Preprocessing) -> tuple[Demonstration, Preprocessing]:
    """Filter and resample ``demo`` as ``settings`` say.

    Args:
        demo: the raw recording, shape (T, D).
        settings: what to do; ``Preprocessing.off()`` returns ``demo`` unchanged.

    Returns:
        The preprocessed demonstration (T', D) and the settings with ``applied_cutoff_hz`` filled
        in.

    Raises:
        InvalidParameterError, TooFewSamplesError: from :meth:`Demonstration.smooth` /
            :meth:`Demonstration.resample` (too short a recording for the filter, for example).
    """
    if not settings.enabled:
        return demo, settings
    out = demo
    applied: float | None = None
    if settings.cutoff_hz is not None and out.is_uniform:
        applied = _cutoff_for(settings, out.rate_hz)
        if applied is not None:
            out = out.smooth(applied, order=settings.order)
        if settings.rate_hz is not None:
            out = out.resample(settings.rate_hz)
    else:
        if settings.rate_hz is not None:
            out = out.resample(settings.rate_hz)
        if settings.cutoff_hz is not None:
            if not out.is_uniform:
                raise NonUniformSamplingError(
                    "the filter needs uniformly sampled data: give a rate_hz to resample to, or "
                    "learn with preprocess=False",
                    "the filter needs uniformly sampled data: learn with the default "
                    "preprocessing (which resamples to 1 kHz) or with --no-preprocess",
                )
            applied = _cutoff_for(settings, out.rate_hz)
            if applied is not None:
                out = out.smooth(applied, order=settings.order)
    return out, Preprocessing(
        enabled=True,
        cutoff_hz=settings.cutoff_hz,
        order=settings.order,
        rate_hz=settings.rate_hz,
        applied_cutoff_hz=applied,
    )
