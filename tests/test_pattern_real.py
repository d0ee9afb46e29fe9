"""The pattern analysis on real recordings made elsewhere (``data/real``, see its README).

A seeded subset of each source: real rhythmic sensor recordings (smartwatch walking and running,
gait accelerometers) must be called rhythmic, real discrete strokes (a hand tracked in video, a
Wiimote pick-up) discrete. The paper's literal test (``method="paper"``) is kept for the ablation
and fails most of the rhythmic ones, which is why the default reads cycles.
"""

from __future__ import annotations

import csv
import warnings
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

from toolbox import Demonstration
from toolbox.analysis import analyze_pattern
from toolbox.exceptions import PatternAmbiguityWarning

CORPUS = Path(__file__).resolve().parents[1] / "data" / "real"
#: Signals drawn per source.
PER_SOURCE = 6


def _subset(seed: int = 0) -> dict[str, list[tuple[np.ndarray, np.ndarray, str]]]:
    with (CORPUS / "manifest.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    by_source: dict[str, list[dict[str, str]]] = defaultdict(list)
    for row in rows:
        by_source[row["source"]].append(row)
    rng = np.random.default_rng(seed)
    out: dict[str, list[tuple[np.ndarray, np.ndarray, str]]] = {}
    for source, items in sorted(by_source.items()):
        picks = rng.choice(len(items), size=min(PER_SOURCE, len(items)), replace=False)
        out[source] = []
        for k in sorted(picks):
            row = items[int(k)]
            demo = Demonstration.from_csv(CORPUS / row["file"])
            out[source].append((demo.t, demo.column(row["column"]), row["pattern"]))
    return out


@pytest.fixture(scope="module")
def subset() -> dict[str, list[tuple[np.ndarray, np.ndarray, str]]]:
    return _subset()


def _calls(subset: dict, method: str) -> dict[str, list[bool]]:
    hits: dict[str, list[bool]] = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        for source, items in subset.items():
            hits[source] = [analyze_pattern(t, y, method=method).pattern == p for t, y, p in items]
    return hits


def test_corpus_has_two_real_sources_of_each_pattern(subset: dict) -> None:
    patterns = {source: {p for *_, p in items} for source, items in subset.items()}
    assert sum(v == {"rhythmic"} for v in patterns.values()) >= 2
    assert sum(v == {"discrete"} for v in patterns.values()) >= 2


def test_real_recordings_called_right(subset: dict) -> None:
    hits = _calls(subset, "cycles")
    rhythmic = [h for s, v in subset.items() if v[0][2] == "rhythmic" for h in hits[s]]
    discrete = [h for s, v in subset.items() if v[0][2] == "discrete" for h in hits[s]]
    # the bar: sensor-like rhythmic cycles >= 90 %, discrete strokes all
    assert np.mean(rhythmic) >= 0.9, hits
    assert all(discrete), hits


def test_paper_method_misses_real_rhythm(subset: dict) -> None:
    hits = _calls(subset, "paper")
    rhythmic = [h for s, v in subset.items() if v[0][2] == "rhythmic" for h in hits[s]]
    discrete = [h for s, v in subset.items() if v[0][2] == "discrete" for h in hits[s]]
    assert np.mean(rhythmic) <= 0.6  # the literal max - min of all extrema
    assert np.mean(discrete) >= 0.8


def test_real_rhythm_evidence_is_per_cycle(subset: dict) -> None:
    t, y, _ = subset["Daphnet gait"][0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        pa = analyze_pattern(t, y)
    # Daphnet: a stride of about 1 s, 10 s windows
    assert pa.n_cycles >= 7
    assert pa.cycle_period is not None and 0.4 < pa.cycle_period < 1.5
    assert len(pa.maxima) == pa.n_cycles - 2  # ramp cycles left out
    assert "whole cycles" in pa.reason


def test_method_is_checked() -> None:
    t = np.linspace(0.0, 4.0, 120)
    with pytest.raises(ValueError, match="method must be one of 'cycles', 'paper'"):
        analyze_pattern(t, np.sin(t), method="all")
