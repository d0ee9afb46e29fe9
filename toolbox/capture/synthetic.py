r"""Synthetic videos with a known ground truth: planar textures seen by a pinhole camera.

Used by the tests, the benchmark and ``scripts/make_sample_video.py``. A :class:`Texture` is an
image printed on a rectangle of known size; its frame has the origin at the rectangle's centre, x to
the right and y up as the image is viewed, z out of the printed face: the convention of a tag's pose
(:mod:`toolbox.capture.pose`). :func:`render` projects it with a pose ``(R, t)`` (texture-to-camera)
through the camera's homography :math:`K [r_1\; r_2\; t]` with supersampling, so that edges are
anti-aliased as a real sensor would integrate them. Lens distortion is not rendered.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .camera import CameraModel
from .detection import DICTIONARIES
from .exceptions import CaptureParameterError

__all__ = [
    "Placement",
    "Texture",
    "facing_camera",
    "render",
    "render_frames",
    "tag_texture",
    "write_video",
]

#: A texture and its pose: (texture, texture-to-camera rotation (3, 3), centre (3,) [m]).
Placement = tuple["Texture", NDArray[np.float64], NDArray[np.float64]]


@dataclass(frozen=True)
class Texture:
    """An image printed on a rectangle.

    Attributes:
        image: grey (H, W) or BGR (H, W, 3) uint8 image.
        width: printed width [m].
        height: printed height [m].
    """

    image: NDArray[np.uint8]
    width: float
    height: float

    def to_plane(self) -> NDArray[np.float64]:
        """Homography from image pixels (centres at integers) to plane metres, shape (3, 3)."""
        rows, cols = self.image.shape[:2]
        sx, sy = self.width / cols, self.height / rows
        return np.array(
            [[sx, 0.0, sx / 2 - self.width / 2], [0.0, -sy, self.height / 2 - sy / 2], [0, 0, 1]]
        )


def tag_texture(
    tag_id: int,
    tag_size: float,
    *,
    margin: float = 0.25,
    cell_px: int = 16,
    family: str = "36h11",
    color: bool = False,
) -> Texture:
    """A printed AprilTag: the black square of edge ``tag_size`` in a white quiet zone.

    Args:
        tag_id: marker id.
        tag_size: edge of the black square [m].
        margin: white border on each side, as a fraction of ``tag_size``.
        cell_px: texture pixels per tag cell (36h11: 8 cells along the black square).
        family: tag family (see :data:`toolbox.capture.detection.DICTIONARIES`).
        color: a BGR texture instead of a grey one.
    """
    if family not in DICTIONARIES:
        raise CaptureParameterError(
            f"unknown tag family {family!r}; accepted: {', '.join(DICTIONARIES)}"
        )
    dictionary = cv2.aruco.getPredefinedDictionary(DICTIONARIES[family])
    cells = dictionary.markerSize + 2
    marker = cv2.aruco.generateImageMarker(dictionary, int(tag_id), cells * cell_px, borderBits=1)
    pad = round(margin * cells * cell_px)
    image = cv2.copyMakeBorder(marker, pad, pad, pad, pad, cv2.BORDER_CONSTANT, value=255)
    if color:
        image = cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    edge = tag_size * image.shape[0] / marker.shape[0]
    return Texture(np.ascontiguousarray(image), edge, edge)


def facing_camera(roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0) -> NDArray[np.float64]:
    """Rotation of a plane that faces the camera (its z towards the camera), then tilted.

    Args:
        roll: rotation about the plane's own z (in-plane) [rad].
        pitch: tilt about the plane's x [rad].
        yaw: tilt about the plane's y [rad].

    Returns:
        Texture-to-camera rotation, shape (3, 3); untilted, x stays right and y points up.
    """
    base = np.diag([1.0, -1.0, -1.0])
    tilt, _ = cv2.Rodrigues(np.array([pitch, yaw, 0.0]))
    spin, _ = cv2.Rodrigues(np.array([0.0, 0.0, roll]))
    return np.asarray(base @ tilt @ spin, dtype=float)


def render(
    canvas: NDArray[np.float32],
    camera: CameraModel,
    texture: Texture,
    rotation: ArrayLike,
    translation: ArrayLike,
    *,
    supersample: int = 4,
) -> None:
    """Draw a texture onto a canvas in place (only the pixels it covers are touched).

    Args:
        canvas: float32 image (H, W) or (H, W, 3), grey levels 0-255; channels must match the
            texture's.
        camera: the pinhole camera (distortion is ignored).
        texture: what to draw.
        rotation: texture-to-camera rotation, shape (3, 3).
        translation: texture centre in the camera frame, shape (3,) [m], in front of the camera.
        supersample: samples per pixel along each axis, for anti-aliased edges.
    """
    R = np.asarray(rotation, dtype=float)
    t = np.asarray(translation, dtype=float).reshape(3)
    H = camera.matrix @ np.column_stack([R[:, 0], R[:, 1], t]) @ texture.to_plane()
    rows, cols = texture.image.shape[:2]
    quad = np.array(
        [[-0.5, -0.5, 1], [cols - 0.5, -0.5, 1], [cols - 0.5, rows - 0.5, 1], [-0.5, rows - 0.5, 1]]
    )
    proj = quad @ H.T
    if np.any(proj[:, 2] <= 0):
        return
    xy = proj[:, :2] / proj[:, 2:]
    height, width = canvas.shape[:2]
    x0, y0 = (max(int(np.floor(v.min())) - 1, 0) for v in xy.T)
    x1 = min(int(np.ceil(xy[:, 0].max())) + 2, width)
    y1 = min(int(np.ceil(xy[:, 1].max())) + 2, height)
    if x1 <= x0 or y1 <= y0:
        return
    ss = int(supersample)
    # canvas pixel (x, y) -> supersampled ROI pixel: ss * (x - x0) + (ss - 1) / 2
    S = np.array([[ss, 0.0, (ss - 1) / 2 - ss * x0], [0.0, ss, (ss - 1) / 2 - ss * y0], [0, 0, 1]])
    size = ((x1 - x0) * ss, (y1 - y0) * ss)
    Hs = S @ H
    big = cv2.warpPerspective(texture.image, Hs, size, flags=cv2.INTER_LINEAR)
    mask = cv2.warpPerspective(
        np.full((rows, cols), 255, np.uint8), Hs, size, flags=cv2.INTER_LINEAR
    )
    small = cv2.resize(big.astype(np.float32), (x1 - x0, y1 - y0), interpolation=cv2.INTER_AREA)
    alpha = (
        cv2.resize(mask.astype(np.float32), (x1 - x0, y1 - y0), interpolation=cv2.INTER_AREA) / 255
    )
    roi = canvas[y0:y1, x0:x1]
    if roi.ndim == 3:
        alpha = alpha[..., None]
    roi[...] = roi * (1 - alpha) + small * alpha


def render_frames(
    camera: CameraModel,
    scenes: Iterable[Sequence[Placement]],
    *,
    background: NDArray[np.uint8] | int = 128,
    blur_sigma: float = 0.0,
    noise_sigma: float = 0.0,
    seed: int = 0,
    supersample: int = 4,
) -> Iterator[NDArray[np.uint8]]:
    """Render one frame per scene: textures drawn in order over a background, then blur and noise.

    Args:
        camera: pinhole camera; ``width`` and ``height`` set the frame size (default 640 x 480).
        scenes: per frame, the placements to draw (later ones on top).
        background: an image of the frame's size and channels, or a grey level.
        blur_sigma: Gaussian blur of the whole frame [px] (defocus); 0 for none.
        noise_sigma: standard deviation of additive Gaussian sensor noise [grey levels].
        seed: seed of the noise.
        supersample: see :func:`render`.

    Yields:
        uint8 frames, (H, W) or (H, W, 3) like the background.
    """
    width, height = camera.width or 640, camera.height or 480
    if isinstance(background, int):
        base = np.full((height, width), float(background), np.float32)
    else:
        base = np.asarray(background, dtype=np.float32)
    rng = np.random.default_rng(seed)
    for scene in scenes:
        canvas = base.copy()
        for texture, rotation, translation in scene:
            render(canvas, camera, texture, rotation, translation, supersample=supersample)
        if blur_sigma > 0:
            canvas = np.asarray(cv2.GaussianBlur(canvas, (0, 0), blur_sigma), dtype=np.float32)
        if noise_sigma > 0:
            canvas += rng.normal(0.0, noise_sigma, canvas.shape).astype(np.float32)
        yield np.clip(np.rint(canvas), 0, 255).astype(np.uint8)


def write_video(
    path: str | os.PathLike[str],
    frames: Iterable[NDArray[np.uint8]],
    fps: float,
    *,
    fourcc: str = "MJPG",
) -> int:
    """Write frames to a video file, atomically (``MJPG`` for .avi, ``mp4v`` for .mp4).

    Args:
        path: the video file; its suffix picks the container.
        frames: grey (H, W) or BGR (H, W, 3) uint8 images, all of one size.
        fps: frame rate [Hz].
        fourcc: four-character codec code.

    Returns:
        The number of frames written.
    """
    dest = Path(path)
    if not dest.parent.is_dir():
        raise CaptureParameterError(f"cannot write {dest}: folder {dest.parent} does not exist")
    fd, name = tempfile.mkstemp(prefix=f".{dest.stem}.", suffix=dest.suffix, dir=dest.parent)
    os.close(fd)  # OpenCV opens the file by name and picks the container from the suffix
    count = 0
    writer: cv2.VideoWriter | None = None
    try:
        for frame in frames:
            bgr = cv2.cvtColor(frame, cv2.COLOR_GRAY2BGR) if frame.ndim == 2 else frame
            if writer is None:
                size = (bgr.shape[1], bgr.shape[0])
                writer = cv2.VideoWriter(name, cv2.VideoWriter.fourcc(*fourcc), fps, size)
                if not writer.isOpened():
                    raise CaptureParameterError(f"OpenCV cannot write {fourcc} video to {dest}")
            writer.write(np.ascontiguousarray(bgr))
            count += 1
        if writer is not None:
            writer.release()
            writer = None
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(name, 0o666 & ~umask)  # mkstemp makes 0600; give the file ordinary permissions
        os.replace(name, dest)
    finally:
        if writer is not None:
            writer.release()
        if os.path.exists(name):
            os.unlink(name)
    return count
