"""A skill file the toolbox writes always loads, and reproduces the same movement.

A discrete fit with alpha_z near the paper's upper bound 50 has a phase of 6e-8 at the end of the
movement, so its last weights are of order 1e9 (the forcing term divided by s S): that fit is
legitimate, and it used to be written and then refused by the loader (``whiteboard_mode2_1.csv``,
dimension y). Small budgets and a 100 Hz spline keep this fast.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import toolbox as tb
from toolbox.dmp.state import MAX_WEIGHT, check_state, weight_limits
from toolbox.exceptions import InvalidParameterError
from toolbox.learning import Preprocessing
from toolbox.learning.preprocessing import preprocess

DEMOS = Path(__file__).resolve().parents[1] / "data" / "demonstrations"
FAST = Preprocessing(cutoff_hz=5.0, rate_hz=100.0)


def _round_trip(skill: tb.Skill, path: Path) -> None:
    skill.save(path)
    loaded = tb.load_skill(path)
    a, b = skill.reproduce(), loaded.reproduce()
    assert a.names == b.names
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.Y, b.Y)  # identical, not merely close


def test_mode2_high_alpha_fit_saves_and_loads(tmp_path: Path) -> None:
    """The failing case: y of whiteboard_mode2_1 at alpha_z=49.1, nfs=200 (what learn chose)."""
    demo, _ = preprocess(tb.Demonstration.from_csv(DEMOS / "whiteboard_mode2_1.csv"), FAST)
    y = tb.DiscreteDMP(alpha_z=49.1, nfs=200).fit(demo.t, demo.column("y"), name="y")
    assert y.weights_ is not None
    assert np.max(np.abs(y.weights_)) > 1e9  # the legitimate weights the old bound refused
    x = tb.RhythmicDMP(alpha_z=1.09, nfs=199).fit(demo.t, demo.column("x"), name="x")
    _round_trip(tb.skill_from_dmps(demo, {"x": x, "y": y}), tmp_path / "m2.json")


@pytest.mark.parametrize(
    "name", ["whiteboard_mode2_1.csv", "whiteboard_mode1_1.csv", "stacking_1.csv"]
)
def test_learned_skill_file_loads_and_reproduces(name: str, tmp_path: Path) -> None:
    """learn with the search pushed to high alpha_z and nfs (largest weights), save, load."""
    demo = tb.Demonstration.from_csv(DEMOS / name)
    skill = tb.learn(
        demo,
        budget=5,
        seed=0,
        preprocess=FAST,
        alpha_bounds=(40.0, 50.0),
        nfs_bounds=(150, 200),
        n_jobs=1,
    )
    _round_trip(skill, tmp_path / "skill.json")


def test_loader_still_refuses_weights_beyond_the_phase_scaled_bound() -> None:
    """The bound still guards: a weight past MAX_WEIGHT / c_i is refused, at the first centre."""
    dmp = tb.DiscreteDMP(alpha_z=25.0, nfs=10).fit(
        np.linspace(0.0, 1.0, 50), np.linspace(0.0, 1.0, 50) ** 2
    )
    state = dmp.state()
    limits = weight_limits("discrete", 10, 25.0)
    assert limits[0] == pytest.approx(MAX_WEIGHT)  # c_0 = 1
    assert limits[-1] == pytest.approx(MAX_WEIGHT * np.exp(25.0 / 3.0), rel=1e-9)
    state["weights"] = [0.0] * 9 + [float(limits[-1]) * 0.99]
    check_state(state, "discrete", 10, 25.0)  # within: accepted
    state["weights"] = [float(limits[0]) * 1.01] + [0.0] * 9
    with pytest.raises(InvalidParameterError, match="weight 0 of 10 is"):
        check_state(state, "discrete", 10, 25.0)


def test_fit_beyond_the_bound_is_refused_before_anything_is_written(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The fit checks the loader's bound: a degenerate fit raises instead of leaving bad weights."""
    import toolbox.dmp.state as state_module

    t = np.linspace(0.0, 1.0, 50)
    monkeypatch.setattr(state_module, "MAX_WEIGHT", 1e-3)
    with pytest.raises(InvalidParameterError, match="degenerate fit"):
        tb.DiscreteDMP(alpha_z=25.0, nfs=10).fit(t, t**2)
    with pytest.raises(InvalidParameterError, match="degenerate fit"):
        tb.RhythmicDMP(alpha_z=5.0, nfs=10).fit(t, np.sin(2 * np.pi * 3 * t))
