"""The bundled sample video: small, complete, and its capture matches the path it was made from."""

from __future__ import annotations

import numpy as np

from toolbox._resources import data_dir
from toolbox.capture import capture_video, load_camera
from toolbox.demonstration import Demonstration

SAMPLES = data_dir("samples")


def test_sample_files():
    video = SAMPLES / "wipe_mode1.mp4"
    assert video.stat().st_size < 5 * 1024**2
    assert (SAMPLES / "README.md").is_file()
    cam = load_camera(SAMPLES / "wipe_camera.json")
    assert (cam.width, cam.height, cam.fx) == (640, 480, 600.0)


def test_sample_capture_matches_the_truth():
    truth = Demonstration.from_csv(SAMPLES / "wipe_mode1_truth.csv")
    res = capture_video(
        SAMPLES / "wipe_mode1.mp4",
        SAMPLES / "wipe_camera.json",
        tag_size=0.08,
        reference_tag_id=1,
        reference_tag_size=0.1,
        reference_origin=(0.1, 0.08, 0.0),
    )
    demo = res.demonstration
    assert res.frame == "reference" and res.n_frames == truth.n_samples
    assert demo.names == ("x", "y", "z")
    assert demo.n_samples == truth.n_samples  # the tool tag is seen in every frame
    np.testing.assert_allclose(demo.t, truth.t, atol=1e-6)
    err = demo.Y - truth.Y
    plane = np.sqrt(np.mean(err[:, :2] ** 2, axis=0))
    assert np.all(plane < 2e-3)  # measured 0.7 mm RMS in x and in y, with motion blur
    assert np.sqrt(np.mean(err[:, 2] ** 2)) < 10e-3  # along the board normal: measured 6.4 mm
