"""Frames to capture from: a video file (what OpenCV's FFmpeg back end reads) or an image folder.

A source yields ``(time_s, grey_image)`` per frame. Time stamps come from the video container
(``CAP_PROP_POS_MSEC``) when they increase strictly, else from the frame rate; a folder of images
needs the frame rate.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterator
from pathlib import Path
from typing import NamedTuple

import cv2
import numpy as np
from numpy.typing import NDArray

from .._files import check_input_file
from .exceptions import CaptureParameterError, VideoReadError

__all__ = ["IMAGE_SUFFIXES", "Frame", "FrameSource", "open_frames"]

#: Image files taken from a folder, in natural name order.
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm")
#: Most frames read from one recording (55 min at 30 Hz).
MAX_FRAMES = 100_000
#: Largest frame read [pixels] (8K UHD, 7680 x 4320).
MAX_FRAME_PIXELS = 7680 * 4320
#: A video that decodes fewer than this share of the frames its container announces is truncated.
MIN_DECODED_SHARE = 0.9


class Frame(NamedTuple):
    """One decoded frame.

    Attributes:
        number: frame number, from 0.
        time: time stamp [s], from the start of the recording.
        image: grey image, shape (H, W), uint8.
    """

    number: int
    time: float
    image: NDArray[np.uint8]


class FrameSource:
    """Frames of a video file or of an image folder; iterate to decode them one by one.

    Use :func:`open_frames` to make one.

    Attributes:
        path: the video file or folder.
        fps: frame rate used for time stamps where the container has none [Hz].
        n_frames: the number of frames announced by the container (an estimate) or of images.
    """

    def __init__(self, path: Path, fps: float, n_frames: int, images: list[Path] | None) -> None:
        self.path = path
        self.fps = fps
        self.n_frames = n_frames
        self._images = images
        self._use_fps = False

    def __iter__(self) -> Iterator[Frame]:
        if self._images is not None:
            yield from self._iter_images(self._images)
        else:
            yield from self._iter_video()

    def _iter_images(self, images: list[Path]) -> Iterator[Frame]:
        for k, file in enumerate(images):
            image = cv2.imread(str(file), cv2.IMREAD_GRAYSCALE)
            if image is None:
                raise VideoReadError(f"{file}: not an image OpenCV can read")
            yield Frame(k, k / self.fps, np.asarray(image, dtype=np.uint8))

    def _iter_video(self) -> Iterator[Frame]:
        capture = cv2.VideoCapture(str(self.path))
        try:
            last = -math.inf
            fallback = False
            k = 0
            while True:
                ok, image = capture.read()
                if not ok or image is None:
                    break
                if k >= MAX_FRAMES:
                    raise VideoReadError(
                        f"{self.path}: more than {MAX_FRAMES} frames; cut the recording first"
                    )
                stamp = capture.get(cv2.CAP_PROP_POS_MSEC) / 1000.0
                if self._use_fps:
                    stamp = k / self.fps
                elif fallback or not math.isfinite(stamp) or stamp <= last:
                    fallback = True  # container stamps unusable: one frame period from here on
                    stamp = 0.0 if k == 0 else last + 1.0 / self.fps
                last = stamp
                if image.ndim == 3:
                    image = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
                yield Frame(k, stamp, np.asarray(image, dtype=np.uint8))
                k += 1
        finally:
            capture.release()
        if k == 0:
            raise VideoReadError(
                f"{self.path}: no frame could be decoded (a truncated or corrupt video?)"
            )
        if self.n_frames > 2 and k < MIN_DECODED_SHARE * self.n_frames:
            raise VideoReadError(
                f"{self.path}: only {k} of the {self.n_frames} frames the video announces could "
                "be decoded (a truncated or damaged file?)"
            )


def _natural_key(path: Path) -> list[object]:
    return [int(p) if p.isdigit() else p.lower() for p in re.split(r"(\d+)", path.name)]


def open_frames(path: str | os.PathLike[str], *, fps: float | None = None) -> FrameSource:
    """Open a video file or a folder of images.

    Args:
        path: a video file (MJPG/AVI, MP4 and whatever else OpenCV's FFmpeg reads) or a folder of
            images (:data:`IMAGE_SUFFIXES`, taken in natural name order: ``img2`` before ``img10``).
        fps: frame rate [Hz]. Required for a folder; for a video it overrides the container's rate
            and its time stamps (``t = k / fps``).

    Raises:
        VideoReadError: no such file or folder, a file OpenCV cannot open, an empty folder, a video
            without a frame rate when ``fps`` is not given.
        CaptureParameterError: ``fps`` not a positive finite number, or missing for a folder.
    """
    p = Path(path)
    if fps is not None and (not math.isfinite(fps) or fps <= 0):
        raise CaptureParameterError(f"fps must be a positive frame rate [Hz], got {fps!r}")
    if p.is_dir():
        images = sorted(
            (f for f in p.iterdir() if f.suffix.lower() in IMAGE_SUFFIXES and f.is_file()),
            key=_natural_key,
        )
        if not images:
            raise VideoReadError(
                f"{p}: the folder holds no images; accepted: {', '.join(IMAGE_SUFFIXES)}"
            )
        if fps is None:
            raise CaptureParameterError(f"{p} is a folder of images: give its frame rate (fps)")
        if len(images) > MAX_FRAMES:
            raise VideoReadError(f"{p}: {len(images)} images; at most {MAX_FRAMES} are read")
        return FrameSource(p, float(fps), len(images), images)
    if not p.exists():
        raise VideoReadError(f"{p}: no such video file or image folder")
    check_input_file(p, "video", error=VideoReadError)
    if p.stat().st_size == 0:
        raise VideoReadError(f"{p}: the file is empty")
    capture = cv2.VideoCapture(str(p))
    try:
        if not capture.isOpened():
            raise VideoReadError(
                f"{p}: not a video OpenCV can open (accepted: MJPG/AVI, MP4 and the other "
                "containers FFmpeg reads, or a folder of images)"
            )
        rate = float(capture.get(cv2.CAP_PROP_FPS))
        announced = float(capture.get(cv2.CAP_PROP_FRAME_COUNT))
        width = float(capture.get(cv2.CAP_PROP_FRAME_WIDTH))
        height = float(capture.get(cv2.CAP_PROP_FRAME_HEIGHT))
    finally:
        capture.release()
    count = int(announced) if math.isfinite(announced) and 0 < announced < 2**62 else 0
    if count > MAX_FRAMES:
        raise VideoReadError(
            f"{p}: the video announces {count} frames; at most {MAX_FRAMES} are read "
            "(cut the recording first)"
        )
    if math.isfinite(width * height) and width * height > MAX_FRAME_PIXELS:
        raise VideoReadError(
            f"{p}: frames of {width:.0f} x {height:.0f} pixels; at most {MAX_FRAME_PIXELS} "
            "pixels (7680 x 4320) are read"
        )
    source = FrameSource(p, float(fps) if fps is not None else rate, count, None)
    if fps is not None:
        source._use_fps = True
    elif not math.isfinite(rate) or rate <= 0:
        raise VideoReadError(f"{p}: the video has no frame rate; give it (fps)")
    return source
