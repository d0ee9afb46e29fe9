"""Tag pose candidates and the continuity resolution of the square-tag ambiguity."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from toolbox.capture import CameraModel, PoseCandidates, resolve_flips, tag_pose_candidates
from toolbox.capture.pose import quaternions_wxyz, rotation_angle, tag_object_points
from toolbox.capture.synthetic import facing_camera

CAM = CameraModel(600, 600, 320, 240)


def test_exact_corners_give_the_pose():
    R = facing_camera(0.3, 0.4, -0.2)
    t = np.array([0.05, -0.03, 0.9])
    corners = CAM.project(tag_object_points(0.08) @ R.T + t)
    cands = tag_pose_candidates(corners, CAM, 0.08)
    assert cands is not None and len(cands.errors) == 2
    np.testing.assert_allclose(cands.translations[0], t, atol=1e-6)
    assert rotation_angle(cands.rotations[0], R) < 1e-6
    assert cands.errors[0] < 1e-6 < cands.errors[1]


def _pair(R_true, R_flip, swap, errors=(0.05, 0.06)):
    rot = np.stack([R_flip, R_true] if swap else [R_true, R_flip])
    return PoseCandidates(rot, np.zeros((2, 3)), np.array(errors))


def test_resolve_flips_follows_continuity():
    rng = np.random.default_rng(0)
    n = 30
    truth = [facing_camera(0.02 * k, 0.1, 0.05) for k in range(n)]
    flipped = [facing_camera(0.02 * k, -0.1, -0.05) for k in range(n)]  # the mirrored tilt
    swapped = {0, 7, 8, 20}  # frames where the solver ranks the wrong pose first
    frames = [
        _pair(truth[k], flipped[k], k in swapped, rng.uniform(0.03, 0.06, 2)) for k in range(n)
    ]
    frames[13] = None  # a missed frame
    choice = resolve_flips(frames)
    assert choice[13] == -1
    for k in range(n):
        if frames[k] is not None:
            assert choice[k] == (1 if k in swapped else 0)
    assert resolve_flips([None, None]).tolist() == [-1, -1]


def test_clear_reprojection_wins_over_continuity():
    # a frame whose second pose reprojects 10 px worse is never chosen
    R = facing_camera(0.0, 0.5, 0.0)
    Rf = facing_camera(0.0, -0.5, 0.0)
    frames = [_pair(R, Rf, False, (0.05, 10.0)) for _ in range(5)]
    assert resolve_flips(frames).tolist() == [0] * 5


def test_quaternions_are_continuous_and_right():
    rots = Rotation.from_rotvec(np.outer(np.linspace(0, 2 * np.pi, 50), [0, 0, 1])).as_matrix()
    q = quaternions_wxyz(rots)
    assert q[0, 0] >= 0
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) > 0)  # no sign jumps
    back = Rotation.from_quat(q, scalar_first=True).as_matrix()
    np.testing.assert_allclose(back, rots, atol=1e-12)
