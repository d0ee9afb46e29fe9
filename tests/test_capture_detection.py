"""TagDetector: corner positions in OpenCV's pixel convention for every refinement, bad options."""

from __future__ import annotations

import numpy as np
import pytest

from toolbox.capture import CameraModel, CaptureParameterError, TagDetector
from toolbox.capture.pose import tag_object_points
from toolbox.capture.synthetic import facing_camera, render_frames, tag_texture

CAM = CameraModel(600.0, 600.0, 320.0, 240.0)


@pytest.fixture(scope="module")
def frames():
    tag = tag_texture(0, 0.08)
    poses = [
        (facing_camera(0.2 * k, 0.3, -0.2), np.array([0.02 * k - 0.05, 0.01 * k, 0.9]))
        for k in range(6)
    ]
    images = list(render_frames(CAM, [[(tag, R, t)] for R, t in poses]))
    truth = [CAM.project(tag_object_points(0.08) @ R.T + t) for R, t in poses]
    return images, truth


@pytest.mark.parametrize(("refinement", "tol"), [("apriltag", 0.1), ("subpix", 0.1), ("none", 0.2)])
def test_corners_are_unbiased(frames, refinement, tol):
    # the AprilTag refinement reports corners +0.5 px off (the AprilTag library's pixel centres);
    # the detector takes that off, so every method agrees with the projected truth on average
    detector = TagDetector(refinement=refinement)
    offsets = np.array([detector.detect(img)[0] - c for img, c in zip(*frames, strict=True)])
    assert np.all(np.abs(offsets.reshape(-1, 2).mean(axis=0)) < tol)
    if refinement == "apriltag":
        assert np.sqrt(np.mean(offsets**2)) < 0.15


def test_duplicate_ids_keep_the_largest():
    small, big = tag_texture(3, 0.04), tag_texture(3, 0.1)
    scene = [
        (small, facing_camera(), np.array([-0.15, 0, 1.0])),
        (big, facing_camera(), np.array([0.1, 0, 1.0])),
    ]
    image = next(render_frames(CAM, [scene]))
    found = TagDetector().detect(image)
    assert list(found) == [3]
    assert found[3][:, 0].mean() > 320  # the big one, right of centre


def test_bad_options():
    with pytest.raises(CaptureParameterError, match="unknown tag family"):
        TagDetector(family="52h13")
    with pytest.raises(CaptureParameterError, match="corner refinement"):
        TagDetector(refinement="best")  # type: ignore[arg-type]
    with pytest.raises(CaptureParameterError, match="quad_sigma"):
        TagDetector(quad_sigma=-1.0)
