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
    """A +-25 deg oscillation about a tilted axis, 6 s at 50 Hz, the phase and period per seed.

    5.5 to 6.7 periods: a rhythmic demonstration shows at least 4 whole cycles.
    """
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 6.0 + 1e-9, 1.0 / 50.0)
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


# --- the spread of the orientation: member quaternion DMPs, band and samples ----------------------
_AXES = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0]])


def _offset_turns(spread_deg: float) -> list[tb.Demonstration]:
    """Four 60 deg (+-5) turns, each turned as a whole by ``spread_deg`` about +-x or +-y (world
    frame); random sign flips, 30 Hz."""
    out = []
    for i, axis in enumerate(_AXES):
        d = _turn(10 + i, 2.0)
        offset = Rotation.from_rotvec(np.radians(spread_deg) * axis)
        q = (offset * Rotation.from_quat(d.Y[:, 1:], scalar_first=True)).as_quat(scalar_first=True)
        q *= np.where(np.random.default_rng(i).random(d.t.size) < 0.1, -1.0, 1.0)[:, None]
        out.append(tb.Demonstration(d.t, np.column_stack([d.Y[:, :1], q]), d.names))
    return out


def _recorded_spread(demos: list[tb.Demonstration], rel: np.ndarray) -> np.ndarray:
    """The recordings' RMS angle about their chordal mean per sample (ddof 1) [rad]."""
    Q = align_orientations([(d.t, d.Y[:, 1:]) for d in demos], "discrete", rel)
    mean = mean_rotation(Q)
    return np.sqrt(np.sum(_angle(Q, mean[None]) ** 2, axis=0) / (len(demos) - 1))


@pytest.fixture(scope="module")
def spreads() -> dict[float, tuple[list[tb.Demonstration], tb.Skill]]:
    out = {}
    for spread in (5.0, 10.0):
        demos = _offset_turns(spread)
        out[spread] = (demos, tb.learn(demos, budget=5, seed=0))
    return out


def _q(d: tb.Demonstration) -> np.ndarray:
    return d.Y[:, [d.index(n) for n in ("qw", "qx", "qy", "qz")]]


def test_the_orientation_band_is_as_wide_as_the_recordings_spread(spreads) -> None:
    """Band half-width in angle = 2 x the recordings' RMS angle about their mean, within a factor
    1.25 either way (the members are DMP fits of the aligned recordings, not the recordings)."""
    halves = {}
    for spread, (demos, skill) in spreads.items():
        o = skill.orientation
        assert o is not None and len(o.members) == 4
        assert all(m.nfs == o.nfs and m.alpha_z == o.alpha_z for m in o.members)
        low, high = skill.band()
        half = _angle(_q(low), _q(high)) / 2.0
        recorded = 2.0 * _recorded_spread(demos, skill.t - skill.t[0])
        ratio = half / recorded
        assert np.all((ratio > 0.8) & (ratio < 1.25)), (spread, ratio.min(), ratio.max())
        assert np.degrees(half.min()) > 0.5 * spread  # 4 recordings +-a: about 2.3 a
        halves[spread] = float(np.median(half))
        # the reproduction (the mean model) lies inside: within the half-width of both bounds
        rep = _q(skill.reproduce())
        assert np.all(_angle(rep, _q(low)) < 1.25 * half + 1e-3)
        # a new goal orientation: every member turns to it, so the band keeps its width at the
        # start (each recording's own start) and closes on the goal (0.1 deg)
        goal = Rotation.from_rotvec([0.0, 0.0, 0.2]) * Rotation.from_quat(o.goal, scalar_first=True)
        g = goal.as_quat(scalar_first=True)
        low_g, high_g = skill.band(goal={"q": g})
        width_g = np.degrees(_angle(_q(low_g), _q(high_g)))
        assert width_g[0] > spread and width_g[-1] < 0.1, (width_g[0], width_g[-1])
        assert np.degrees(_angle(_q(low_g)[-1], g)) < 0.1
        for b in (low, high, low_g, high_g):
            assert np.abs(np.linalg.norm(_q(b), axis=1) - 1.0).max() < 1e-9
    assert 1.6 < halves[10.0] / halves[5.0] < 2.4, halves


def test_orientation_samples_are_unit_seeded_and_spread(spreads) -> None:
    _, skill = spreads[10.0]
    rep = _q(skill.reproduce())
    draws = skill.sample(4, seed=7)
    again = skill.sample(4, seed=7)
    other = skill.sample(4, seed=8)
    for a, b in zip(draws, again, strict=True):
        assert np.array_equal(a.Y, b.Y)
    assert not np.array_equal(draws[0].Y, other[0].Y)
    off = [float(np.degrees(_angle(_q(s), rep).max())) for s in draws]
    # the weights' spread (the turns' shapes, rotated +-10 deg) moves the samples, by less than
    # the band's half-width (the samples keep the mean's start and goal)
    assert max(off) > 0.5 and max(off) < 25.0, off
    for s in draws:
        assert np.abs(np.linalg.norm(_q(s), axis=1) - 1.0).max() < 1e-9
        assert s.names == skill.names


def test_orientation_members_round_trip_and_older_files_load_without(spreads, tmp_path) -> None:
    import json

    _, skill = spreads[5.0]
    skill.save(tmp_path / "s.json")
    back = tb.load_skill(tmp_path / "s.json")
    assert back.orientation is not None and len(back.orientation.members) == 4
    assert back.to_dict() == skill.to_dict()
    for a, b in zip(back.band(), skill.band(), strict=True):
        assert np.array_equal(a.Y, b.Y)
    for a, b in zip(back.sample(2, seed=3), skill.sample(2, seed=3), strict=True):
        assert np.array_equal(a.Y, b.Y)
    # a file written before the orientation kept members: loads with none, a band of zero width
    data = json.loads((tmp_path / "s.json").read_text())
    del data["orientation"]["members"]
    (tmp_path / "old.json").write_text(json.dumps(data))
    old = tb.load_skill(tmp_path / "old.json")
    assert old.orientation is not None and old.orientation.members == ()
    low, high = old.band()
    assert np.array_equal(_q(low), _q(high))
    assert np.array_equal(_q(low), _q(old.reproduce()))
    # members that do not match the mean model are refused, naming the field
    data = json.loads((tmp_path / "s.json").read_text())
    data["orientation"]["members"][1]["nfs"] += 1
    (tmp_path / "bad.json").write_text(json.dumps(data))
    with pytest.raises(tb.exceptions.SkillFileError, match=r"orientation\.members\[1\]"):
        tb.load_skill(tmp_path / "bad.json")


def test_an_orientation_member_of_another_kind_is_refused(spreads) -> None:
    from dataclasses import replace

    _, skill = spreads[5.0]
    o = skill.orientation
    assert o is not None
    with pytest.raises(tb.exceptions.InvalidParameterError, match="every member"):
        replace(o, members=(skill["x"].dmp,))


def test_a_one_recording_orientation_skill_is_unchanged() -> None:
    demo = _offset_turns(5.0)[0]
    skill = tb.learn(demo, budget=5, seed=0)
    assert skill.orientation is not None and skill.orientation.members == ()
    rep = skill.reproduce()
    low, high = skill.band()
    assert np.array_equal(low.Y, rep.Y) and np.array_equal(high.Y, rep.Y)
    assert all(np.array_equal(s.Y, rep.Y) for s in skill.sample(2, seed=1))
