"""Pattern analysis of an orientation as a whole: the log map about the mean, three angles."""

import math
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from toolbox.analysis import analyze_orientation
from toolbox.dmp.quaternion_errors import OrientationFlipError, QuaternionError

RATE = 30.0  # a camera


def _noisy(rot, seed=0, degrees=0.5):
    rng = np.random.default_rng(seed)
    jitter = Rotation.from_rotvec(rng.normal(scale=math.radians(degrees), size=(len(rot), 3)))
    return (jitter * rot).as_quat(scalar_first=True)


def turn(seconds=4.0, degrees=90.0, seed=0):
    t = np.arange(0.0, seconds, 1.0 / RATE)
    u = t / seconds
    ramp = u**3 * (10 - 15 * u + 6 * u**2)
    rot = Rotation.from_rotvec(np.outer(ramp, [0.0, 0.0, math.radians(degrees)]))
    return t, _noisy(rot * Rotation.from_euler("x", 10, degrees=True), seed)


def wrist(seconds=8.0, period=1.6, degrees=20.0, seed=0, drift=0.0):
    t = np.arange(0.0, seconds, 1.0 / RATE)
    axis = np.array([0.3, 1.0, 0.0]) / math.hypot(0.3, 1.0)
    osc = Rotation.from_rotvec(
        np.outer(math.radians(degrees) * np.sin(2 * np.pi * t / period), axis)
    )
    slow = Rotation.from_rotvec(np.outer(math.radians(drift) * t / seconds, [0.0, 0.0, 1.0]))
    return t, _noisy(slow * osc * Rotation.from_euler("z", 40, degrees=True), seed)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_noisy_90_degree_turn_is_discrete(seed):
    t, q = turn(seed=seed)
    pa = analyze_orientation(t, q)
    assert pa.pattern == "discrete"
    assert pa.period is None
    assert abs(math.degrees(pa.ranges[0]) - 90.0) < 3.0
    assert "discrete" in pa.reason
    assert pa.angles.shape == (t.size, 3)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_noisy_wrist_oscillation_is_rhythmic_with_its_period(seed):
    t, q = wrist(seed=seed)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a clear call: no doubt
        pa = analyze_orientation(t, q)
    assert pa.pattern == "rhythmic"
    assert pa.period is not None and abs(pa.period - 1.6) < 0.03
    assert abs(math.degrees(pa.ranges[0]) - 40.0) < 3.0
    assert pa.significant == (True, False, False)
    # the main direction is the oscillation's axis, in the mean's frame (turned by -40 degrees
    # about z: q_mean^-1 q = anchor^-1 osc anchor), up to sign
    axis = Rotation.from_euler("z", -40, degrees=True).apply([0.3, 1.0, 0.0])
    assert abs(abs(pa.axes[0] @ axis) / np.linalg.norm(axis) - 1.0) < 0.01


def test_sign_flips_do_not_change_the_call():
    t, q = wrist()
    q = q.copy()
    q[::7] *= -1.0
    assert analyze_orientation(t, q).pattern == "rhythmic"


def test_an_oscillation_with_a_large_discrete_drift_is_discrete():
    t, q = wrist(drift=60.0)
    pa = analyze_orientation(t, q)
    assert pa.pattern == "discrete"
    assert pa.significant[1]


def test_bad_input():
    t, q = turn()
    bad = q.copy()
    flip = Rotation.from_euler("x", 180, degrees=True)
    bad[30:] = (flip * Rotation.from_quat(q[30:], scalar_first=True)).as_quat(scalar_first=True)
    with pytest.raises(OrientationFlipError, match="flip of the tracker"):
        analyze_orientation(t, bad)
    with pytest.raises(QuaternionError, match="qw, qx, qy, qz"):
        analyze_orientation(t, q[:, :3])


def test_tilt_noise_of_a_camera_does_not_turn_a_rhythmic_yaw_discrete():
    """A +-4 degree yaw wobble of an eraser, with the tag's tilt poorly observed (1.5 degrees)."""
    t = np.arange(0.0, 7.7, 1.0 / RATE)
    rng = np.random.default_rng(3)
    yaw = math.radians(4.0) * np.sin(2 * np.pi * t / 1.2)
    noise = rng.normal(size=(t.size, 3)) * np.radians([1.5, 1.5, 0.3])
    q = Rotation.from_rotvec(noise + np.outer(yaw, [0.0, 0.0, 1.0])).as_quat(scalar_first=True)
    pa = analyze_orientation(t, q)
    assert pa.pattern == "rhythmic", pa.reason
    assert pa.period is not None and abs(pa.period - 1.2) < 0.05
    assert not any(pa.significant[1:])
    assert not all(a.above_noise_floor for a in pa.analyses)
