"""Skill.sample(): draws within the weights' bound, so every drawn model saves and loads."""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from toolbox.dmp import DiscreteDMP, DiscreteQuaternionDMP, RhythmicDMP
from toolbox.dmp.orientation_state import quaternion_dmp_from_state
from toolbox.dmp.state import check_weights, dmp_from_state, weight_limits
from toolbox.skill import DimensionSkill, Skill, Verification, load_skill
from toolbox.skill.orientation_skill import OrientationSkill
from toolbox.skill.sampling import SampleClippedWarning, draw_weights

T = np.linspace(0.0, 4.0, 201)
X = 0.1 + 0.3 * (10 * (T / 4) ** 3 - 15 * (T / 4) ** 4 + 6 * (T / 4) ** 5)  # min-jerk 0.1 -> 0.4
Y = 0.05 * np.sin(2 * np.pi * T / 0.8)
Q = Rotation.from_rotvec(np.outer(X - 0.1, [0.0, 0.0, 2.0])).as_quat(scalar_first=True)  # 34 deg


def _ver(pattern: str) -> Verification:
    return Verification((1.0,), (1.0,), 0.01, True, (pattern,), True, pattern)


def _with_weights(model: Any, weights: Any) -> Any:
    """A copy of the fitted ``model`` with other weights (within the bound)."""
    load = quaternion_dmp_from_state if np.ndim(model.weights_) == 2 else dmp_from_state
    return load({**model.state(), "weights": np.asarray(weights).tolist()})


def _members(model: Any, fraction: float) -> tuple[Any, ...]:
    """Three members: the model's weights moved by -, 0 and + ``fraction`` of the bound."""
    limit = weight_limits(model.pattern, model.nfs, model.alpha_z)
    limit = limit.reshape(-1, *([1] * (np.ndim(model.weights_) - 1)))
    w = model.weights_
    return tuple(_with_weights(model, w + s * fraction * limit) for s in (-1.0, 0.0, 1.0))


def _skill(fraction: float) -> Skill:
    """x discrete, y rhythmic and an orientation, each with three members ``fraction`` of the
    bound apart; 0 gives members equal to the mean model."""
    x = DiscreteDMP(alpha_z=10.0, nfs=20).fit(T, X)
    y = RhythmicDMP(alpha_z=10.0, nfs=12).fit(T, Y)
    q = DiscreteQuaternionDMP(alpha_z=10.0, nfs=15).fit(T, Q)
    dims = tuple(
        DimensionSkill(n, m, cost=0.0, verification=_ver(m.pattern), members=_members(m, fraction))
        for n, m in (("x", x), ("y", y))
    )
    o = OrientationSkill(q, cost=0.0, verification=_ver("discrete"), members=_members(q, fraction))
    return Skill(dims, T, orientation=o)


def test_drawn_weights_stay_within_the_bound_and_the_clipped_draws_are_counted() -> None:
    x = DiscreteDMP(alpha_z=25.0, nfs=30).fit(T, X)  # phase 2e-4 at the last centre
    limit = weight_limits("discrete", 30, 25.0)
    ws, clipped = draw_weights(_members(x, 0.9), 200, np.random.default_rng(0))
    assert ws.shape == (200, 30)
    assert np.all(np.abs(ws) <= limit)
    # members at -0.9, 0, +0.9 of the bound: a draw is 0.9 z limit with z ~ N(0, 1) per function
    # (one common z: the members differ by one direction), so |z| > 1 / 0.9 in 27 % of the draws
    over = int(np.sum(np.abs(ws[:, 0]) == limit[0]))
    assert clipped == over and 0.17 * 200 < clipped < 0.37 * 200, clipped
    # clipped draws sit on the bound; the others are the unclipped draw itself
    raw, _ = draw_weights(_members(x, 0.9 * 1e-6), 200, np.random.default_rng(0))
    inside = np.abs(ws[:, 0]) < limit[0]
    w = x.weights_
    np.testing.assert_allclose(ws[inside] - w, (raw[inside] - w) * 1e6, rtol=1e-6)
    # an orientation's (nfs, 3) weights: the bound per basis function, the three columns alike
    q = DiscreteQuaternionDMP(alpha_z=25.0, nfs=10).fit(T, Q)
    wq, n_q = draw_weights(_members(q, 0.9), 50, np.random.default_rng(1))
    assert wq.shape == (50, 10, 3) and n_q >= 5
    for w in wq:
        check_weights(w, "discrete", 25.0, "draw")  # raises beyond the bound


def test_every_drawn_skill_saves_and_loads(tmp_path: Path) -> None:
    """Members 0.9 of the bound apart: a quarter of the draws cross it, for positions and
    orientation alike; each drawn model is clipped, rolls out, and saves and loads as a skill."""
    skill = _skill(0.9)
    with pytest.warns(SampleClippedWarning, match=r"'x' \d+ of 12.*'y' \d+ of 12.*'q' \d+ of 12"):
        samples = skill.sample(12, seed=3)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SampleClippedWarning)  # the same draws: warns again
        with pytest.raises(SampleClippedWarning):
            skill._drawn_models(12, 3)
    with pytest.warns(SampleClippedWarning):
        draws = skill._drawn_models(12, 3)
    hit = {"x": 0, "y": 0, "q": 0}
    for i, ((x, y), q) in enumerate(draws):
        for name, model in (("x", x), ("y", y), ("q", q)):
            limit = weight_limits(model.pattern, model.nfs, model.alpha_z)
            size = np.abs(model.weights_).reshape(model.nfs, -1).max(axis=1)
            assert np.all(size <= limit)
            hit[name] += int(np.any(size == limit))
        o = skill.orientation
        assert o is not None
        drawn = Skill(
            (replace(skill["x"], dmp=x, members=()), replace(skill["y"], dmp=y, members=())),
            skill.t,
            orientation=replace(o, dmp=q, members=()),
        )
        drawn.save(tmp_path / f"draw{i}.json")
        back = load_skill(tmp_path / f"draw{i}.json")
        np.testing.assert_array_equal(back.reproduce().Y, samples[i].Y)
        assert np.all(np.isfinite(samples[i].Y))
    assert all(n >= 1 for n in hit.values()), hit  # the spread crossed the bound in each


def test_draws_inside_the_bound_are_unchanged_and_silent() -> None:
    """A spread far inside the bound: no warning, and the draws of a seed are as before."""
    skill = _skill(1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SampleClippedWarning)
        a = skill.sample(3, seed=5)
    rng = np.random.default_rng(5)
    expected = []
    for d in skill.dimensions:  # the draw of Skill.sample before the bound: mean + z @ root
        W = np.stack([m.weights_ for m in d.members])
        root = (W - W.mean(axis=0)) / np.sqrt(len(W) - 1)
        expected.append(W.mean(axis=0) + rng.standard_normal((3, len(W))) @ root)
    for i, (models, _) in enumerate(skill._drawn_models(3, 5)):
        for model, ws in zip(models, expected, strict=True):
            np.testing.assert_array_equal(model.weights_, ws[i])
    assert all(np.all(np.isfinite(s.Y)) for s in a)
    zero = _skill(0.0)  # members equal to the mean (0 spread): every draw is the mean model
    rep = zero.reproduce()
    assert all(np.allclose(s.Y, rep.Y, rtol=0, atol=1e-12) for s in zero.sample(2, seed=1))
