"""The video of a MuJoCo run: a WebM (VP8) file OpenCV reads back frame by frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from toolbox.exceptions import InvalidParameterError
from toolbox.robot import Robot, Scene
from toolbox.robot.video import VIDEO_FPS, video_frame_count, write_video


def test_video_frame_count_is_real_time() -> None:
    assert video_frame_count(10.0) == round(10.0 * VIDEO_FPS) + 1
    assert video_frame_count(0.0) == 2
    assert video_frame_count(1000.0, max_frames=50) == 50
    with pytest.raises(InvalidParameterError, match="duration"):
        video_frame_count(float("nan"))


@pytest.fixture(scope="module")
def scene() -> Scene:
    return Scene(Robot.for_task("ur5", "whiteboard"), "whiteboard")


def test_write_video_reads_back(scene: Scene, tmp_path: Path) -> None:
    import cv2

    scene.reset(scene.robot.home)
    q0 = scene.data.qpos.copy()
    states = []
    for k in range(6):  # the shoulder pans 0.3 rad over the clip
        q = q0.copy()
        q[scene.qpos_index[0]] += 0.06 * k
        states.append(q)
    path = write_video(scene, states, tmp_path / "run.webm", fps=10.0, width=96, height=64)
    assert [p.name for p in tmp_path.iterdir()] == ["run.webm"]  # no partial file left
    cap = cv2.VideoCapture(str(path))
    assert int(cap.get(cv2.CAP_PROP_FOURCC)).to_bytes(4, "little") == b"VP80"
    assert cap.get(cv2.CAP_PROP_FPS) == pytest.approx(10.0)
    frames = []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        frames.append(frame.astype(float))
    cap.release()
    assert len(frames) == 6 and frames[0].shape == (64, 96, 3)
    assert np.abs(frames[-1] - frames[0]).mean() > 1.0  # the arm moved between first and last
    assert scene.model.vis.quality.offsamples == 4  # the model's setting is restored


def test_write_video_refuses_bad_input(scene: Scene, tmp_path: Path) -> None:
    q = scene.data.qpos.copy()
    for kwargs, match in (
        ({"path": tmp_path / "run.mp4"}, "webm"),
        ({"path": tmp_path / "no" / "run.webm"}, "does not exist"),
        ({"states": [q]}, "at least 2"),
        ({"width": 95}, "width"),
        ({"fps": 0.0}, "fps"),
    ):
        args = {"states": [q, q], "path": tmp_path / "run.webm", **kwargs}
        with pytest.raises(InvalidParameterError, match=match):
            write_video(scene, args.pop("states"), args.pop("path"), **args)  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []
