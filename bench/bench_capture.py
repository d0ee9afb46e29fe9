"""Capture speed on 640 x 480 video, one core: frames per second against real time (30 fps).

    .venv/bin/python bench/bench_capture.py [--frames 150] [--repeats 3]

Side by side in one run, on the same videos:

- ``decode only``: reading and converting the frames (the floor);
- ``capture_video`` end to end (decode, detect with AprilTag corner refinement, pose, flips, gaps)
  on a rendered 640 x 480 MJPG clip of an 8 cm tag at about 1 m, and on the bundled MP4 sample
  (two tags, task frame);
- the detector alone with each corner refinement (``apriltag``, ``subpix``, ``none``) and with the
  AprilTag quad search unblurred (``quad_sigma = 0``), on decoded frames and on uncompressed noisy
  frames, with the 3-D position RMS error against the rendered truth.

One core: OpenCV's thread pool is set to 1 thread and the process is pinned to one CPU. Figures are
medians over the repeats.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np

from toolbox.capture import CameraModel, CaptureResult, TagDetector, capture_video, open_frames
from toolbox.capture.pose import tag_pose_candidates
from toolbox.capture.synthetic import facing_camera, render_frames, tag_texture, write_video

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = ROOT / "data" / "samples"
CAM = CameraModel(600.0, 600.0, 320.0, 240.0, dist=(0.0,) * 5, width=640, height=480)
REAL_TIME = 30.0


def one_core() -> str:
    cv2.setNumThreads(1)
    if hasattr(os, "sched_setaffinity"):
        cpu = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        return f"pinned to CPU {cpu}, cv2 threads = {cv2.getNumThreads()}"
    return f"cv2 threads = {cv2.getNumThreads()}"


def path(n: int) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(n) / 30.0
    P = np.stack(
        [0.15 * np.sin(np.pi * t), 0.08 * np.cos(np.pi * t), 1.0 + 0.1 * np.sin(2 * np.pi * t / 3)],
        1,
    )
    R = np.array([facing_camera(0.3 * np.sin(k / 10), 0.35, 0.2) for k in range(n)])
    return P, R


def timed(fn: Callable[[], object], repeats: int) -> tuple[float, object]:
    """Median wall time [s] over the repeats, and the last result."""
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def detector_run(frames: list[np.ndarray], truth: np.ndarray, **kwargs: object) -> float:
    """Detect + pose on every frame; the 3-D RMS position error [m] (NaN if a frame is missed)."""
    detector = TagDetector(**kwargs)  # type: ignore[arg-type]
    errors = []
    for frame, p in zip(frames, truth, strict=True):
        tags = detector.detect(frame)
        if 0 not in tags:
            return float("nan")
        cands = tag_pose_candidates(tags[0], CAM, 0.08)
        errors.append(np.inf if cands is None else np.linalg.norm(cands.translations[0] - p))
    return float(np.sqrt(np.mean(np.square(errors))))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=150)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(f"one core: {one_core()}; OpenCV {cv2.__version__}")
    print(f"{args.frames} rendered frames; medians of {args.repeats} repeats")
    n = args.frames
    P, R = path(n)
    tag = tag_texture(0, 0.08)
    scenes = [[(tag, R[k], P[k])] for k in range(n)]
    raw = list(render_frames(CAM, scenes, blur_sigma=0.5, noise_sigma=2.0, seed=1))
    rows: list[tuple[str, int, float, float | None]] = []
    with tempfile.TemporaryDirectory() as tmp:
        video = Path(tmp) / "clip.avi"
        write_video(video, raw, 30.0)
        decoded = [f.image for f in open_frames(video)]
        t, _ = timed(lambda: sum(1 for _ in open_frames(video)), args.repeats)
        rows.append(("decode only, MJPG 640x480", n, t, None))
        t, res = timed(lambda: capture_video(video, CAM, tag_size=0.08), args.repeats)
        assert isinstance(res, CaptureResult)
        err = float(np.sqrt(np.mean(np.sum((res.demonstration.Y - P) ** 2, axis=1))))
        rows.append(("capture_video, MJPG, 1 tag", n, t, err))
    sample = SAMPLE / "wipe_mode1.mp4"
    if sample.is_file():
        m = sum(1 for _ in open_frames(sample))
        t, _ = timed(lambda: sum(1 for _ in open_frames(sample)), args.repeats)
        rows.append(("decode only, sample MP4", m, t, None))

        def sample_capture() -> object:
            return capture_video(
                sample, SAMPLE / "wipe_camera.json", tag_size=0.08, reference_tag_id=1,
                reference_tag_size=0.1,
            )  # fmt: skip

        t, _ = timed(sample_capture, args.repeats)
        rows.append(("capture_video, sample MP4, 2 tags + task frame", m, t, None))
    for name, frames in (("decoded MJPG", decoded), ("uncompressed noisy", raw)):
        for label, kw in (
            ("apriltag", {}),
            ("apriltag, quad_sigma=0", {"quad_sigma": 0.0}),
            ("subpix", {"refinement": "subpix"}),
            ("none", {"refinement": "none"}),
        ):
            t, e = timed(lambda frames=frames, kw=kw: detector_run(frames, P, **kw), args.repeats)
            rows.append((f"detect+pose {label}, {name}", n, t, float(e)))  # type: ignore[arg-type]

    print(f"\n{'what':56s} {'fps':>8s} {'x real time':>12s} {'ms/frame':>9s} {'3-D RMS':>9s}")
    for label, frames_n, seconds, error in rows:
        fps = frames_n / seconds
        err = "" if error is None else f"{1000 * error:6.2f} mm"
        print(f"{label:56s} {fps:8.1f} {fps / REAL_TIME:12.2f} {1000 / fps:9.2f} {err:>9s}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
