"""Real logs' time stamps through ``learn`` and ``dmp-toolbox learn``: +-2 ms jitter, ms rounding.

(``test_timestamps.py`` covers the preprocessing of both and a jittered log through the CLI.)
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import toolbox as tb
from toolbox.cli import main
from toolbox.exceptions import PatternAmbiguityWarning

RATE = 30.0  # [Hz], a camera log
PERIOD = 1.25  # [s]


def _stamps(kind: str) -> np.ndarray:
    t = np.arange(0.0, 6.0, 1.0 / RATE)
    if kind == "jittered":  # ROS / motion-capture / camera logs: +-2 ms
        return t + np.random.default_rng(7).uniform(-0.002, 0.002, t.size)
    return np.round(t, 3)  # millisecond stamps: steps of 33 and 34 ms


def _wipe(t: np.ndarray) -> np.ndarray:
    """A rhythmic x (period 1.25 s, 0.1 m) and a discrete y (a 0.3 m reach) [m]."""
    u = np.clip(t / t[-1], 0.0, 1.0)
    x = 0.4 + 0.1 * np.sin(2 * np.pi * t / PERIOD)
    y = 0.1 + 0.3 * u**3 * (10 - 15 * u + 6 * u**2)
    return np.column_stack([x, y])


def test_learn_takes_jittered_stamps() -> None:
    t = _stamps("jittered")
    assert np.ptp(np.diff(t)) > 5e-4  # the stamps are not uniform (what failed before)
    demo = tb.Demonstration(t, _wipe(t), names=("x", "y"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        skill = tb.learn(demo, budget=6, n_jobs=1)
    assert [d.pattern for d in skill.dimensions] == ["rhythmic", "discrete"]
    assert skill.dimensions[0].period == pytest.approx(PERIOD, rel=0.01)
    # the reproduction follows the demonstration: within 1 cm past the rhythmic start-up cycle
    out = skill.reproduce()
    late = out.t >= PERIOD
    clean = _wipe(out.t[late])
    assert np.max(np.abs(out.Y[late] - clean)) < 0.01


def test_cli_learn_takes_millisecond_stamps(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    t = _stamps("rounded")
    assert np.ptp(np.diff(t)) > 5e-4
    rows = zip(t.tolist(), _wipe(t).tolist(), strict=True)
    lines = ["t,x,y"] + [f"{tk:.3f},{a!r},{b!r}" for tk, (a, b) in rows]
    (tmp_path / "log.csv").write_text("\n".join(lines) + "\n")
    out = tmp_path / "skill.json"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        code = main(["learn", str(tmp_path / "log.csv"), "-o", str(out), "--budget", "6",
                     "--jobs", "1", "--quiet"])  # fmt: skip
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "uniformly sampled" not in captured.err
    skill = tb.load_skill(out)
    assert [d.pattern for d in skill.dimensions] == ["rhythmic", "discrete"]
    assert skill.dimensions[0].period == pytest.approx(PERIOD, rel=0.01)
