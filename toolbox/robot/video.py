"""Render simulated states to a WebM video (VP8), playable in any current browser, offline.

The video is encoded by OpenCV's ``VideoWriter`` with the FFmpeg libraries that the
``opencv-python-headless`` wheel ships (VP8 in a WebM container; that wheel has no H.264 encoder),
so no other package or program is needed. The camera is the one of
:func:`toolbox.robot.render_frames`: it looks at the point between the robot's base and the scene's
task frame.

Keep the states of a run for its video with :func:`video_frame_count`::

    report = check_trajectory(scene, traj, n_frames=video_frame_count(traj.duration))
    write_video(scene, report.frames, "run.webm", fps=VIDEO_FPS)
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError
from .exceptions import SceneError
from .gl_backend import open_renderer
from .scene import Scene

__all__ = ["VIDEO_FPS", "video_frame_count", "write_video"]

#: frames per second of the videos [1/s]
VIDEO_FPS = 20.0
#: the codec and its container: VP8 in WebM
_FOURCC, _SUFFIX = "VP80", ".webm"
#: multisampling of the video frames (MuJoCo's offscreen default is 4)
_SAMPLES = 2


def video_frame_count(duration: float, fps: float = VIDEO_FPS, *, max_frames: int = 1200) -> int:
    """States to keep of a run of ``duration`` [s] for a real-time video at ``fps`` [1/s].

    Args:
        duration: the run's duration [s].
        fps: frames per second of the video [1/s].
        max_frames: at most this many (a longer run plays faster than real time).

    Returns:
        ``round(duration * fps) + 1``, at least 2, at most ``max_frames``.
    """
    if not (math.isfinite(duration) and duration >= 0.0):
        raise InvalidParameterError(f"duration must be a finite number >= 0 s, got {duration!r}")
    if not (math.isfinite(fps) and fps > 0.0):
        raise InvalidParameterError(f"fps must be a finite number > 0, got {fps!r}")
    return int(min(max(round(duration * fps) + 1, 2), max_frames))


def write_video(
    scene: Scene,
    states: Sequence[NDArray[np.float64]],
    path: str | os.PathLike[str],
    *,
    fps: float = VIDEO_FPS,
    width: int = 640,
    height: int = 480,
    azimuth: float | None = None,
    elevation: float = -25.0,
    distance: float = 1.8,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Render full MuJoCo states (``qpos`` vectors, e.g. :attr:`CheckReport.frames`) to a video.

    The file is written beside its destination and moved into place when complete: a failed
    render leaves nothing behind.

    Args:
        scene: the scene the states belong to.
        states: ``qpos`` vectors (nq_mujoco,), evenly spaced in time, at least two.
        path: the video file; it must end in ``.webm`` and its folder must exist.
        fps: frames per second [1/s]; ``(len(states) - 1) / fps`` is the video's length [s].
        width: image width [px], even (at most the offscreen buffer, 640 by default).
        height: image height [px], even (at most 480 by default).
        azimuth: camera azimuth [deg]; default 45 for the whiteboard, 150 otherwise.
        elevation: camera elevation [deg].
        distance: camera distance from the look-at point [m].
        progress: ``progress(done, total)`` after each frame.

    Returns:
        The written path.

    Raises:
        InvalidParameterError: fewer than two states, a bad size or rate, a path not ending in
            ``.webm`` or in a folder that does not exist.
        SceneError: no OpenGL context (set ``MUJOCO_GL=egl`` or ``osmesa`` on a headless
            machine), or the encoder cannot be opened.
    """
    out = Path(path)
    if out.suffix.lower() != _SUFFIX:
        raise InvalidParameterError(f"the video must be a {_SUFFIX} file (VP8), got {out.name!r}")
    if not out.parent.is_dir():
        raise InvalidParameterError(f"cannot write the video {out}: {out.parent} does not exist")
    if len(states) < 2:
        raise InvalidParameterError(f"a video needs at least 2 states, got {len(states)}")
    for name, size in (("width", width), ("height", height)):
        if isinstance(size, bool) or not isinstance(size, int) or size < 16 or size % 2:
            raise InvalidParameterError(f"{name} must be an even integer >= 16 px, got {size!r}")
    if not (math.isfinite(fps) and fps > 0.0):
        raise InvalidParameterError(f"fps must be a finite number > 0, got {fps!r}")
    tmp = out.with_name(f".{out.stem}.part{_SUFFIX}")
    try:
        with _writer(tmp, fps, width, height) as writer, _renderer(scene, width, height) as draw:
            cam = _camera(scene, azimuth, elevation, distance)
            data = mujoco.MjData(scene.model)
            for i, qpos in enumerate(states):
                data.qpos[:] = qpos
                mujoco.mj_forward(scene.model, data)
                writer.write(np.ascontiguousarray(draw(data, cam)[:, :, ::-1]))  # RGB -> BGR
                if progress is not None:
                    progress(i + 1, len(states))
        os.replace(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)
    return out


def _camera(
    scene: Scene, azimuth: float | None, elevation: float, distance: float
) -> mujoco.MjvCamera:
    """A free camera on the point between the robot's base and the task frame (as render_frames)."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    target = np.zeros(3)
    if scene.scene is not None:
        target = 0.5 * scene.robot.task_frame(scene.scene.task_frame).translation
    cam.lookat[:] = target + np.array([0.0, 0.0, 0.2])
    if azimuth is None:
        azimuth = 45.0 if scene.scene is not None and scene.scene.name == "whiteboard" else 150.0
    cam.azimuth, cam.elevation, cam.distance = azimuth, elevation, distance
    return cam


@contextlib.contextmanager
def _renderer(
    scene: Scene, width: int, height: int
) -> Iterator[Callable[[mujoco.MjData, mujoco.MjvCamera], NDArray[np.uint8]]]:
    """A drawing function on an offscreen renderer without shadows and reflections.

    MuJoCo's shadow map costs ten times the rest of a frame on a software OpenGL (EGL / OSMesa
    on a CPU); a video of a few hundred frames leaves shadows and reflections out, and uses 2x
    multisampling (the model's setting is restored after the renderer is made).
    """
    quality = scene.model.vis.quality
    samples = int(quality.offsamples)
    quality.offsamples = min(samples, _SAMPLES)
    try:  # EGL, then OSMesa on a headless machine: never GLFW without a display (it aborts)
        renderer, reasons = open_renderer(scene.model, height, width)
    finally:
        quality.offsamples = samples
    if renderer is None:
        raise SceneError(f"no OpenGL context for the video ({reasons})")

    def draw(data: mujoco.MjData, cam: mujoco.MjvCamera) -> NDArray[np.uint8]:
        renderer.update_scene(data, camera=cam)
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        return renderer.render()

    try:
        yield draw
    finally:
        renderer.close()


@contextlib.contextmanager
def _writer(path: Path, fps: float, width: int, height: int) -> Iterator[Any]:
    """OpenCV's VP8 writer; FFmpeg's notices while it opens are kept off the terminal."""
    import cv2

    with tempfile.TemporaryFile(mode="w+b") as notices:
        saved = os.dup(2)
        os.dup2(notices.fileno(), 2)  # FFmpeg prints "tag 'VP80' is not supported ..., fallback"
        try:
            writer = cv2.VideoWriter(
                str(path), cv2.CAP_FFMPEG, cv2.VideoWriter.fourcc(*_FOURCC), fps, (width, height)
            )
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        notices.seek(0)
        said = notices.read().decode(errors="replace").strip()
    if not writer.isOpened():
        raise SceneError(
            f"OpenCV cannot open a {_FOURCC} (WebM) video encoder for {path.name}"
            + (f": {said.splitlines()[-1]}" if said else "")
        )
    try:
        yield writer
    finally:
        writer.release()
