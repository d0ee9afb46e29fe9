"""calibrate: chessboard views rendered through a known camera give that camera back."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from toolbox.capture import CameraModel, CaptureParameterError, VideoReadError, calibrate
from toolbox.capture.synthetic import Texture, facing_camera, render_frames

TRUE = CameraModel(610.0, 605.0, 322.0, 238.0, width=640, height=480)


def chessboard(squares=(10, 7), px=40, margin=1):
    cols, rows = squares
    board = np.kron((np.add.outer(np.arange(rows), np.arange(cols)) % 2) * 255, np.ones((px, px)))
    board = np.pad(board.astype(np.uint8), margin * px, constant_values=255)
    size = 0.025 * board.shape[1] / px, 0.025 * board.shape[0] / px
    return Texture(board, *size)


@pytest.fixture(scope="module")
def views(tmp_path_factory):
    folder = tmp_path_factory.mktemp("calib")
    board = chessboard()
    tilts = [
        (0.0, 0.0),
        (0.4, 0.0),
        (-0.4, 0.1),
        (0.0, 0.45),
        (0.2, -0.4),
        (-0.3, -0.3),
        (0.35, 0.3),
    ]
    scenes = [
        [(board, facing_camera(0.1 * k, a, b), np.array([0.02 * k - 0.06, 0.01 * k - 0.03, 0.55]))]
        for k, (a, b) in enumerate(tilts)
    ]
    paths = []
    for k, image in enumerate(render_frames(TRUE, scenes, background=200, noise_sigma=1.0)):
        paths.append(folder / f"view{k}.png")
        cv2.imwrite(str(paths[-1]), image)
    return folder, paths


def test_calibration_recovers_the_camera(views):
    folder, paths = views
    result = calibrate(paths, board=(9, 6), square_size=0.025)
    cam = result.camera
    assert len(result.used) == len(paths) and not result.skipped
    assert result.rms < 0.5
    assert abs(cam.fx / TRUE.fx - 1) < 0.01 and abs(cam.fy / TRUE.fy - 1) < 0.01
    assert abs(cam.cx - TRUE.cx) < 5 and abs(cam.cy - TRUE.cy) < 5
    assert (cam.width, cam.height) == (640, 480)
    cam.save(folder / "cam.json")  # a calibration is a camera file


def test_calibration_errors(views, tmp_path):
    _, paths = views
    with pytest.raises(CaptureParameterError, match="chessboard was found in 0"):
        calibrate(paths[:3], board=(5, 4))
    with pytest.raises(CaptureParameterError, match="board"):
        calibrate(paths, board=(1, 6))
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"not an image")
    with pytest.raises(VideoReadError, match="not an image"):
        calibrate([bad])
