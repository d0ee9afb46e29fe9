"""Errors and warnings about orientations given as unit quaternions (w, x, y, z).

Where callers expect a broader toolbox error, the classes also inherit from it: bad quaternion
samples are a :class:`~toolbox.exceptions.DemonstrationError` (and so a ``ValueError``), a goal
that is not a rotation an :class:`~toolbox.exceptions.InvalidParameterError`.
"""

from __future__ import annotations

from ..exceptions import DemonstrationError, InvalidParameterError, ToolboxWarning

__all__ = [
    "NotARotationError",
    "OrientationFlipError",
    "QuaternionError",
    "QuaternionNormWarning",
]


class QuaternionError(DemonstrationError):
    """Quaternion samples that are not a usable orientation (wrong shape, NaN, far from unit)."""


class OrientationFlipError(QuaternionError):
    """Two consecutive samples differ by a turn no tool makes in one sample (a tracking flip).

    Attributes:
        sample: index of the first sample after the flip.
        angle: the rotation between the two samples [rad] (after sign flips were fixed).
    """

    def __init__(self, message: str, sample: int, angle: float) -> None:
        super().__init__(message)
        self.sample = sample
        self.angle = angle


class NotARotationError(InvalidParameterError):
    """A goal or start orientation that is not four finite numbers of (about) unit norm."""


class QuaternionNormWarning(ToolboxWarning):
    """Quaternions a little off unit norm were normalised."""
