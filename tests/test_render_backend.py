"""Headless rendering: EGL, then OSMesa, chosen without MUJOCO_GL; never an abort."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from toolbox.robot import Robot, Scene, gl_backend, render_frames
from toolbox.robot.gl_backend import RenderingUnavailableWarning, candidate_backends


def test_candidates_follow_the_environment() -> None:
    assert candidate_backends({"MUJOCO_GL": "egl"}, "linux") == (None,)
    assert candidate_backends({}, "linux") == ("egl", "osmesa")
    assert candidate_backends({"DISPLAY": ":0"}, "linux") == (None, "egl", "osmesa")
    assert candidate_backends({}, "darwin") == (None,)


def test_rendering_without_mujoco_gl_on_a_headless_machine(tmp_path: Path) -> None:
    """The case that aborted (exit 134, GLFW not initialised): no MUJOCO_GL, no DISPLAY."""
    env = {
        k: v
        for k, v in os.environ.items()
        if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY", "PYOPENGL_PLATFORM")
    }
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[1])
    code = (
        "import sys, warnings\n"
        "from toolbox.robot import Robot, Scene, render_frames\n"
        "robot = Robot.for_task('ur5', 'whiteboard')\n"
        "scene = Scene(robot, 'whiteboard')\n"
        "with warnings.catch_warnings(record=True) as w:\n"
        "    warnings.simplefilter('always')\n"
        "    q = [scene.data.qpos.copy()]\n"
        "    paths = render_frames(scene, q, sys.argv[1], width=64, height=48)\n"
        "print(len(paths), len([x for x in w if 'OpenGL' in str(x.message)]))\n"
    )
    run = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    n_paths, n_warnings = map(int, run.stdout.split())
    assert (n_paths, n_warnings) in ((1, 0), (0, 1))  # frames, or one clear warning
    if n_paths:
        assert (tmp_path / "frame_000.png").stat().st_size > 100


def test_no_backend_skips_the_frames_with_one_warning(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(gl_backend, "candidate_backends", lambda: ("no_such_backend",))
    scene = Scene(Robot.for_task("ur5", "whiteboard"), "whiteboard")
    with pytest.warns(RenderingUnavailableWarning, match="frames are skipped") as caught:
        paths = render_frames(scene, [np.asarray(scene.data.qpos).copy()], tmp_path)
    assert paths == [] and list(tmp_path.iterdir()) == []
    assert len(caught) == 1


def test_the_video_takes_the_same_backend_path(monkeypatch: pytest.MonkeyPatch) -> None:
    """write_video opened mujoco.Renderer itself (GLFW without a display aborts the process)."""
    from toolbox.robot import video
    from toolbox.robot.exceptions import SceneError

    monkeypatch.setattr(gl_backend, "candidate_backends", lambda: ("no_such_backend",))
    scene = Scene(Robot.for_task("ur5", "whiteboard"), "whiteboard")
    with (
        pytest.warns(RenderingUnavailableWarning),
        pytest.raises(SceneError, match="no OpenGL context"),
        video._renderer(scene, 64, 48),
    ):
        pass
