"""Camera files: JSON and OpenCV YAML/XML, validation, projection."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from toolbox.capture import CameraFileError, CameraModel, load_camera
from toolbox.exceptions import CaptureError, FileFormatError


def test_json_round_trip(tmp_path):
    cam = CameraModel(
        600.0, 610.0, 320.5, 239.5, dist=(0.1, -0.05, 0.001, 0.002, 0.01), width=640, height=480
    )
    cam.save(tmp_path / "cam.json")
    assert load_camera(tmp_path / "cam.json") == cam


@pytest.mark.parametrize("suffix", [".yml", ".xml"])
def test_opencv_file(tmp_path, suffix):
    path = str(tmp_path / f"cam{suffix}")
    K = np.array([[612.0, 0, 331.0], [0, 608.0, 242.0], [0, 0, 1]])
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", 640)
    fs.write("image_height", 480)
    fs.write("camera_matrix", K)
    fs.write("distortion_coefficients", np.array([[0.1, -0.2, 0.0, 0.001, 0.05]]))
    fs.release()
    cam = load_camera(path)
    np.testing.assert_allclose(cam.matrix, K)
    assert cam.dist == pytest.approx((0.1, -0.2, 0.0, 0.001, 0.05))
    assert (cam.width, cam.height) == (640, 480)


def test_project_matches_pinhole():
    cam = CameraModel(600, 500, 320, 240)
    uv = cam.project([[0.1, -0.2, 2.0]])
    np.testing.assert_allclose(uv, [[320 + 600 * 0.05, 240 - 500 * 0.1]], atol=1e-9)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("{", "not valid JSON"),
        ("[1, 2]", "JSON object"),
        ('{"fx": 600, "fy": 600, "cx": 320}', "missing key"),
        ('{"fx": -1, "fy": 600, "cx": 320, "cy": 240}', "positive"),
        ('{"fx": 600, "fy": 600, "cx": 320, "cy": 240, "dist": [1, 2, 3]}', "dist must hold"),
        ('{"fx": "a", "fy": 600, "cx": 320, "cy": 240}', "finite number"),
        ('{"fx": true, "fy": 600, "cx": 320, "cy": 240}', "finite number"),
    ],
)
def test_bad_json(tmp_path, text, match):
    path = tmp_path / "cam.json"
    path.write_text(text)
    with pytest.raises(CameraFileError, match=match):
        load_camera(path)


def test_missing_unknown_and_broken_files(tmp_path):
    with pytest.raises(CameraFileError, match="no such file") as info:
        load_camera(tmp_path / "nope.json")
    assert isinstance(info.value, CaptureError) and isinstance(info.value, FileFormatError)
    (tmp_path / "cam.txt").write_text(json.dumps({"fx": 1}))
    with pytest.raises(CameraFileError, match="unknown suffix"):
        load_camera(tmp_path / "cam.txt")
    (tmp_path / "bad.yml").write_text("camera_matrix: [1, 2")
    with pytest.raises(CameraFileError, match="OpenCV YAML/XML"):
        load_camera(tmp_path / "bad.yml")
    (tmp_path / "nomat.yml").write_text("%YAML:1.0\n---\nimage_width: 640\n")
    with pytest.raises(CameraFileError, match="camera_matrix"):
        load_camera(tmp_path / "nomat.yml")
