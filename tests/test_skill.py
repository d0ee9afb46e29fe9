"""Skill: rebuilt DMPs roll out exactly as the fitted ones; generalisation by dimension name."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from toolbox.dmp import DiscreteDMP, RhythmicDMP
from toolbox.dmp.state import dmp_from_state
from toolbox.exceptions import InvalidParameterError, NamesMismatchError
from toolbox.skill import DimensionSkill, Skill, Verification, load_skill

T = np.linspace(0.0, 4.0, 401)
X = 0.1 + 0.3 * (10 * (T / 4) ** 3 - 15 * (T / 4) ** 4 + 6 * (T / 4) ** 5)  # min-jerk 0.1 -> 0.4
Y = 0.05 * np.sin(2 * np.pi * T / 0.8)
W = 0.2 * np.sin(np.pi * T / 4) ** 2  # a wipe that returns to its start (range scaling)


def _ver(pattern: str) -> Verification:
    return Verification((1.0,), (1.0,), 0.01, True, (pattern,), True, pattern)


@pytest.fixture(scope="module")
def fitted() -> dict[str, object]:
    return {
        "x": DiscreteDMP(alpha_z=10.0, nfs=30).fit(T, X, name="x"),
        "y": RhythmicDMP(alpha_z=10.0, nfs=20).fit(T, Y, name="y"),
        "w": DiscreteDMP(alpha_z=10.0, nfs=30).fit(T, W, name="w"),
    }


@pytest.fixture(scope="module")
def skill(fitted: dict[str, object]) -> Skill:
    dims = tuple(
        DimensionSkill(n, d, cost=0.0, verification=_ver(d.pattern)) for n, d in fitted.items()
    )  # type: ignore[attr-defined]
    return Skill(dims, T)


def test_rebuilt_dmp_rolls_out_exactly(fitted: dict[str, object], skill: Skill) -> None:
    for d in skill.dimensions:
        a = fitted[d.name].rollout(goal=None)  # type: ignore[attr-defined]
        b = dmp_from_state(json.loads(json.dumps(d.dmp.state()))).rollout()
        np.testing.assert_array_equal(a.y, b.y)
        np.testing.assert_array_equal(a.yd, b.yd)
    assert skill["w"].scaling == "range" and skill["x"].scaling == "goal"


def test_reproduce_on_the_demo_time_base(skill: Skill) -> None:
    rep = skill.reproduce()
    assert rep.names == ("x", "y", "w")
    np.testing.assert_array_equal(rep.t, T)
    for name, ref in (("x", X), ("y", Y), ("w", W)):
        err = np.max(np.abs(rep.column(name)[T > 1.0] - ref[T > 1.0]))
        assert err < 0.05 * np.ptp(ref), name  # within 5 % of the range after the rhythmic ramp-in


def test_generalize_reaches_new_goals(skill: Skill) -> None:
    out = skill.generalize(goal={"x": 0.7, "w": 0.5}, start={"x": 0.0})
    assert abs(out.column("x")[0] - 0.0) < 1e-12
    assert abs(out.column("x")[-1] - 0.7) < 0.01 * 0.7
    assert abs(out.column("w")[-1] - 0.5) < 0.02
    np.testing.assert_allclose(out.column("y"), skill.reproduce().column("y"))


def test_generalize_amplitude_and_duration(skill: Skill) -> None:
    base = skill.reproduce()
    out = skill.generalize(amplitude={"y": 2.0})
    y0, y1 = base.column("y"), out.column("y")
    anchor = skill["y"].anchor
    np.testing.assert_allclose(y1 - anchor, 2.0 * (y0 - anchor), atol=1e-9)
    slow = skill.generalize(duration=8.0)
    assert abs(slow.duration - 8.0) < 1e-9
    assert abs(slow.column("x")[-1] - base.column("x")[-1]) < 1e-3


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"goal": {"z": 1.0}}, NamesMismatchError, "valid names"),
        ({"start": {"q": 1.0}}, NamesMismatchError, "'x', 'y', 'w'"),
        ({"amplitude": {"x": 2.0}}, InvalidParameterError, "rhythmic dimensions only"),
        ({"goal": {"x": float("nan")}}, InvalidParameterError, "finite"),
        ({"goal": {"x": "1"}}, InvalidParameterError, "number"),
        ({"goal": [("x", 1.0)]}, InvalidParameterError, "map"),
        ({"duration": 0.0}, InvalidParameterError, "positive"),
        ({"duration": float("inf")}, InvalidParameterError, "positive"),
    ],
)
def test_generalize_bad_input(skill: Skill, kwargs: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        skill.generalize(**kwargs)


def test_unknown_dimension_lists_names(skill: Skill) -> None:
    with pytest.raises(NamesMismatchError, match=r"\['x', 'y', 'w'\]"):
        skill["nope"]


def test_saved_skill_reproduces_identically(skill: Skill, tmp_path: Path) -> None:
    skill.save(tmp_path / "s.json")
    back = load_skill(tmp_path / "s.json")
    np.testing.assert_array_equal(back.reproduce().Y, skill.reproduce().Y)
    np.testing.assert_array_equal(
        back.generalize(goal={"x": 0.9}).Y, skill.generalize(goal={"x": 0.9}).Y
    )


@pytest.mark.parametrize(
    "kwargs", [{"goal": {"x": 1e300}}, {"goal": {"x": 1e308}}, {"duration": 1e-300}]
)
def test_generalize_far_out_of_scale_never_crashes(skill: Skill, kwargs: dict) -> None:
    """Either finite numbers or a ToolboxError, never an OverflowError or a NaN trajectory."""
    from toolbox.exceptions import ToolboxError

    try:
        out = skill.generalize(**kwargs)
    except ToolboxError:
        return
    assert np.all(np.isfinite(out.Y))


def test_skill_from_dmps_the_user_fitted(fitted: dict[str, object], tmp_path: Path) -> None:
    """The scikit-learn route: fit DMPs, assemble a skill with real evidence, save, load."""
    import toolbox as tb

    demo = tb.Demonstration(T, np.column_stack([X, Y]), ("x", "y"))
    dmps = {"x": fitted["x"], "y": fitted["y"]}
    skill = tb.skill_from_dmps(demo, dmps)  # type: ignore[arg-type]
    assert [d.pattern for d in skill.dimensions] == ["discrete", "rhythmic"]
    assert skill.verified  # a min-jerk reach and a sine keep their patterns when generalised
    assert skill["x"].cost == pytest.approx(tb.epsilon(fitted["x"], T, X))
    skill.save(tmp_path / "s.json")
    np.testing.assert_array_equal(
        load_skill(tmp_path / "s.json").reproduce().Y, skill.reproduce().Y
    )
    fitted["x"].fit(T, 2 * X)  # type: ignore[attr-defined]  # refitting does not change the skill
    np.testing.assert_array_equal(
        load_skill(tmp_path / "s.json").reproduce().Y, skill.reproduce().Y
    )
    fitted["x"].fit(T, X, name="x")  # type: ignore[attr-defined]
    with pytest.raises(NamesMismatchError, match="columns"):
        tb.skill_from_dmps(demo, {"x": fitted["x"]})  # type: ignore[dict-item]
    with pytest.raises(InvalidParameterError, match="time base"):
        tb.skill_from_dmps(demo, {"x": DiscreteDMP().fit(T[:100], X[:100]), "y": fitted["y"]})  # type: ignore[dict-item]
