"""Obstacle avoidance: Hoffmann's steering term; gains chosen by the optimiser for a clearance."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from toolbox.dmp import DiscreteDMP
from toolbox.exceptions import InvalidParameterError, NamesMismatchError
from toolbox.execution import Executor
from toolbox.execution.obstacles import (
    AvoidanceGains,
    ObstacleAvoidance,
    PointObstacle,
    SphereObstacle,
    choose_gains,
    clearance_of,
)


def test_steering_matches_the_rotation_form() -> None:
    """p = gamma R v phi exp(-beta phi) exp(-kappa gap), R a +90 deg rotation about (o-x) x v."""
    rng = np.random.default_rng(0)
    gains = AvoidanceGains(40.0, 3.0, 5.0)
    for _ in range(20):
        o, x, v = rng.normal(size=(3, 3))
        radius = abs(rng.normal()) * 0.1
        term = ObstacleAvoidance([SphereObstacle(tuple(o), radius)], gains, ("x", "y", "z"))
        a = o - x
        axis = np.cross(a, v)
        R = Rotation.from_rotvec(np.pi / 2 * axis / np.linalg.norm(axis)).as_matrix()
        phi = np.arccos(a @ v / np.linalg.norm(a) / np.linalg.norm(v))
        gap = max(np.linalg.norm(a) - radius, 0.0)
        want = 40.0 * (R @ v) * phi * np.exp(-3.0 * phi) * np.exp(-5.0 * gap)
        np.testing.assert_allclose(term(0.0, x, v), want, rtol=1e-12, atol=1e-14)
        # it turns the velocity away from the obstacle
        assert term(0.0, x, v) @ a <= 1e-12


def _models() -> list[DiscreteDMP]:
    t = np.linspace(0.0, 1.0, 201)
    ramp = t**3 * (10 - 15 * t + 6 * t**2)
    bump = 1e-3 * np.sin(np.pi * t)
    return [
        DiscreteDMP(25.0, 30).fit(t, 0.3 * ramp, name="x"),
        DiscreteDMP(25.0, 30).fit(t, 0.2 * ramp + bump, name="y"),
        DiscreteDMP(25.0, 30).fit(t, bump + 1e-3 * t, name="z"),
    ]


def test_gains_chosen_for_a_clearance_keep_it() -> None:
    models = _models()
    obstacles = [SphereObstacle((0.15, 0.1, 0.0), 0.03)]
    nominal = Executor(models).run(0.004)
    assert clearance_of(nominal, obstacles) < 0.0  # the straight path goes through the sphere
    gains, achieved = choose_gains(
        lambda: Executor(models), obstacles, 0.02, dt=0.004, budget=8, seed=0
    )
    assert achieved >= 0.02
    ex = Executor(models)
    ex.coupling = ObstacleAvoidance(obstacles, gains, ex.scalar_names)
    path = ex.run(0.004)
    assert clearance_of(path, obstacles) == pytest.approx(achieved, abs=1e-12)
    settled = ex.run(0.004, duration=1.0)[-1]  # and the goal is still reached
    assert np.linalg.norm(settled - [m.goal_ for m in models]) < 1e-3


def test_bad_obstacles_are_refused() -> None:
    with pytest.raises(InvalidParameterError, match="3 finite coordinates"):
        PointObstacle((0.0, 1.0))
    with pytest.raises(InvalidParameterError, match="radius"):
        SphereObstacle((0.0, 0.0, 0.0), -1.0)
    with pytest.raises(NamesMismatchError, match="3 position columns"):
        ObstacleAvoidance([], AvoidanceGains(1.0, 1.0, 1.0), ("x", "y"))
    with pytest.raises(InvalidParameterError, match="clearance"):
        choose_gains(lambda: Executor(_models()), [PointObstacle((0, 0, 0))], 0.0)
