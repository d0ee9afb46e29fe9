"""Tests of toolbox.analysis.analyze_pattern on seeded synthetic families."""

from __future__ import annotations

import collections
import itertools
import warnings

import numpy as np
import pytest

from toolbox import Demonstration
from toolbox.analysis import PatternAnalysis, analyze_pattern, estimate_noise
from toolbox.datasets import CASES, lift_signal, pattern_family, rhythmic_signal, still_signal
from toolbox.exceptions import (
    InvalidParameterError,
    NonFiniteError,
    PatternAmbiguityWarning,
    ShapeMismatchError,
)


def _quiet(t: np.ndarray, y: np.ndarray, **kwargs: object) -> PatternAnalysis:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        return analyze_pattern(t, y, **kwargs)  # type: ignore[arg-type]


def test_family_accuracy_30hz() -> None:
    # 360 raw 30 Hz signals, 60 per case: rhythmic (jitter, ramp-in, harmonics), rhythmic with a
    # drifting and swaying anchor, reaches, lifts (rise and fall), near-still, coupled reaches
    signals = pattern_family(360, seed=2024)
    per_case: dict[str, list[bool]] = collections.defaultdict(list)
    ambiguous = 0
    for s in signals:
        pa = _quiet(s.t, s.y)
        per_case[s.case].append(pa.pattern == s.pattern)
        ambiguous += pa.ambiguous
    assert set(per_case) == set(CASES)
    correct = sum(sum(v) for v in per_case.values())
    assert correct / len(signals) >= 0.99, {k: sum(v) for k, v in per_case.items()}
    for case, hits in per_case.items():
        assert np.mean(hits) >= 0.95, case
    assert ambiguous <= 0.05 * len(signals)


def test_family_accuracy_resampled_to_1khz() -> None:
    # the learning preprocessing resamples 30 Hz recordings to 1 kHz by a spline
    signals = pattern_family(60, seed=77)
    correct = 0
    for s in signals:
        demo = Demonstration(s.t, s.y).resample(1000.0)
        correct += _quiet(demo.t, demo.Y[:, 0]).pattern == s.pattern
    assert correct / len(signals) >= 0.99


def test_smoothed_flow_with_noise_of_the_raw_recording() -> None:
    # the learning flow: smooth and resample, analyse the copy with the raw recording's noise
    signals = pattern_family(60, seed=31)
    correct = 0
    for s in signals:
        demo = Demonstration(s.t, s.y).smooth(5.0).resample(1000.0)
        pa = _quiet(demo.t, demo.Y[:, 0], noise=estimate_noise(s.t, s.y))
        correct += pa.pattern == s.pattern
    assert correct / len(signals) >= 0.99


def test_smoothed_input_needs_the_noise() -> None:
    # after smoothing the noise can no longer be measured; given, the still dimension is discrete
    for seed in range(10):
        s = still_signal(duration=6.0, shift=0.003, wobble=0.002, seed=seed)
        demo = Demonstration(s.t, s.y).smooth(5.0)
        assert _quiet(demo.t, demo.Y[:, 0], noise=0.001).pattern == "discrete"


def test_clean_sine_evidence() -> None:
    t = np.arange(0.0, 8.0, 1.0 / 30.0)
    y = 0.2 + 0.05 * np.sin(2 * np.pi * t / 1.25)
    pa = analyze_pattern(t, y)
    assert pa.pattern == "rhythmic"
    assert pa.repeat_ratio >= 0.99
    assert pa.repeat_test and pa.extremum_test and pa.above_noise_floor
    assert pa.max_spread < 0.01 and pa.min_spread < 0.01
    # 6.4 periods: 6 whole cycles, the first and last left out of the comparison
    assert pa.method == "cycles" and pa.n_cycles == 6
    assert pa.cycle_period == pytest.approx(1.25, rel=0.01)
    assert len(pa.maxima) == 4 and len(pa.minima) == 4
    assert all(v == pytest.approx(0.25, abs=1e-3) for v in pa.maxima)
    assert all(v == pytest.approx(0.15, abs=1e-3) for v in pa.minima)
    paper = analyze_pattern(t, y, method="paper")
    assert paper.pattern == "rhythmic" and paper.n_cycles == 0 and paper.cycle_period is None
    assert len(paper.maxima) in (6, 7) and len(paper.minima) in (6, 7)
    assert pa.period == pytest.approx(1.25, rel=1e-3)
    assert pa.value_range == pytest.approx(0.1, rel=0.01)
    assert not pa.ambiguous
    assert pa.thresholds == (0.7, 0.25, 0.25)


def test_lift_revisits_values_but_is_discrete() -> None:
    # values are revisited on the way down, but there is one maximum only
    s = lift_signal(start=0.0, peak=0.15, goal=0.05, seed=1)
    pa = analyze_pattern(s.t, s.y)
    assert pa.pattern == "discrete"
    assert pa.repeat_ratio > 0.3
    assert not pa.extremum_test
    assert len(pa.maxima) == 1
    assert pa.period is None


def test_still_dimension_is_below_noise_floor() -> None:
    s = still_signal(seed=3)
    pa = analyze_pattern(s.t, s.y)
    assert pa.pattern == "discrete"
    assert not pa.above_noise_floor
    assert pa.noise == pytest.approx(0.001, rel=0.3)
    assert "noise" in pa.reason


def test_thresholds_are_overridable() -> None:
    s = rhythmic_signal(period=1.0, cycles=5.0, anchor_drift=0.02, amplitude_drift=0.05, seed=4)
    base = _quiet(s.t, s.y)
    assert base.pattern == "rhythmic"
    assert _quiet(s.t, s.y, threshold_1=1.0).pattern == "discrete"  # c/m can never exceed 1
    tight = base.max_spread * 0.5
    strict = _quiet(s.t, s.y, threshold_2=tight)
    assert strict.pattern == "discrete" and strict.thresholds[1] == tight
    assert _quiet(s.t, s.y, noise_floor=1e6).pattern == "discrete"


def test_doubtful_call_warns() -> None:
    s = rhythmic_signal(period=1.0, cycles=5.0, amplitude_drift=0.08, seed=5)
    base = _quiet(s.t, s.y)
    assert base.pattern == "rhythmic" and base.max_spread > 0.0
    with pytest.warns(PatternAmbiguityWarning, match="maxima spread"):
        pa = analyze_pattern(s.t, s.y, threshold_2=base.max_spread * 1.05)
    assert pa.ambiguous and pa.pattern == "rhythmic"


def test_clear_call_does_not_warn() -> None:
    s = rhythmic_signal(period=1.0, cycles=5.0, seed=6)
    with warnings.catch_warnings():
        warnings.simplefilter("error", PatternAmbiguityWarning)
        assert analyze_pattern(s.t, s.y).pattern == "rhythmic"


def test_same_seed_same_result() -> None:
    s = lift_signal(seed=7)
    a = _quiet(s.t, s.y, m=50, seed=3)
    b = _quiet(s.t, s.y, m=50, seed=3)
    assert a == b


def test_constant_signal_is_discrete() -> None:
    t = np.arange(0.0, 3.0, 1.0 / 30.0)
    pa = analyze_pattern(t, np.full(t.size, 0.2))
    assert pa.pattern == "discrete" and pa.repeat_ratio == 0.0


def test_rounding_level_oscillation_is_constant() -> None:
    # the second principal angle of a turn about one axis: a copy of the turn at 1e-17 rad
    t = np.arange(0.0, 6.0, 1.0 / 50.0)
    y = 1e-17 * np.sin(2 * np.pi * t)
    pa = analyze_pattern(t, y)
    assert pa.pattern == "discrete" and not pa.above_noise_floor and pa.period is None
    assert "does not move" in pa.reason


def test_bad_inputs() -> None:
    t = np.arange(0.0, 3.0, 1.0 / 30.0)
    y = np.sin(t)
    with pytest.raises(ShapeMismatchError, match="one dimension"):
        analyze_pattern(t, np.column_stack([y, y]))
    bad = y.copy()
    bad[0] = np.inf
    with pytest.raises(NonFiniteError):
        analyze_pattern(t, bad)
    for kwargs in (
        {"m": 0},
        {"threshold_1": 0.0},
        {"threshold_2": 1.5},
        {"threshold_3": float("nan")},
        {"tolerance": 0.9},
        {"excursion": -1.0},
        {"prominence": 0.0},
        {"noise_floor": -1.0},
        {"smooth_hz": 0.0},
        {"noise": -0.1},
    ):
        with pytest.raises(InvalidParameterError):
            analyze_pattern(t, y, **kwargs)  # type: ignore[arg-type]


def _cycles_case(kind: str) -> tuple[np.ndarray, np.ndarray]:
    """20 s at 30 Hz of a 1.5 s oscillation (5 cm) with 1 mm noise, changed as ``kind`` says."""
    rng = np.random.default_rng(0)
    t = np.arange(0.0, 20.0, 1.0 / 30.0)
    w = 2 * np.pi / 1.5
    if kind == "drift":  # the amplitude grows by 30 %
        y = 0.05 * (1 + 0.3 * t / t[-1]) * np.sin(w * t)
    elif kind == "pause":  # holds still for one period after 8 s, then goes on
        y = 0.05 * np.sin(w * np.where(t < 8, t, np.where(t < 9.5, 8, t - 1.5)))
    elif kind == "multi":  # three peaks per cycle
        y = 0.05 * (np.sin(w * t) + 0.8 * np.sin(2 * w * t + 0.5) + 0.3 * np.sin(3 * w * t))
    else:  # "last": the last two swings 50 % larger
        y = 0.05 * np.sin(w * t) * np.where(t > 17, 1.5, 1.0)
    return t, 0.3 + y + rng.normal(0.0, 0.001, t.size)


@pytest.mark.parametrize("kind", ["drift", "pause", "multi", "last"])
def test_irregular_cycles_stay_rhythmic(kind: str) -> None:
    t, y = _cycles_case(kind)
    pa = _quiet(t, y)
    assert pa.pattern == "rhythmic" and not pa.ambiguous, pa.reason
    assert pa.cycle_period == pytest.approx(1.5, rel=0.05)
    assert pa.n_cycles >= 11
    assert pa.max_spread < 0.15 and pa.min_spread < 0.15


def test_w_shaped_stroke_is_discrete_per_cycle_but_not_for_the_paper() -> None:
    rng = np.random.default_rng(1)
    t = np.arange(0.0, 4.0, 1.0 / 30.0)
    u = t / t[-1]
    y = 0.1 * np.cos(4 * np.pi * u) * np.sqrt(np.sin(np.pi * u)) + rng.normal(0, 0.001, t.size)
    assert _quiet(t, y).pattern == "discrete"
    assert "fewer than two whole cycles" in _quiet(t, y).reason
    assert _quiet(t, y, method="paper").pattern == "rhythmic"  # two alike dips and one peak


def _arches(n_arches: int, *, upside_down: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """The height of a handwritten n, m (or u, w): arches from rest to rest, 2 s, 1 mm noise."""
    rng = np.random.default_rng(n_arches)
    t = np.arange(0.0, 2.0, 1.0 / 30.0)
    y = 0.03 * np.abs(np.sin(np.pi * n_arches * t / t[-1])) * (-1.0 if upside_down else 1.0)
    return t, y + rng.normal(0.0, 0.001, t.size)


@pytest.mark.parametrize("upside_down", [False, True])
def test_wiggling_stroke_is_discrete_and_says_how_many_repetitions(upside_down: bool) -> None:
    # an m (three arches) or a w upside down: the values recur and the arches are alike, as the
    # paper's test sees
    t, y = _arches(3, upside_down=upside_down)
    assert _quiet(t, y, method="paper").pattern == "rhythmic"
    with pytest.warns(PatternAmbiguityWarning) as caught:
        pa = analyze_pattern(t, y)
    assert pa.pattern == "discrete" and pa.ambiguous and not pa.enough_cycles
    assert pa.repeat_test and pa.extremum_test and pa.n_cycles < 3
    assert "at least 4 whole cycles" in pa.reason and "\n" not in pa.reason
    text = " ".join(str(w.message) for w in caught)
    assert "demonstrate at least 5 repetitions" in text
    assert "patterns={name: 'rhythmic'}" in text


def test_two_wiggle_stroke_is_discrete() -> None:
    # a reach with two sine wiggles of 40 % of it on top: the sine-shaped stroke
    rng = np.random.default_rng(2)
    t = np.arange(0.0, 3.0, 1.0 / 30.0)
    u = t / t[-1]
    y = 0.2 * (u * u * (3 - 2 * u) + 0.4 * np.sin(4 * np.pi * u))
    pa = _quiet(t, y + rng.normal(0.0, 0.001, t.size))
    assert pa.pattern == "discrete" and pa.period is None
    # an n: two arches, fewer than two whole cycles; the paper's test calls it rhythmic
    t, y = _arches(2)
    assert _quiet(t, y).pattern == "discrete" and not _quiet(t, y).enough_cycles
    assert _quiet(t, y, method="paper").pattern == "rhythmic"


def test_many_sharp_cycles_stay_rhythmic_without_warning() -> None:
    # 20 repetitions of a sensor-like cycle: a sharp peak, a second smaller one, a flat part
    rng = np.random.default_rng(4)
    t = np.arange(0.0, 24.0, 1.0 / 50.0)
    period = 1.2 * (1 + 0.04 * np.sin(2 * np.pi * t / 9.0))  # the pace drifts by 4 %
    phase = np.mod(np.cumsum(1.0 / period) / 50.0, 1.0)
    y = np.exp(-(((phase - 0.2) / 0.05) ** 2)) + 0.5 * np.exp(-(((phase - 0.45) / 0.08) ** 2))
    with warnings.catch_warnings():
        warnings.simplefilter("error", PatternAmbiguityWarning)
        pa = analyze_pattern(t, y + rng.normal(0.0, 0.02, t.size))
    assert pa.pattern == "rhythmic" and pa.enough_cycles, pa.reason
    assert pa.n_cycles >= 18
    assert pa.period == pytest.approx(1.2, rel=0.03)


def _cursive_m(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """The height of a cursive m: three arches and the stroke that leads out, 100 Hz."""
    rng = np.random.default_rng(seed)
    via = 0.03 * np.array([0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.6]) + rng.normal(0, 1e-3, 8)
    parts = []
    for a, b in itertools.pairwise(via):  # minimum-jerk strokes of 0.2-0.3 s
        u = np.linspace(0.0, 1.0, int(rng.uniform(20, 30)), endpoint=False)
        parts.append(a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5))
    y = np.concatenate(parts)
    return np.arange(y.size) / 100.0, y + rng.normal(0.0, 3e-4, y.size)


def test_cursive_m_with_its_lead_out_is_discrete() -> None:
    # 3.5 swings show up to 3 whole cycles, one fewer than a rhythmic demonstration's 4
    for seed in range(5):
        t, y = _cursive_m(seed)
        pa = _quiet(t, y)
        assert pa.pattern == "discrete" and pa.n_cycles <= 3 and not pa.enough_cycles, pa.reason


def test_enough_repetitions_are_rhythmic() -> None:
    # the advised 5 repetitions from rest are enough; the repetitions rule does not apply to
    # the paper's literal test
    for seed in range(4):
        s = rhythmic_signal(period=1.0, cycles=5.0, rest=0.5, jitter=0.02, seed=seed)
        pa = _quiet(s.t, s.y)
        assert pa.pattern == "rhythmic" and pa.n_cycles >= 4, pa.reason
    t, y = _arches(2)
    assert _quiet(t, y, method="paper").enough_cycles


def test_min_cycles_sets_the_cycles_a_rhythmic_call_needs() -> None:
    # 3.5 periods of a clean sine: 3 whole cycles, below the default 4, enough for min_cycles=3
    t = np.arange(0.0, 3.5 * 1.2, 1 / 30)
    y = 0.1 * np.sin(2 * np.pi * t / 1.2)
    with pytest.warns(PatternAmbiguityWarning, match="at least 5 repetitions"):
        assert analyze_pattern(t, y).pattern == "discrete"
    three = analyze_pattern(t, y, min_cycles=3)
    assert three.pattern == "rhythmic" and three.enough_cycles and three.n_cycles == 3
    with pytest.warns(PatternAmbiguityWarning, match="the 5 of a rhythmic demonstration"):
        assert analyze_pattern(t, y, min_cycles=5).pattern == "discrete"
    assert analyze_pattern(t, y, min_cycles=0).pattern == "rhythmic"
    for bad in (-1, 2.5, True, "4"):
        with pytest.raises(InvalidParameterError, match="min_cycles"):
            analyze_pattern(t, y, min_cycles=bad)  # type: ignore[arg-type]
