"""The pattern analysis on real recordings made elsewhere (``data/real``, see its README).

A seeded subset of each source and split: real rhythmic recordings (smartwatch walking and
running, gait accelerometers, shoulder exercises from a smartwatch, foot-worn IMUs while walking)
must be called rhythmic, real discrete actions (a hand tracked in video, a Wiimote pick-up,
motion-capture single actions, single pen strokes of handwriting, mouse pointer movements,
teleoperated robot-arm tasks, a heel marker over one stride) discrete. The hardest discrete
signals (two whole cycles alike) are tried apart; so are, whole, the three sources added after
a blind check, with its figures and its four known misses (a lower-back IMU on short walks). The
paper's literal test (``method="paper"``) is kept for the ablation and fails most of the rhythmic
ones, which is why the default reads cycles. ``bench/bench_pattern.py`` runs every signal of the
corpus.
"""

from __future__ import annotations

import csv
import warnings
import zlib
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

from toolbox import Demonstration
from toolbox.analysis import analyze_pattern
from toolbox.exceptions import PatternAmbiguityWarning

CORPUS = Path(__file__).resolve().parents[1] / "data" / "real"
#: Signals drawn per source and split.
PER_GROUP = 5
#: Least share right per pattern on the subset. The bars (rhythmic >= 95 %, sharp sensor cycles
#: >= 90 %, discrete >= 99 %) are over the whole corpus (the benchmark); on 5 signals a group one
#: miss is 20 %, so a rhythmic group may miss one and a discrete group none. The hardest discrete
#: signals are left out of the draw and tried in :func:`test_two_alike_cycles_are_discrete`
#: (see docs/benchmarks/pattern.rst).
LEAST = {"rhythmic": 0.8, "discrete": 1.0}
#: Discrete signals that pass both of the paper's tests on two whole cycles alike (file, column),
#: and what they are: discrete because a rhythmic call needs 4 whole cycles.
TWO_ALIKE_CYCLES = {
    ("deepmimic/backflip.csv", "r_knee"): "a backflip's knee folds and stretches twice in 1.7 s",
    ("deepmimic/backflip.csv", "l_knee"): "a backflip's knee folds and stretches twice in 1.7 s",
    ("lasa/wshape_1.csv", "y"): "the height of a W-shaped pen stroke goes down and up twice",
}
#: Sources tried whole in their own test and left out of the subset: a teleoperated arm's joint
#: swings back and forth two or three times within one pick-up, stacking or handover; the
#: lower-back walking of mobgap holds four known misses in ten signals (below).
WHOLE = ("teleoperated robot arm", "mobgap lower-back walking")
#: The held-out sources added after the blind check (docs/benchmarks/pattern.rst): their calls
#: were first printed once with the method frozen (main 43a6b7d, 2026-12-16 09:47 UTC), and no
#: threshold or rule was changed after. Signals per source, and how many of them are right.
BLIND = {
    "gaitmap foot IMU walking": (32, 32),
    "mobgap lower-back walking": (10, 6),
    "gaitmap heel per stride": (114, 114),
}
#: The blind check's misses (file, column), all rhythmic walking called discrete on too few
#: whole cycles, with the repetitions warning; listed, not left out.
BLIND_MISSES = {
    ("mobgap/ha001_test5_trial2_wp1.csv", "angle_x"): "a 4.7 s straight walk, about 4 strides: "
    "2 whole cycles of 2.26 s (about two strides each) counted",
    ("mobgap/ms001_test5_trial1_wp1.csv", "angle_x"): "a 4.6 s straight walk, about 4 strides "
    "of 1.1 s: 3 whole cycles counted",
    ("mobgap/ms001_test5_trial2_wp1.csv", "angle_x"): "a 4.4 s straight walk, about 4 strides "
    "of 1.1 s: 3 whole cycles counted",
    ("mobgap/ha002_test11_trial1_wp2.csv", "angle_x"): "the back's angle in 18 s of the daily "
    "activities' walking: fewer than two whole cycles counted",
}
#: LASA's wiggly single strokes (sine-, snake-, S- and W-shaped), all of their signals are tried.
LASA_WIGGLY = ("sine", "snake", "sshape", "wshape", "worm")

Item = tuple[np.ndarray, np.ndarray, str]


def _subset(seed: int = 0) -> dict[tuple[str, str], list[Item]]:
    with (CORPUS / "manifest.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    groups: dict[tuple[str, str], list[dict[str, str]]] = defaultdict(list)
    for row in rows:
        if (row["file"], row["column"]) not in TWO_ALIKE_CYCLES and row["source"] not in WHOLE:
            groups[(row["source"], row["split"])].append(row)
    out: dict[tuple[str, str], list[Item]] = {}
    for key, items in sorted(groups.items()):
        # a draw of its own per group: adding a source leaves the other groups' picks alone
        rng = np.random.default_rng([seed, zlib.crc32("/".join(key).encode())])
        picks = rng.choice(len(items), size=min(PER_GROUP, len(items)), replace=False)
        out[key] = []
        for k in sorted(picks):
            row = items[int(k)]
            demo = Demonstration.from_csv(CORPUS / row["file"])
            out[key].append((demo.t, demo.column(row["column"]), row["pattern"]))
    return out


@pytest.fixture(scope="module")
def subset() -> dict[tuple[str, str], list[Item]]:
    return _subset()


def _calls(subset: dict, method: str) -> dict[tuple[str, str], list[bool]]:
    hits: dict[tuple[str, str], list[bool]] = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        for key, items in subset.items():
            hits[key] = [analyze_pattern(t, y, method=method).pattern == p for t, y, p in items]
    return hits


def test_corpus_sources_and_splits() -> None:
    with (CORPUS / "manifest.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    sources: dict[str, set[str]] = defaultdict(set)
    for row in rows:
        assert row["split"] in ("dev", "held-out"), row
        assert row["pattern"] in ("discrete", "rhythmic"), row
        sources[row["pattern"]].add(row["source"])
    assert len(sources["rhythmic"]) >= 3 and len(sources["discrete"]) >= 3
    held = {row["pattern"] for row in rows if row["split"] == "held-out"}
    assert held == {"discrete", "rhythmic"}


def test_real_recordings_called_right(subset: dict) -> None:
    hits = _calls(subset, "cycles")
    for (source, split), items in subset.items():
        pattern = items[0][2]
        share = float(np.mean(hits[(source, split)]))
        least = LEAST[pattern]
        assert share >= least - 1e-9, (source, split, hits[(source, split)])
    rhythmic = [h for k, v in subset.items() if v[0][2] == "rhythmic" for h in hits[k]]
    assert np.mean(rhythmic) >= 0.9, hits


@pytest.mark.parametrize("signal", sorted(TWO_ALIKE_CYCLES), ids="/".join)
def test_two_alike_cycles_are_discrete(signal: tuple[str, str]) -> None:
    # both of the paper's tests pass (the values recur, the extrema are alike): the call is
    # discrete for the number of cycles only, and it says so with a warning
    demo = Demonstration.from_csv(CORPUS / signal[0])
    with pytest.warns(PatternAmbiguityWarning, match="at least 5 repetitions"):
        pa = analyze_pattern(demo.t, demo.column(signal[1]))
    assert pa.pattern == "discrete", (TWO_ALIKE_CYCLES[signal], pa.reason)
    assert pa.repeat_test and pa.extremum_test and not pa.enough_cycles
    assert pa.ambiguous and pa.n_cycles < 4


def _lasa_rows() -> list[dict[str, str]]:
    with (CORPUS / "manifest.csv").open() as fh:
        return [r for r in csv.DictReader(fh) if r["source"] == "LASA handwriting"]


def test_handwriting_strokes_are_discrete() -> None:
    # every signal of the wiggly shapes (70: 5 shapes x 7 strokes x (x, y), both splits) and a
    # seeded 30 of the other strokes' signals per split. Measured: the whole source, 406 of 406
    # discrete (one W's y, down and up twice, is tried in test_two_alike_cycles_are_discrete)
    rows = _lasa_rows()
    wiggly = [r for r in rows if r["file"].split("/")[1].rsplit("_", 1)[0] in LASA_WIGGLY]
    rng = np.random.default_rng(9)
    others = []
    for split in ("dev", "held-out"):
        pool = [r for r in rows if r not in wiggly and r["split"] == split]
        others += [pool[int(k)] for k in rng.choice(len(pool), size=30, replace=False)]
    assert len(wiggly) == 70 and {r["split"] for r in wiggly} == {"dev", "held-out"}

    def share(chosen: list[dict[str, str]]) -> float:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PatternAmbiguityWarning)
            calls = []
            for r in chosen:
                demo = Demonstration.from_csv(CORPUS / r["file"])
                calls.append(analyze_pattern(demo.t, demo.column(r["column"])).pattern)
        return float(np.mean([c == "discrete" for c in calls]))

    assert share(wiggly) == 1.0
    assert share(others) == 1.0


def test_handwriting_strokes_keep_their_time_stamps() -> None:
    # the data set's stamps, every 10th of 1000 evenly spaced ones: 100 samples from 0, uniform
    for r in _lasa_rows()[::40]:
        t = Demonstration.from_csv(CORPUS / r["file"]).t
        assert t.size == 100 and t[0] == 0.0
        assert 1.2 < t[-1] < 8.8 and np.ptp(np.diff(t)) < 1e-5 * t[-1]


def _source_share(source: str) -> tuple[float, int]:
    with (CORPUS / "manifest.csv").open() as fh:
        rows = [r for r in csv.DictReader(fh) if r["source"] == source]
    hits = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        for r in rows:
            demo = Demonstration.from_csv(CORPUS / r["file"])
            hits.append(analyze_pattern(demo.t, demo.column(r["column"])).pattern == r["pattern"])
    return float(np.mean(hits)), len(hits)


def test_teleoperated_arm_tasks_are_discrete() -> None:
    # every joint of the 13 demonstrations (pick-ups, a stacking, a door, handovers); measured
    # 140 of 140 (131 before a rhythmic call needed 4 whole cycles)
    share, n = _source_share("teleoperated robot arm")
    assert n == 140
    assert share >= 0.99


@pytest.mark.parametrize("source", sorted(BLIND))
def test_blind_check_sources(source: str) -> None:
    # every signal of the three sources added after the blind check: the figures it printed
    # (gaitmap foot IMU 32 / 32, heel per stride 114 / 114, mobgap 6 / 10); each miss is one of
    # the four listed, called discrete for the number of its whole cycles only, with the warning
    with (CORPUS / "manifest.csv").open() as fh:
        rows = [r for r in csv.DictReader(fh) if r["source"] == source]
    assert {r["split"] for r in rows} == {"held-out"}
    right, misses = 0, set()
    for r in rows:
        demo = Demonstration.from_csv(CORPUS / r["file"])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", PatternAmbiguityWarning)
            pa = analyze_pattern(demo.t, demo.column(r["column"]))
        if pa.pattern == r["pattern"]:
            right += 1
            continue
        misses.add((r["file"], r["column"]))
        assert r["pattern"] == "rhythmic" and pa.repeat_test and pa.extremum_test, pa.reason
        assert not pa.enough_cycles and pa.n_cycles < 4 and pa.ambiguous, pa.reason
        assert any("at least 5 repetitions" in str(w.message) for w in caught), pa.reason
    assert (len(rows), right) == BLIND[source]
    files = {r["file"] for r in rows}
    assert misses == {k for k in BLIND_MISSES if k[0] in files}


def test_teleoperated_arm_keeps_its_time_stamps() -> None:
    # the simulator's state time of every 20 Hz control step, from 0
    for name in ("lift_demo1", "handover_demo0", "door_2020_demo1"):
        t = Demonstration.from_csv(CORPUS / "robosuite" / f"{name}.csv").t
        assert t[0] == 0.0 and np.allclose(np.diff(t), 0.05, atol=1e-4)


def test_mouse_pointer_movements_are_discrete() -> None:
    # a seeded 40 of the 300 (150 movements x (x, y)), both splits; measured: all 300 discrete
    with (CORPUS / "manifest.csv").open() as fh:
        rows = [r for r in csv.DictReader(fh) if r["source"] == "mouse pointer movements"]
    assert len(rows) == 300
    picks = np.random.default_rng(4).choice(len(rows), size=40, replace=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        for k in picks:
            r = rows[int(k)]
            demo = Demonstration.from_csv(CORPUS / r["file"])
            # the log's own stamps: increasing, no pause over 0.2 s
            assert 0.0 < np.diff(demo.t).min() and np.diff(demo.t).max() <= 0.2 + 1e-9
            pa = analyze_pattern(demo.t, demo.column(r["column"]))
            assert pa.pattern == "discrete", (r["file"], r["column"], pa.reason)


def test_paper_method_misses_real_rhythm(subset: dict) -> None:
    hits = _calls(subset, "paper")
    rhythmic = [h for k, v in subset.items() if v[0][2] == "rhythmic" for h in hits[k]]
    discrete = [h for k, v in subset.items() if v[0][2] == "discrete" for h in hits[k]]
    assert np.mean(rhythmic) <= 0.6  # the literal max - min of all extrema
    assert np.mean(discrete) >= 0.6


def test_real_rhythm_evidence_is_per_cycle(subset: dict) -> None:
    t, y, _ = subset[("Daphnet gait", "dev")][0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        pa = analyze_pattern(t, y)
    # Daphnet: a stride of about 1 s (a step of 0.5 s), 10 s windows
    assert pa.n_cycles >= 7
    assert pa.cycle_period is not None and 0.4 < pa.cycle_period < 1.5
    assert len(pa.maxima) == pa.n_cycles - 2  # ramp cycles left out
    assert "whole cycles" in pa.reason


def test_alternating_steps_are_cut_per_stride() -> None:
    # a gait-like signal: two unlike steps (swing 1.0 and 0.6) per stride of 1.2 s; the
    # autocorrelation's first peak is the step. Cut per step the maxima alternate (spreads 0.18
    # and 0.20 of the peak-to-peak); cut per stride every window holds both steps and they agree
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 14.0, 1.0 / 50.0)
    phase = 2 * np.pi * t / 1.2
    y = np.sin(2 * phase) * np.where(np.sin(phase) > 0, 1.0, 0.6) + 0.01 * rng.normal(size=t.size)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        pa = analyze_pattern(t, y)
    assert pa.cycle_period == pytest.approx(1.2, rel=0.03)
    assert pa.pattern == "rhythmic", pa.reason
    assert pa.max_spread < 0.05 and pa.min_spread < 0.05


def test_shared_fast_content_is_no_noise() -> None:
    # a sensor-like cycle of 1 s with a 12 Hz vibration of 0.6 that every cycle repeats (64 Hz,
    # noise 0.05): the local noise estimate counts the vibration (sigma ~0.6, the range only
    # ~3 sigma, below the floor of 16 and the cycles' waiver of 5), what does not repeat is ~0.05
    rng = np.random.default_rng(5)
    t = np.arange(0.0, 10.0, 1.0 / 64.0)
    y = np.sin(2 * np.pi * t) + 0.6 * np.sin(2 * np.pi * 12.0 * t) + 0.05 * rng.normal(size=t.size)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        pa = analyze_pattern(t, y)
        given = analyze_pattern(t, y, noise=0.6)  # a noise given is the noise: no waiver
    assert pa.noise > 0.4 and pa.value_range < 5.0 * pa.noise
    assert pa.above_noise_floor and pa.pattern == "rhythmic", pa.reason
    assert not given.above_noise_floor and given.pattern == "discrete"


def test_method_is_checked() -> None:
    t = np.linspace(0.0, 4.0, 120)
    with pytest.raises(ValueError, match="method must be one of 'cycles', 'paper'"):
        analyze_pattern(t, np.sin(t), method="all")


def test_slow_change_of_the_swing_is_not_unlike_cycles() -> None:
    # 16 cycles of 1 s whose swing falls from 1.0 to 0.35 and rises again (a walk that slows
    # and speeds up): the per-cycle maxima spread over 0.25 of the typical peak-to-peak (a
    # discrete call); their running median over 5 cycles follows the change, leaving them alike
    rng = np.random.default_rng(11)
    t = np.arange(0.0, 16.0, 1.0 / 30.0)
    swing = 1.0 - 0.65 * np.sin(np.pi * t / 16.0) ** 2
    y = swing * np.sin(2 * np.pi * t) + 0.005 * rng.normal(size=t.size)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        pa = analyze_pattern(t, y)
    assert pa.pattern == "rhythmic", pa.reason
    assert pa.max_spread < 0.15 and pa.min_spread < 0.15
    # the values returned are those of the signal: the maxima do differ by the swing
    assert max(pa.maxima) - min(pa.maxima) > 0.4
