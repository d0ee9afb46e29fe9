"""Tests of toolbox.datasets: the synthetic demonstrations and the generic signal families."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from toolbox import Demonstration
from toolbox.analysis import analyze_pattern
from toolbox.datasets import (
    BOARD_X,
    BOARD_Y,
    BOX_SIZE,
    CASES,
    lift_signal,
    pattern_family,
    reach_signal,
    rhythmic_family,
    rhythmic_signal,
    stacking_demo,
    still_signal,
    whiteboard_demo,
)
from toolbox.dmp.period import estimate_period
from toolbox.exceptions import InvalidParameterError, PatternAmbiguityWarning

DATA = Path(__file__).resolve().parents[1] / "data" / "demonstrations"
WHITEBOARD = [(mode, index) for mode in (1, 2) for index in range(5)]


def _patterns(demo: Demonstration) -> list[str]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        return [analyze_pattern(demo.t, demo.Y[:, k]).pattern for k in range(demo.Y.shape[1])]


@pytest.mark.parametrize(("mode", "index"), WHITEBOARD)
def test_whiteboard_demo_properties(mode: int, index: int) -> None:
    demo = whiteboard_demo(mode, index)
    clean = whiteboard_demo(mode, index, noise_m=0.0)
    assert demo.names == ("x", "y") and demo.Y.shape == (demo.t.size, 2)
    assert np.allclose(np.diff(demo.t), 1.0 / 30.0)
    assert 6.0 <= demo.t[-1] <= 10.0
    # within the working area, noise included
    assert BOARD_X[0] <= demo.Y[:, 0].min() and demo.Y[:, 0].max() <= BOARD_X[1]
    assert BOARD_Y[0] <= demo.Y[:, 1].min() and demo.Y[:, 1].max() <= BOARD_Y[1]
    # starts from rest: the clean path does not move in the first 0.4 s
    still = clean.t <= 0.4
    assert np.ptp(clean.Y[still], axis=0).max() < 1e-9
    # noise: 1 mm per coordinate (10 % tolerance on the sample standard deviation)
    assert np.std(demo.Y - clean.Y, axis=0) == pytest.approx([0.001, 0.001], rel=0.1)
    # the stroke: at least 3 periods, in the right dimension
    stroke = clean.Y[:, 1 if mode == 1 else 0]
    assert estimate_period(clean.t, stroke).n_periods >= 3.0
    # the paper's Table I: mode 1 x discrete / y rhythmic, mode 2 the other way round
    expected = ["discrete", "rhythmic"] if mode == 1 else ["rhythmic", "discrete"]
    assert _patterns(demo) == expected


def test_whiteboard_demos_differ_and_seed_changes_noise_only() -> None:
    a = whiteboard_demo(1, 0)
    assert np.array_equal(a.Y, whiteboard_demo(1, 0).Y)  # reproducible by default
    b = whiteboard_demo(1, 0, seed=5)
    assert not np.array_equal(a.Y, b.Y)
    assert np.abs(a.Y - b.Y).max() < 0.01  # only the noise differs
    starts = {tuple(np.round(whiteboard_demo(1, i, noise_m=0.0).Y[0], 4)) for i in range(5)}
    assert len(starts) == 5
    fast = whiteboard_demo(2, 1, rate_hz=60.0)
    assert np.allclose(np.diff(fast.t), 1.0 / 60.0)


@pytest.mark.parametrize("index", range(8))
def test_stacking_demo_properties(index: int) -> None:
    demo = stacking_demo(index)
    clean = stacking_demo(index, noise_m=0.0)
    assert demo.names == ("x", "y", "z") and demo.Y.shape == (demo.t.size, 3)
    assert np.abs(clean.Y[:, :2]).max() <= 0.2
    # from the table onto the other box: one box height higher, at rest at both ends
    assert clean.Y[0, 2] == pytest.approx(0.5 * BOX_SIZE, abs=1e-9)
    assert clean.Y[-1, 2] == pytest.approx(1.5 * BOX_SIZE, abs=1e-9)
    assert clean.Y[:, 2].max() > 0.12
    for ends in (clean.t <= 0.4, clean.t >= clean.t[-1] - 0.4):
        assert np.ptp(clean.Y[ends], axis=0).max() < 1e-4
    assert np.std(demo.Y - clean.Y, axis=0) == pytest.approx([0.001] * 3, rel=0.15)
    assert _patterns(demo) == ["discrete"] * 3


def test_stacking_positions_differ() -> None:
    pairs = {
        tuple(np.round(stacking_demo(i, noise_m=0.0).Y[[0, -1], :2].ravel(), 3)) for i in range(8)
    }
    assert len(pairs) == 8


def test_bad_arguments() -> None:
    for call in (
        lambda: whiteboard_demo(3, 0),
        lambda: whiteboard_demo(1, 5),
        lambda: whiteboard_demo(True, 0),  # type: ignore[arg-type]
        lambda: whiteboard_demo(1, 0, rate_hz=0.0),
        lambda: whiteboard_demo(1, 0, noise_m=-0.001),
        lambda: stacking_demo(8),
        lambda: stacking_demo(-1),
        lambda: stacking_demo(0, rate_hz=float("nan")),
    ):
        with pytest.raises(InvalidParameterError):
            call()


@pytest.mark.parametrize(("mode", "index"), WHITEBOARD)
def test_bundled_whiteboard_files_match_generator(mode: int, index: int) -> None:
    demo = Demonstration.from_csv(DATA / f"whiteboard_mode{mode}_{index + 1}.csv")
    fresh = whiteboard_demo(mode, index)
    assert demo.names == fresh.names
    assert np.allclose(demo.t, fresh.t, atol=1e-6)
    assert np.allclose(demo.Y, fresh.Y, atol=1e-5)


@pytest.mark.parametrize("index", range(8))
def test_bundled_stacking_files_match_generator(index: int) -> None:
    demo = Demonstration.from_csv(DATA / f"stacking_{index + 1}.csv")
    assert np.allclose(demo.Y, stacking_demo(index).Y, atol=1e-5)


def test_rhythmic_signal_truth() -> None:
    s = rhythmic_signal(period=1.2, cycles=6.0, jitter=0.0, amplitude=0.05, anchor=0.1, seed=0)
    assert s.pattern == "rhythmic" and s.period == pytest.approx(1.2, rel=1e-6)
    assert 0.5 * np.ptp(s.clean[s.t > 1.5]) == pytest.approx(0.05, rel=0.05)
    assert np.ptp(s.clean[s.t <= 0.5]) < 1e-12  # at rest before the first stroke
    jittered = rhythmic_signal(period=1.2, cycles=6.0, jitter=0.03, seed=1)
    assert jittered.period == pytest.approx(1.2, rel=0.05) and jittered.period != 1.2


def test_discrete_signals() -> None:
    r = reach_signal(start=0.1, goal=0.3, noise_m=0.0, seed=0)
    assert r.clean[0] == pytest.approx(0.1) and r.clean[-1] == pytest.approx(0.3)
    assert np.all(np.diff(r.clean) >= -1e-12)  # monotone
    lift = lift_signal(start=0.0, peak=0.15, goal=0.05, noise_m=0.0)
    assert lift.clean.max() == pytest.approx(0.15) and lift.clean[-1] == pytest.approx(0.05)
    still = still_signal(shift=0.002, wobble=0.001, noise_m=0.0)
    assert np.ptp(still.clean) <= 0.004
    for s in (r, lift, still):
        assert s.pattern == "discrete" and s.period is None


def test_families_are_seeded_and_cover_the_cases() -> None:
    a, b = pattern_family(12, seed=3), pattern_family(12, seed=3)
    assert all(np.array_equal(x.y, y.y) for x, y in zip(a, b, strict=True))
    assert [s.case for s in a] == list(CASES) * 2
    assert not np.array_equal(pattern_family(1, seed=4)[0].y, a[0].y)
    for s in rhythmic_family(20, seed=5, min_cycles=3.0, max_jitter=0.0):
        # at least 3 periods after the rest (<= 1 s) and the ramp-in (<= 0.75 period)
        assert s.period is not None and (s.t[-1] - 1.0) / s.period >= 3.0 - 0.75


def test_generator_arguments_are_checked() -> None:
    for call in (
        lambda: rhythmic_signal(period=0.0),
        lambda: rhythmic_signal(jitter=-0.1),
        lambda: reach_signal(duration=float("inf")),
        lambda: lift_signal(up=0.0),
        lambda: still_signal(rate_hz=-30.0),
        lambda: pattern_family(-1),
    ):
        with pytest.raises(InvalidParameterError):
            call()
