"""Render simulated states to PNG files.

On a headless machine the back-end is EGL, then OSMesa (see :mod:`toolbox.robot.gl_backend`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from .._files import atomic_write
from ..exceptions import InvalidParameterError
from .exceptions import SceneError
from .gl_backend import open_renderer
from .scene import Scene

__all__ = ["render_frames"]


def render_frames(
    scene: Scene,
    states: Sequence[NDArray[np.float64]],
    folder: str | os.PathLike[str],
    *,
    prefix: str = "frame",
    width: int = 640,
    height: int = 480,
    azimuth: float | None = None,
    elevation: float = -25.0,
    distance: float = 1.8,
) -> list[Path]:
    """Render full MuJoCo states (``qpos`` vectors, e.g. :attr:`CheckReport.frames`) to PNG files.

    The camera looks at the point between the robot's base and the scene's task frame.

    Args:
        scene: the scene the states belong to.
        states: ``qpos`` vectors (nq_mujoco,).
        folder: output folder (must exist); files are ``<prefix>_000.png``...
        prefix: file name prefix.
        width: image width [px] (at most the offscreen buffer, 640 by default).
        height: image height [px] (at most 480 by default).
        azimuth: camera azimuth [deg]; default 45 for the whiteboard, 150 otherwise.
        elevation: camera elevation [deg].
        distance: camera distance from the look-at point [m].

    Returns:
        The written paths; empty, after one
        :class:`~toolbox.robot.gl_backend.RenderingUnavailableWarning`, when no OpenGL back-end
        opens (a headless machine without EGL or OSMesa).

    Raises:
        SceneError: OpenCV cannot encode a frame.
    """
    import cv2

    out = Path(folder)
    if not out.is_dir():
        raise InvalidParameterError(f"cannot render into {out}: no such folder")
    m = scene.model
    renderer, _ = open_renderer(m, height, width)
    if renderer is None:
        return []
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    target = np.zeros(3)
    if scene.scene is not None:
        target = 0.5 * scene.robot.task_frame(scene.scene.task_frame).translation
    cam.lookat[:] = target + np.array([0.0, 0.0, 0.2])
    if azimuth is None:
        azimuth = 45.0 if scene.scene is not None and scene.scene.name == "whiteboard" else 150.0
    cam.azimuth, cam.elevation, cam.distance = azimuth, elevation, distance
    data = mujoco.MjData(m)
    paths = []
    try:
        for i, qpos in enumerate(states):
            data.qpos[:] = qpos
            mujoco.mj_forward(m, data)
            renderer.update_scene(data, camera=cam)
            rgb = renderer.render()
            ok, png = cv2.imencode(".png", rgb[:, :, ::-1])
            if not ok:
                raise SceneError("OpenCV could not encode a PNG frame")
            path = out / f"{prefix}_{i:03d}.png"
            with atomic_write(path, "wb") as fh:
                fh.write(png.tobytes())
            paths.append(path)
    finally:
        renderer.close()
    return paths
