"""Pictures of a MuJoCo run for its report: a few stills and a real-time video.

The run keeps its states at the video's rate (:func:`toolbox.robot.video.video_frame_count`); the
stills are evenly spaced among them.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ...exceptions import ToolboxError
from ...robot import Scene, render_frames
from ...robot.video import VIDEO_FPS, write_video
from .report_folder import Report

__all__ = ["write_run_media"]


def write_run_media(
    scene: Scene,
    states: Sequence[NDArray[np.float64]],
    report: Report,
    *,
    label: str,
    title: str,
    stills: int = 4,
    fps: float = VIDEO_FPS,
) -> list[str]:
    """Render ``states`` of a run to ``<label>_frame_*.png`` stills and ``<label>_run.webm``.

    Both go on the report's page. Without an OpenGL context the page says so and nothing is
    rendered.

    Args:
        scene: the scene the run was simulated in.
        states: MuJoCo ``qpos`` vectors, evenly spaced over the run at ``fps``.
        report: the report to add them to.
        label: file prefix.
        title: what the run was, for the captions.
        stills: how many stills (evenly spaced, the first and the last included).
        fps: the states' rate, the video's frames per second [1/s].

    Returns:
        The file names written (relative to the report folder).
    """
    names: list[str] = []
    if stills > 0 and states:
        pick = np.unique(np.linspace(0, len(states) - 1, min(stills, len(states))).round())
        try:
            paths = render_frames(
                scene, [states[int(i)] for i in pick], report.folder, prefix=f"{label}_frame"
            )
        except ToolboxError as exc:  # no OpenGL context
            report.text(f"*MuJoCo frames not rendered: {exc}*")
            return names
        names += [Path(p).name for p in paths]
        if names:
            report.text(f"{title}, MuJoCo frames (evenly spaced over the run):")
            report.text(" ".join(f"![{n}]({n})" for n in names))
    if len(states) >= 2:
        video = f"{label}_run.webm"
        try:
            write_video(scene, states, report.folder / video, fps=fps)
        except ToolboxError as exc:
            report.text(f"*Video not rendered: {exc}*")
            return names
        seconds = (len(states) - 1) / fps
        report.video(video, f"{title}: the MuJoCo run, {seconds:.1f} s in real time")
        names.append(video)
    return names
