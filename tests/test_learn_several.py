"""learn([demo, ...]): one skill from several recordings of one task, its spread, bad inputs."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

import toolbox as tb
from toolbox.datasets import whiteboard_demo
from toolbox.exceptions import (
    InvalidParameterError,
    NamesMismatchError,
    PatternAmbiguityWarning,
    PatternVoteError,
)
from toolbox.learning.alignment import align_demonstrations
from toolbox.learning.preprocessing import Preprocessing, preprocess


@pytest.fixture(scope="module")
def mode1() -> tuple[list[tb.Demonstration], tb.Skill]:
    demos = [whiteboard_demo(1, i) for i in range(5)]  # 7.1 to 8.1 s, periods 0.95 to 1.35 s
    return demos, tb.learn(demos, budget=6, seed=0)


def _aligned(demos: list[tb.Demonstration], skill: tb.Skill) -> np.ndarray:
    prepared = [preprocess(d, Preprocessing())[0] for d in demos]
    return align_demonstrations(prepared, {d.name: d.pattern for d in skill.dimensions}).Y


def test_five_mode1_recordings_give_one_skill_closer_to_the_mean_than_to_each_other(
    mode1: tuple[list[tb.Demonstration], tb.Skill],
) -> None:
    """The issue's bar, per dimension, on the aligned recordings (RMS [m])."""
    demos, skill = mode1
    assert [d.pattern for d in skill.dimensions] == ["discrete", "rhythmic"]  # x across, y wipes
    assert all(d.votes == (d.pattern,) * 5 for d in skill.dimensions)
    Y = _aligned(demos, skill)
    rep = skill.reproduce().Y
    to_mean = np.sqrt(np.mean((rep - Y.mean(axis=0)) ** 2, axis=0))
    pairs = [np.sqrt(np.mean((Y[i] - Y[j]) ** 2, axis=0)) for i in range(5) for j in range(i)]
    between = np.mean(pairs, axis=0)
    assert np.all(to_mean < between), (to_mean, between)
    assert to_mean[0] < 0.1 * between[0]  # the discrete reach: within a tenth of the spread


def test_spread_band_and_seeded_samples(mode1: tuple[list[tb.Demonstration], tb.Skill]) -> None:
    demos, skill = mode1
    assert all(len(d.members) == 5 for d in skill.dimensions)
    low, high = skill.band()
    width = high.Y - low.Y
    assert np.all(width >= 0) and np.all(width.mean(axis=0) > 0.01)  # recordings differ by cm
    Y = _aligned(demos, skill)
    inside = np.mean((Y >= low.Y - 1e-9) & (Y <= high.Y + 1e-9))
    assert inside > 0.9, inside  # +- 2 sd of the members holds the recordings
    goal_low, goal_high = skill.band(goal={"x": 0.5})  # the spread generalises too
    assert abs(goal_low.Y[-1, 0] + goal_high.Y[-1, 0] - 1.0) < 0.05
    a, b = skill.sample(3, seed=1), skill.sample(3, seed=1)
    assert all(np.array_equal(p.Y, q.Y) for p, q in zip(a, b, strict=True))
    assert not np.array_equal(a[0].Y, skill.sample(1, seed=2)[0].Y)
    assert a[0].Y.shape == skill.reproduce().Y.shape
    with pytest.raises(InvalidParameterError, match="width"):
        skill.band(width=-1.0)


def test_the_skill_file_stores_the_spread(
    mode1: tuple[list[tb.Demonstration], tb.Skill], tmp_path: Path
) -> None:
    _, skill = mode1
    skill.save(tmp_path / "wipe.json")
    back = tb.load_skill(tmp_path / "wipe.json")
    for pair in zip(skill.band(), back.band(), strict=True):
        np.testing.assert_array_equal(pair[0].Y, pair[1].Y)
    assert [d.votes for d in back.dimensions] == [d.votes for d in skill.dimensions]
    data = json.loads((tmp_path / "wipe.json").read_text())
    data["dimensions"][0]["members"][0]["weights"][0] = 1e299
    (tmp_path / "bad.json").write_text(json.dumps(data))
    with pytest.raises(tb.exceptions.SkillFileError, match=r"members\[0\]"):
        tb.load_skill(tmp_path / "bad.json")
    old = json.loads((tmp_path / "wipe.json").read_text())  # schema 3: no members, no votes
    old["schema_version"] = 3
    for d in old["dimensions"]:
        del d["members"], d["votes"]
    (tmp_path / "v2.json").write_text(json.dumps(old))
    assert tb.load_skill(tmp_path / "v2.json")["x"].members == ()
    old["dimensions"][0]["members"] = []  # members belong to schema 4
    (tmp_path / "v3.json").write_text(json.dumps(old))
    with pytest.raises(tb.exceptions.SkillFileError, match="unknown keys"):
        tb.load_skill(tmp_path / "v3.json")


T = np.linspace(0.0, 3.0, 91)
REACH = 0.1 + 0.3 * (10 * (T / 3) ** 3 - 15 * (T / 3) ** 4 + 6 * (T / 3) ** 5)
WAVE = 0.05 * np.sin(2 * np.pi * T / 0.6)


def _demo(y: np.ndarray, name: str = "x", stretch: float = 1.0) -> tb.Demonstration:
    return tb.Demonstration(T * stretch, y, (name,))


def test_bad_lists_are_refused_with_the_reason() -> None:
    with pytest.raises(InvalidParameterError, match="empty list"):
        tb.learn([])
    with pytest.raises(InvalidParameterError, match="item 1 is a str"):
        tb.learn([_demo(REACH), "x.csv"])  # type: ignore[list-item]
    with pytest.raises(NamesMismatchError, match=r"recording 1 has \['z'\]"):
        tb.learn([_demo(REACH), _demo(REACH, "z")])
    with pytest.raises(InvalidParameterError, match="more than 2 times apart"):
        tb.learn([_demo(REACH), _demo(REACH, stretch=2.5)])


def test_an_even_split_is_refused_and_a_minority_learned_by_the_majority() -> None:
    with pytest.raises(PatternVoteError, match=r"disagree evenly.*recording 1: rhythmic"):
        tb.learn([_demo(REACH), _demo(0.25 + WAVE)], budget=5, preprocess=False)
    demos = [_demo(REACH), _demo(REACH * 1.05), _demo(0.25 + WAVE)]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        skill = tb.learn(demos, budget=5, preprocess=False)
    assert skill["x"].pattern == "discrete" and skill["x"].votes == (
        "discrete",
        "discrete",
        "rhythmic",
    )
    msgs = [str(w.message) for w in caught if issubclass(w.category, PatternAmbiguityWarning)]
    assert any("recording 2 looks rhythmic" in m and "2 of 3" in m for m in msgs), msgs
    forced = tb.learn(demos, budget=5, preprocess=False, patterns={"x": "discrete"})
    assert forced["x"].pattern == "discrete"
