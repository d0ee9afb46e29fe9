"""capture_video on videos rendered with known ground truth (640x480, fx = 600, 8 cm tag, ~1 m)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from toolbox.capture import (
    CameraFileError,
    CameraModel,
    CaptureParameterError,
    GapFilledWarning,
    GapTooLongError,
    TagDetector,
    TagNotFoundError,
    VideoReadError,
    capture_video,
    open_frames,
    tag_pose_candidates,
)
from toolbox.capture.pose import rotation_angle
from toolbox.capture.synthetic import (
    Texture,
    facing_camera,
    render_frames,
    tag_texture,
    write_video,
)
from toolbox.exceptions import CaptureError

CAM = CameraModel(600.0, 600.0, 320.0, 240.0, dist=(0.0,) * 5, width=640, height=480)
SIZE = 0.08
FPS = 30.0
N = 60
TIME = np.arange(N) / FPS


def tool_path(n=N):
    t = np.arange(n) / FPS
    return np.stack(
        [0.15 * np.sin(np.pi * t), 0.08 * np.cos(np.pi * t), 1.0 + 0.1 * np.sin(2 * np.pi * t / 3)],
        1,
    )


def tool_rotations(n=N, tilt=(0.35, 0.2)):
    return np.array([facing_camera(0.3 * np.sin(k / 10), *tilt) for k in range(n)])


def make_video(path, scenes, seed=1, fourcc="MJPG"):
    frames = render_frames(CAM, scenes, blur_sigma=0.5, noise_sigma=2.0, seed=seed)
    write_video(path, frames, FPS, fourcc=fourcc)
    return path


def rms(err):
    return float(np.sqrt(np.mean(np.sum(np.atleast_2d(err) ** 2, axis=1))))


@pytest.fixture(scope="module")
def tag0():
    return tag_texture(0, SIZE)


@pytest.fixture(scope="module")
def path_video(tmp_path_factory, tag0):
    P, R = tool_path(), tool_rotations()
    return make_video(
        tmp_path_factory.mktemp("v") / "path.avi", [[(tag0, R[k], P[k])] for k in range(N)]
    )


def test_accuracy_on_a_known_path(path_video):
    res = capture_video(path_video, CAM, tag_size=SIZE, orientation=True)
    demo = res.demonstration
    assert demo.names == ("x", "y", "z", "qw", "qx", "qy", "qz")
    assert res.n_frames == N and res.detected.all() and not res.missing_frames
    np.testing.assert_allclose(demo.t, TIME, atol=1e-9)
    err = demo.Y[:, :3] - tool_path()
    assert rms(err) < 3e-3  # the bar: 3 mm RMS in 3-D at 1 m
    assert np.sqrt(np.mean(err[:, :2] ** 2)) < 1e-3  # lateral under 1 mm
    angles = (
        Rotation.from_quat(demo.Y[:, 3:], scalar_first=True).inv()
        * Rotation.from_matrix(tool_rotations())
    ).magnitude()
    assert np.degrees(angles.max()) < 5.0
    assert np.nanmax(res.reprojection_error) < 1.0


def test_refinement_matters(path_video):
    # without corner refinement the depth error is several times larger (the issue: ~17 mm vs ~2 mm)
    plain = capture_video(path_video, CAM, tag_size=SIZE, refinement="none")
    fine = capture_video(path_video, CAM, tag_size=SIZE)
    e_plain = rms(plain.demonstration.Y - tool_path())
    e_fine = rms(fine.demonstration.Y - tool_path())
    assert e_plain > 2 * e_fine


def test_mp4_and_image_folder(tmp_path, tag0):
    n = 20
    P, R = tool_path(n), tool_rotations(n)
    scenes = [[(tag0, R[k], P[k])] for k in range(n)]
    video = make_video(tmp_path / "clip.mp4", scenes, fourcc="mp4v")
    res = capture_video(video, CAM, tag_size=SIZE)
    assert rms(res.demonstration.Y - P) < 3e-3
    folder = tmp_path / "frames"
    folder.mkdir()
    for k, frame in enumerate(render_frames(CAM, scenes, noise_sigma=2.0)):
        cv2.imwrite(str(folder / f"img{k}.png"), frame)  # natural order: img2 before img10
    res = capture_video(folder, CAM, tag_size=SIZE, fps=FPS)
    np.testing.assert_allclose(res.demonstration.t, np.arange(n) / FPS)
    assert rms(res.demonstration.Y - P) < 3e-3
    with pytest.raises(CaptureParameterError, match="frame rate"):
        capture_video(folder, CAM, tag_size=SIZE)


def occluded_scenes(tag0, hidden):
    """The path, with a grey card covering the tag in the ``hidden`` frames."""
    P, R = tool_path(), tool_rotations()
    card = Texture(np.full((8, 8), 90, np.uint8), 0.2, 0.2)
    scenes = []
    for k in range(N):
        scene = [(tag0, R[k], P[k])]
        if k in hidden:
            scene.append((card, facing_camera(), P[k] - [0, 0, 0.1]))
        scenes.append(scene)
    return scenes


@pytest.fixture(scope="module")
def occluded_video(tmp_path_factory, tag0):
    hidden = {0, 1, *range(20, 24), 58, 59}
    return make_video(tmp_path_factory.mktemp("o") / "occluded.avi", occluded_scenes(tag0, hidden))


def test_occluded_frames_are_reported_and_filled(occluded_video):
    with pytest.warns(GapFilledWarning, match=r"frames 20-23 \(0\.167 s\)"):
        res = capture_video(occluded_video, CAM, tag_size=SIZE)
    assert np.flatnonzero(res.filled_samples).tolist() == [18, 19, 20, 21]  # frames 20-23
    assert res.missing_frames == (0, 1, 20, 21, 22, 23, 58, 59)
    assert [(g.start, g.stop) for g in res.filled_gaps] == [(20, 24)]
    assert res.filled_gaps[0].duration == pytest.approx(5 / FPS)
    demo = res.demonstration
    # leading and trailing misses are trimmed; time restarts at the first detection
    assert demo.n_samples == 56 and res.start_time == pytest.approx(2 / FPS)
    np.testing.assert_allclose(demo.t, TIME[2:58] - TIME[2], atol=1e-9)
    err = demo.Y - tool_path()[2:58]
    assert rms(err[18:22]) < 5e-3  # the spline through the gap (frames 20-23)


def test_long_gaps_fail_or_split(occluded_video):
    with pytest.raises(GapTooLongError, match="frames 20-23") as info:
        capture_video(occluded_video, CAM, tag_size=SIZE, max_gap_s=0.1)
    assert info.value.gaps == [(20, 24, pytest.approx(5 / FPS))]
    res = capture_video(occluded_video, CAM, tag_size=SIZE, max_gap_s=0.1, long_gaps="split")
    assert [d.n_samples for d in res.segments] == [18, 34]
    assert res.demonstration is res.segments[1] and not res.filled_gaps
    assert res.demonstration.t[0] == pytest.approx(22 / FPS)  # frame 24, from the first detection


def test_flipped_pose_frames_are_resolved(tmp_path, tag0):
    # a nearly frontal small tag: the solver ranks the mirrored pose first in some frames
    n = 90
    P, R = tool_path(n), tool_rotations(n, tilt=(0.2, 0.1))
    video = make_video(tmp_path / "flip.avi", [[(tag0, R[k], P[k])] for k in range(n)])
    detector = TagDetector()
    raw = []
    for frame in open_frames(video):
        cands = tag_pose_candidates(detector.detect(frame.image)[0], CAM, SIZE)
        raw.append(rotation_angle(cands.rotations[0], R[frame.number]))
    assert np.degrees(max(raw)) > 15  # the solver's first choice is flipped somewhere
    res = capture_video(video, CAM, tag_size=SIZE, orientation=True)
    assert res.flips_resolved
    q = res.demonstration.Y[:, 3:]
    angles = (Rotation.from_quat(q, scalar_first=True).inv() * Rotation.from_matrix(R)).magnitude()
    assert np.degrees(angles.max()) < 8.0


@pytest.fixture(scope="module")
def two_tag_video(tmp_path_factory, tag0):
    P0, R0 = tool_path(), tool_rotations()
    P1 = P0[::-1] * [1, -1, 1] + [0, 0, 0.1]
    tag1 = tag_texture(1, 0.1)
    scenes = [
        [(tag0, R0[k], P0[k]), (tag1, facing_camera(0.1, -0.2, 0.3), P1[k])] for k in range(N)
    ]
    return make_video(tmp_path_factory.mktemp("t") / "two.avi", scenes), P0, P1


def test_two_tags_in_view(two_tag_video):
    video, P0, P1 = two_tag_video
    res0 = capture_video(video, CAM, tag_size=SIZE, tag_id=0)
    res1 = capture_video(video, CAM, tag_size=0.1, tag_id=1)
    assert rms(res0.demonstration.Y - P0) < 3e-3
    assert rms(res1.demonstration.Y - P1) < 3e-3


def test_reference_tag_defines_the_task_frame(tmp_path, tag0):
    # a board tilted towards the camera; the tool tag moves 2 cm above it
    R_ref = facing_camera(0.05, 0.3, -0.2)
    t_ref = np.array([-0.2, 0.1, 1.05])
    origin = np.array([0.15, 0.1, 0.0])  # task origin in the reference tag's frame
    s = np.linspace(0, 1, N)
    task = np.stack([0.3 * s, 0.1 * np.sin(4 * np.pi * s), np.full(N, 0.02)], 1)
    cam_pts = (task + origin) @ R_ref.T + t_ref
    ref = tag_texture(1, 0.1)
    scenes = [[(ref, R_ref, t_ref), (tag0, R_ref, cam_pts[k])] for k in range(N)]
    video = make_video(tmp_path / "ref.avi", scenes)
    res = capture_video(
        video,
        CAM,
        tag_size=SIZE,
        reference_tag_id=1,
        reference_tag_size=0.1,
        reference_origin=origin,
    )
    assert res.frame == "reference" and res.reference is not None
    assert res.reference.n_frames == N and res.reference.spread < 2e-3
    err = res.demonstration.Y - task
    # two tags' errors add up: in the board plane under 2 mm, 3-D (mostly the normal) under 5 mm
    assert np.sqrt(np.mean(err[:, :2] ** 2)) < 2e-3
    assert rms(err) < 5e-3
    with pytest.raises(TagNotFoundError, match="reference tag id 7"):
        capture_video(video, CAM, tag_size=SIZE, reference_tag_id=7)


def test_no_tag_and_wrong_id(tmp_path, path_video):
    blank = make_video(tmp_path / "blank.avi", [[] for _ in range(5)])
    with pytest.raises(TagNotFoundError, match="not seen in any of the 5 frame") as info:
        capture_video(blank, CAM, tag_size=SIZE)
    assert info.value.seen_ids == []
    with pytest.raises(TagNotFoundError, match=r"ids seen: \[0\]"):
        capture_video(path_video, CAM, tag_size=SIZE, tag_id=3)


def test_unreadable_files(tmp_path, path_video):
    junk = tmp_path / "junk.avi"
    junk.write_bytes(np.random.default_rng(0).integers(0, 256, 4096, dtype=np.uint8).tobytes())
    empty = tmp_path / "empty.mp4"
    empty.write_bytes(b"")
    for bad, match in [(junk, "not a video"), (empty, "empty"), (tmp_path / "none.avi", "no such")]:
        with pytest.raises(VideoReadError, match=match):
            capture_video(bad, CAM, tag_size=SIZE)
    # a truncated recording (its container still announces every frame) is refused, not
    # silently cut short
    data = path_video.read_bytes()
    for share in (0.4, 0.5):
        cut = tmp_path / f"cut{share}.avi"
        cut.write_bytes(data[: int(len(data) * share)])
        with pytest.raises(VideoReadError, match=r"only \d+ of the \d+ frames .* truncated"):
            capture_video(cut, CAM, tag_size=SIZE)


def test_bad_parameters(path_video):
    for kwargs, match in [
        ({"tag_size": -0.08}, "tag_size"),
        ({"tag_size": SIZE, "tag_id": -1}, "tag_id"),
        ({"tag_size": SIZE, "reference_tag_id": 0}, "must differ"),
        ({"tag_size": SIZE, "fps": 0.0}, "fps"),
        ({"tag_size": SIZE, "max_gap_s": -1.0}, "max_gap_s"),
        ({"tag_size": SIZE, "long_gaps": "skip"}, "long_gaps"),
        ({"tag_size": SIZE, "reference_origin": (0, 0)}, "reference_origin"),
        ({"tag_size": SIZE, "reference_origin": (0.1, 0, 0)}, "need a reference_tag_id"),
        ({"tag_size": SIZE, "max_gap_s": "long"}, "max_gap_s"),
        ({"tag_size": SIZE, "refinement": "magic"}, "refinement"),
    ]:
        with pytest.raises(CaptureParameterError, match=match):
            capture_video(path_video, CAM, **kwargs)
    with pytest.raises(CameraFileError, match="calibrated for 1280x720"):
        capture_video(
            path_video, CameraModel(600, 600, 320, 240, width=1280, height=720), tag_size=SIZE
        )
    assert issubclass(CaptureParameterError, CaptureError)


def test_progress_and_fps_override(path_video):
    calls = []
    res = capture_video(
        path_video, CAM, tag_size=SIZE, fps=60.0, progress=lambda d, t: calls.append((d, t))
    )
    assert calls[-1] == (N, N) and len(calls) == N
    np.testing.assert_allclose(res.demonstration.t, np.arange(N) / 60.0)


def test_lens_distortion_is_corrected(tmp_path, tag0):
    # render through an ideal pinhole, then warp the frames as a barrel-distorting lens would
    n = 20
    bent = CameraModel(600.0, 600.0, 320.0, 240.0, dist=(-0.25, 0.08, 0.0, 0.0, 0.0))
    grid = np.stack(np.meshgrid(np.arange(640.0), np.arange(480.0)), -1).reshape(-1, 1, 2)
    ideal = cv2.undistortPoints(grid, bent.matrix, bent.dist_coeffs, P=bent.matrix)
    map_xy = ideal.reshape(480, 640, 2).astype(np.float32)
    P, R = tool_path(n), tool_rotations(n)
    P[:, 0] += 0.12  # off centre, where the distortion is strong
    frames = render_frames(CAM, [[(tag0, R[k], P[k])] for k in range(n)], noise_sigma=2.0)
    warped = (cv2.remap(f, map_xy[..., 0], map_xy[..., 1], cv2.INTER_LINEAR) for f in frames)
    video = tmp_path / "bent.avi"
    write_video(video, warped, FPS)
    with_dist = capture_video(video, bent, tag_size=SIZE)
    without = capture_video(video, CameraModel(600.0, 600.0, 320.0, 240.0), tag_size=SIZE)
    err = with_dist.demonstration.Y - P
    # curved edges cost some depth accuracy (measured 0.5 mm lateral, 2.9 mm in depth, RMS)
    assert np.sqrt(np.mean(err[:, :2] ** 2)) < 1e-3 and rms(err) < 4e-3
    assert rms(without.demonstration.Y - P) > 3 * rms(err)  # measured 23 mm
