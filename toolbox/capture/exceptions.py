"""Errors of the capture stage, all below :class:`toolbox.exceptions.CaptureError`.

Where a caller would expect a builtin or a broader toolbox error, the class also inherits from it
(a missing camera file is a :class:`~toolbox.exceptions.FileFormatError` too, a bad tag size an
:class:`~toolbox.exceptions.InvalidParameterError`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ..exceptions import CaptureError, FileFormatError, InvalidParameterError

__all__ = [
    "CameraFileError",
    "CaptureParameterError",
    "GapTooLongError",
    "TagNotFoundError",
    "VideoReadError",
]


class CameraFileError(CaptureError, FileFormatError):
    """A camera file is missing, unreadable or holds invalid intrinsics."""


class VideoReadError(CaptureError, FileFormatError):
    """A video file or image folder cannot be opened or decoded."""


class CaptureParameterError(CaptureError, InvalidParameterError):
    """A capture parameter (tag size, tag id, frame rate, gap length...) is out of range."""


class TagNotFoundError(CaptureError):
    """The requested tag was not seen in any frame (or too few to make a demonstration).

    Attributes:
        tag_id: the id that was looked for.
        seen_ids: the ids that were detected somewhere in the video.
    """

    def __init__(self, message: str, tag_id: int, seen_ids: Iterable[int]) -> None:
        super().__init__(message)
        self.tag_id = tag_id
        self.seen_ids = sorted(set(seen_ids))


class GapTooLongError(CaptureError):
    """The tag was lost for longer than the allowed gap.

    Attributes:
        gaps: ``(first_missing_frame, stop_frame, duration_s)`` of every gap that is too long.
        max_gap_s: the accepted longest gap [s].
    """

    def __init__(
        self, message: str, gaps: Sequence[tuple[int, int, float]], max_gap_s: float
    ) -> None:
        super().__init__(message)
        self.gaps = list(gaps)
        self.max_gap_s = max_gap_s
