"""Virtual generalisation (Alg. 1 lines 15-28): right patterns verified, wrong ones not.

The paper's Sec. IV-A study: the whiteboard x of mode 1 forced rhythmic and y forced discrete, and
the mirror case for mode 2. Eq. 13 alone cannot reject them (a DMP's own generalisation refits to
the same weights whatever the pattern; measured here), the pattern re-analysis of the generalised
trajectories does.
"""

from __future__ import annotations

import numpy as np
import pytest

import toolbox as tb
from toolbox.datasets import whiteboard_demo
from toolbox.dmp import DiscreteDMP, RhythmicDMP
from toolbox.exceptions import InvalidParameterError
from toolbox.learning import Preprocessing, preprocess, virtual_generalization

FAST = Preprocessing(cutoff_hz=5.0, rate_hz=100.0)
WRONG = {1: {"x": "rhythmic", "y": "discrete"}, 2: {"x": "discrete", "y": "rhythmic"}}
RIGHT = {1: {"x": "discrete", "y": "rhythmic"}, 2: {"x": "rhythmic", "y": "discrete"}}


def _data(mode: int) -> tb.Demonstration:
    return preprocess(whiteboard_demo(mode, 0), FAST)[0]


def _model(pattern: str, t: np.ndarray, y: np.ndarray) -> DiscreteDMP | RhythmicDMP:
    if pattern == "discrete":
        return DiscreteDMP(alpha_z=10.0, nfs=40).fit(t, y)
    try:
        return RhythmicDMP(alpha_z=10.0, nfs=40).fit(t, y)
    except tb.ToolboxError:  # forced on a motion without a period: one cycle, as learn() does
        return RhythmicDMP(alpha_z=10.0, nfs=40, period=float(t[-1] - t[0])).fit(t, y)


@pytest.mark.parametrize("mode", [1, 2])
@pytest.mark.parametrize("name", ["x", "y"])
def test_right_pattern_verified(mode: int, name: str) -> None:
    data = _data(mode)
    pattern = RIGHT[mode][name]
    y = data.column(name)
    ver = virtual_generalization(pattern, _model(pattern, data.t, y), data.t, y)
    assert ver.verified, ver
    assert ver.demo_pattern == pattern
    assert all(abs(1.0 - r) < 1e-3 for r in ver.similarities)  # far inside threshold_4 = 0.01
    assert len(ver.learned_similarities) == len(ver.settings)


@pytest.mark.parametrize("mode", [1, 2])
@pytest.mark.parametrize("name", ["x", "y"])
def test_wrong_pattern_not_verified(mode: int, name: str) -> None:
    data = _data(mode)
    pattern = WRONG[mode][name]
    y = data.column(name)
    ver = virtual_generalization(pattern, _model(pattern, data.t, y), data.t, y, forced=True)
    assert not ver.verified, ver
    assert not ver.pattern_kept
    assert all(p != pattern for p in ver.generalized_patterns)
    assert ver.forced and ver.demo_pattern != pattern


def test_eq13_alone_cannot_reject_a_wrong_pattern() -> None:
    """The measured reason for the second criterion: r stays near 1 for the wrong model too."""
    data = _data(1)
    y = data.column("y")  # rhythmic, forced discrete
    ver = virtual_generalization("discrete", _model("discrete", data.t, y), data.t, y)
    assert ver.similarity_passed
    assert all(abs(1.0 - r) < 1e-6 for r in ver.similarities)


def test_learn_with_forced_wrong_patterns_is_not_verified() -> None:
    """Through learn() (mode 1; mode 2 is covered above on the same function)."""
    skill = tb.learn(whiteboard_demo(1, 0), budget=6, preprocess=FAST, patterns=WRONG[1], n_jobs=1)
    for d in skill.dimensions:
        assert d.pattern == WRONG[1][d.name]
        assert not d.verified, d.describe()
        assert d.verification.forced
    assert not skill.verified
    assert skill.settings["patterns"] == WRONG[1]


def test_near_still_dimension_is_discrete_and_verified() -> None:
    """A box lifted straight up barely moves sideways: 1 mm sway and noise, learned as discrete.

    The smooth rollouts of such a dimension look rhythmic to an analysis made for noisy
    recordings; the re-analysis sees them as recordings (raw time base, the demo's residual).
    """
    from toolbox.datasets import reach_signal, still_signal

    reach = reach_signal(duration=3.0, rate_hz=30.0, seed=1)
    for seed in (1, 2, 3):
        still = still_signal(duration=4.0, rate_hz=30.0, seed=seed)
        n = min(reach.t.size, still.t.size)
        demo = tb.Demonstration(
            reach.t[:n], np.column_stack([reach.y[:n], still.y[:n]]), ("x", "z")
        )
        skill = tb.learn(demo, budget=6, preprocess=FAST, n_jobs=1)
        assert skill["z"].pattern == "discrete"
        assert skill["z"].verified, skill["z"].verification
        assert skill.verified


def test_bad_arguments() -> None:
    data = _data(1)
    y = data.column("x")
    dmp = _model("discrete", data.t, y)
    with pytest.raises(InvalidParameterError, match="threshold"):
        virtual_generalization("discrete", dmp, data.t, y, threshold=1.5)
    with pytest.raises(InvalidParameterError, match="pattern"):
        virtual_generalization("chaotic", dmp, data.t, y)
    with pytest.raises(InvalidParameterError, match="positive"):
        virtual_generalization("rhythmic", _model("rhythmic", data.t, data.column("y")),
                               data.t, data.column("y"), amplitude_factors=(-1.0,))  # fmt: skip
    with pytest.raises(InvalidParameterError, match="at least one"):
        virtual_generalization("discrete", dmp, data.t, y, goal_offsets=())
