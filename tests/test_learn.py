"""learn(): Alg. 1 on every dimension of a demonstration (small budgets, 100 Hz, fast)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import toolbox as tb
from toolbox.datasets import whiteboard_demo
from toolbox.exceptions import InvalidParameterError, NamesMismatchError
from toolbox.learning import Preprocessing

#: test preprocessing: the paper's filter, but spline to 100 Hz instead of 1 kHz (speed)
FAST = Preprocessing(cutoff_hz=5.0, rate_hz=100.0)
BUDGET = 6


@pytest.fixture(scope="module")
def mode1() -> tb.Demonstration:
    return whiteboard_demo(1, 0)


@pytest.fixture(scope="module")
def skill1(mode1: tb.Demonstration) -> tb.Skill:
    return tb.learn(mode1, budget=BUDGET, seed=0, preprocess=FAST, n_jobs=1)


def test_mode1_patterns_right_and_verified(skill1: tb.Skill) -> None:
    assert skill1.names == ("x", "y")
    assert skill1["x"].pattern == "discrete"
    assert skill1["y"].pattern == "rhythmic"
    assert skill1.verified, skill1.describe()
    for d in skill1.dimensions:
        assert abs(1.0 - d.similarity) < d.verification.threshold
        assert d.verification.pattern_kept
        assert 0.01 <= d.alpha_z <= 50.0 and 2 <= d.nfs <= 200
        assert d.weights.shape == (d.nfs,)
        assert d.history.shape[1] == 3 and d.history.shape[0] >= BUDGET
        assert np.isfinite(d.cost) and d.cost >= np.nanmin(d.history[:, 2]) - 1e-9
    assert skill1["y"].period is not None and skill1["x"].period is None


def test_reproduction_follows_the_demo(skill1: tb.Skill, mode1: tb.Demonstration) -> None:
    rep = skill1.reproduce()
    assert rep.t.shape == skill1.t.shape
    np.testing.assert_array_equal(rep.t, skill1.t)
    x_demo = np.interp(rep.t, mode1.t, mode1.column("x"))
    err = np.sqrt(np.mean((rep.column("x") - x_demo) ** 2))
    assert err < 0.05 * np.ptp(x_demo)  # RMSE within 5 % of the range at budget 6


def test_settings_and_preprocessing_recorded(skill1: tb.Skill) -> None:
    assert skill1.settings["budget"] == BUDGET and skill1.settings["seed"] == 0
    assert skill1.settings["patterns"] == {}
    assert skill1.preprocessing["enabled"] is True
    assert skill1.preprocessing["rate_hz"] == 100.0
    assert skill1.preprocessing["applied_cutoff_hz"] == 5.0
    assert abs(np.mean(np.diff(skill1.t)) - 0.01) < 1e-9


def test_same_seed_same_skill_in_worker_processes(
    skill1: tb.Skill, mode1: tb.Demonstration
) -> None:
    again = tb.learn(mode1, budget=BUDGET, seed=0, preprocess=FAST, n_jobs=2)
    for a, b in zip(skill1.dimensions, again.dimensions, strict=True):
        assert (a.pattern, a.nfs) == (b.pattern, b.nfs)
        assert a.alpha_z == pytest.approx(b.alpha_z, rel=1e-9)
        np.testing.assert_allclose(a.weights, b.weights, rtol=1e-9, atol=1e-12)


def test_preprocess_off_keeps_the_samples() -> None:
    t = np.linspace(0.0, 2.0, 101)
    y = 0.1 + 0.2 * (10 * (t / 2) ** 3 - 15 * (t / 2) ** 4 + 6 * (t / 2) ** 5)
    demo = tb.Demonstration(t, y, ("z",))
    seen: list[tuple[int, int]] = []
    skill = tb.learn(
        demo, budget=BUDGET, preprocess=False, progress=lambda i, n: seen.append((i, n))
    )
    np.testing.assert_array_equal(skill.t, t)
    assert skill.preprocessing["enabled"] is False
    assert skill["z"].pattern == "discrete" and skill["z"].verified
    assert seen and seen[-1] == (BUDGET, BUDGET)
    assert [i for i, _ in seen] == sorted(i for i, _ in seen)
    out = skill.generalize(goal={"z": 0.5})
    assert abs(out.column("z")[-1] - 0.5) < 0.01 * 0.2  # new goal within 1 % of the motion


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"budget": 1}, InvalidParameterError, "budget"),
        ({"budget": 4}, InvalidParameterError, "budget must be an integer >= 5"),
        ({"budget": 2.5}, InvalidParameterError, "budget"),
        ({"seed": -1}, InvalidParameterError, "seed"),
        ({"k": (1.0, 1.0)}, InvalidParameterError, "three"),
        ({"k": (0.0, 0.0, 0.0)}, InvalidParameterError, "not all 0"),
        ({"k": "abc"}, InvalidParameterError, "three"),
        ({"patterns": {"q": "discrete"}}, NamesMismatchError, "valid names"),
        ({"patterns": {"x": "periodic"}}, InvalidParameterError, "discrete"),
        ({"patterns": ["x"]}, InvalidParameterError, "map"),
        ({"objective": "fast"}, InvalidParameterError, "parsimonious"),
        ({"n_jobs": 0}, InvalidParameterError, "n_jobs"),
        ({"threshold": 0.0}, InvalidParameterError, "threshold"),
        ({"threshold": "0.1"}, InvalidParameterError, "threshold"),
    ],
)
def test_bad_arguments(mode1: tb.Demonstration, kwargs: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        tb.learn(mode1, **kwargs)


def test_not_a_demonstration() -> None:
    with pytest.raises(InvalidParameterError, match="Demonstration"):
        tb.learn(np.zeros((10, 2)))  # type: ignore[arg-type]


def test_rhythmic_label_without_a_period_falls_back_to_discrete(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """If the analysis says rhythmic but no period can be estimated, learn a discrete model."""
    import toolbox.analysis as analysis
    from toolbox.exceptions import PatternAmbiguityWarning

    def says_rhythmic(t: np.ndarray, y: np.ndarray, **options: object) -> object:
        return SimpleNamespace(pattern="rhythmic")

    monkeypatch.setattr(analysis, "analyze_pattern", says_rhythmic)
    t = np.linspace(0.0, 2.0, 101)
    demo = tb.Demonstration(t, 0.2 * (t / 2) ** 2 * (3 - t), ("z",))
    with pytest.warns(PatternAmbiguityWarning, match="no period"):
        skill = tb.learn(demo, budget=BUDGET, preprocess=False)
    assert skill["z"].pattern == "discrete"
