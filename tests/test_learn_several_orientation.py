"""learn([demo, ...]) with an orientation: aligned, in one hemisphere, the mean rotation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import toolbox as tb
from toolbox.learning.several_orientation import align_orientations, mean_rotation


def _turn(seed: int, duration: float) -> tb.Demonstration:
    """A 60 deg (+-5) minimum-jerk turn about a tilted axis and a reach in x, 30 Hz, 1 mm noise;
    the quaternion's sign flips at random samples (as trackers do)."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration + 1e-9, 1.0 / 30.0)
    s = t / t[-1]
    shape = 10 * s**3 - 15 * s**4 + 6 * s**5
    angle = np.radians(60.0 + rng.uniform(-5.0, 5.0)) * shape
    axis = np.array([0.2, 0.1, 1.0]) / np.linalg.norm([0.2, 0.1, 1.0])
    start = Rotation.from_euler("x", 20.0, degrees=True)
    q = (start * Rotation.from_rotvec(angle[:, None] * axis)).as_quat(scalar_first=True)
    q *= np.where(rng.random(t.size) < 0.1, -1.0, 1.0)[:, None]
    x = rng.uniform(0.25, 0.35) * shape + rng.normal(0.0, 0.001, t.size)
    return tb.Demonstration(t, np.column_stack([x, q]), ("x", "qw", "qx", "qy", "qz"))


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Rotation angle between unit quaternions, sample by sample [rad]."""
    return 2.0 * np.arccos(np.clip(np.abs(np.sum(a * b, axis=-1)), 0.0, 1.0))


def test_the_mean_rotation_is_scipys_chordal_mean_whatever_the_signs() -> None:
    rng = np.random.default_rng(3)
    steps = np.outer(np.arange(7), [0.3, 0.2, 0.1])  # a slow turn along time
    base = Rotation.random(random_state=4) * Rotation.from_rotvec(steps)
    Q = np.stack(
        [(base * Rotation.from_rotvec(rng.normal(0, 0.2, (7, 3)))).as_quat(scalar_first=True)
         for _ in range(5)]
    )  # fmt: skip
    flipped = Q * np.where(rng.random((5, 7)) < 0.5, -1.0, 1.0)[:, :, None]
    mean = mean_rotation(flipped)
    for j in range(7):
        ref = Rotation.from_quat(Q[:, j], scalar_first=True).mean().as_quat(scalar_first=True)
        assert _angle(mean[j], ref) < 1e-6
    assert np.all(np.sum(mean[1:] * mean[:-1], axis=1) >= 0)  # continuous along time


def test_aligned_orientations_share_one_hemisphere_and_the_time_base() -> None:
    demos = [_turn(i, d) for i, d in enumerate((2.0, 2.4, 1.8))]
    recs = [(d.t, d.Y[:, 1:]) for d in demos]
    rel = np.linspace(0.0, 2.0, 61)
    Q = align_orientations(recs, "discrete", rel)
    assert Q.shape == (3, 61, 4)
    assert np.allclose(np.linalg.norm(Q, axis=2), 1.0, atol=1e-9)
    assert np.all(np.einsum("ntk,mtk->nmt", Q, Q) > 0)  # every pair, every sample: same side
    # time normalisation: each recording's start and end orientation are kept (1e-6 rad)
    for q_i, d in zip(Q, demos, strict=True):
        assert _angle(q_i[0], d.Y[0, 1:]) < 1e-6 and _angle(q_i[-1], d.Y[-1, 1:]) < 1e-6


@pytest.fixture(scope="module")
def several() -> tuple[list[tb.Demonstration], tb.Skill]:
    demos = [_turn(i, d) for i, d in enumerate((2.0, 2.3, 1.9, 2.1))]
    return demos, tb.learn(demos, budget=5, seed=0)


def test_several_recordings_with_an_orientation_give_one_skill_of_the_mean_rotation(
    several, tmp_path
) -> None:
    demos, skill = several
    assert skill.orientation is not None and skill.orientation.pattern == "discrete"
    assert "called so by 4 of 4 recordings" in skill.orientation.analysis
    assert skill["x"].pattern == "discrete" and len(skill["x"].members) == 4
    rep = skill.reproduce()
    q_rep = rep.Y[:, [rep.index(n) for n in ("qw", "qx", "qy", "qz")]]
    # the reproduction ends at the mean of the recordings' final orientations (0.5 deg)
    finals = Rotation.from_quat(np.stack([d.Y[-1, 1:] for d in demos]), scalar_first=True)
    assert np.degrees(_angle(q_rep[-1], finals.mean().as_quat(scalar_first=True))) < 0.5
    # closer to the mean rotation than the recordings are to each other (RMS angle)
    rel = skill.t - skill.t[0]
    Q = align_orientations([(d.t, d.Y[:, 1:]) for d in demos], "discrete", rel)
    mean = mean_rotation(Q)
    at = np.interp(rel, rep.t - rep.t[0], np.arange(rep.t.size)).round().astype(int)
    to_mean = np.sqrt(np.mean(_angle(q_rep[at], mean) ** 2))
    between = np.mean(
        [np.sqrt(np.mean(_angle(Q[i], Q[j]) ** 2)) for i in range(4) for j in range(i + 1, 4)]
    )
    assert to_mean < between, (np.degrees(to_mean), np.degrees(between))
    skill.save(tmp_path / "s.json")
    back = tb.load_skill(tmp_path / "s.json")
    assert back.orientation is not None
    assert np.allclose(back.reproduce().Y, rep.Y, atol=1e-12)


def _wave(seed: int, period: float) -> tb.Demonstration:
    """A +-25 deg oscillation about a tilted axis, 4 s at 50 Hz, the phase and period per seed."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 4.0 + 1e-9, 1.0 / 50.0)
    angle = np.radians(25.0) * np.sin(2 * np.pi * t / period + rng.uniform(0, 2 * np.pi))
    axis = np.array([1.0, 0.3, 0.2]) / np.linalg.norm([1.0, 0.3, 0.2])
    start = Rotation.from_euler("y", 30.0, degrees=True)
    q = (start * Rotation.from_rotvec(angle[:, None] * axis)).as_quat(scalar_first=True)
    return tb.Demonstration(t, q, ("qw", "qx", "qy", "qz"))


def test_a_rhythmic_orientation_is_phase_aligned_before_it_is_averaged() -> None:
    """Periods 0.9-1.1 s, random phases: aligned, the recordings agree to a few degrees, so
    their mean keeps the oscillation (unaligned, random phases would average it away)."""
    demos = [_wave(i, p) for i, p in enumerate((1.0, 0.9, 1.1))]
    rel = np.linspace(0.0, 4.0, 201)
    Q = align_orientations([(d.t, d.Y) for d in demos], "rhythmic", rel)
    spread = np.degrees(np.sqrt(np.mean(_angle(Q[1:], Q[0][None]) ** 2)))
    assert spread < 5.0, spread
    mean = mean_rotation(Q)
    centre = Rotation.from_quat(mean, scalar_first=True).mean()
    swing = np.degrees(_angle(mean, centre.as_quat(scalar_first=True)[None]))
    assert swing.max() > 20.0, swing.max()  # the mean still swings +-25 deg
    skill = tb.learn(demos, budget=5, seed=0)
    assert skill.orientation is not None and skill.orientation.pattern == "rhythmic"
    assert skill.dimensions == ()
