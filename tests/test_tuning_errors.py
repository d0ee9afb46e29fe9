"""Bad arguments to optimize get ToolboxError subclasses that say what is accepted."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_tuning_synthetic import Bowl

from toolbox.exceptions import InvalidParameterError, ToolboxError
from toolbox.tuning import (
    InvalidBoundsError,
    InvalidBudgetError,
    ObjectiveError,
    TuningError,
    optimize,
    optimize_fit,
)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"budget": 3}, InvalidBudgetError, "smaller than the initial design of 5"),
        ({"budget": 6, "n_initial": 8}, InvalidBudgetError, "budget >= 8"),
        ({"budget": 0}, InvalidBudgetError, ">= 1"),
        ({"budget": 4.5}, InvalidBudgetError, "integer"),
        ({"budget": True}, InvalidBudgetError, "integer"),
        ({"n_initial": 0}, InvalidBudgetError, ">= 1"),
        ({"seed": -1}, InvalidParameterError, "seed must be an integer >= 0"),
        ({"seed": "a"}, InvalidParameterError, "seed"),
        ({"alpha_bounds": (50.0, 0.01)}, InvalidBoundsError, "lo < hi"),
        ({"alpha_bounds": (0.0, 50.0)}, InvalidBoundsError, "positive"),
        ({"alpha_bounds": (-2.0, -1.0)}, InvalidBoundsError, "positive"),
        ({"nfs_bounds": (200, 2)}, InvalidBoundsError, "lo <= hi"),
        ({"nfs_bounds": (1, 200)}, InvalidBoundsError, "at least 2"),
        ({"nfs_bounds": (0, 1)}, InvalidBoundsError, "at least 2"),
        ({"objective": "aic"}, InvalidParameterError, "'paper', 'parsimonious'"),
        ({"tolerance": -0.1}, InvalidBudgetError, "tolerance"),
        ({"tolerance": math.inf}, InvalidBudgetError, "tolerance"),
        ({"progress": 3}, InvalidParameterError, "progress"),
    ],
)
def test_bad_arguments(kwargs, error, match) -> None:
    obj = Bowl()
    with pytest.raises(error, match=match) as info:
        optimize(obj, **kwargs)
    assert isinstance(info.value, ToolboxError)
    assert obj.calls == []  # rejected before any evaluation


def test_bad_problems() -> None:
    t, y = np.linspace(0, 1, 101), np.linspace(0, 1, 101) ** 2
    with pytest.raises(InvalidParameterError, match="'discrete', 'rhythmic'"):
        optimize_fit("periodic", t, y)
    with pytest.raises(ObjectiveError, match="optimize_fit"):
        optimize("discrete")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        optimize(Bowl(), t, y)  # type: ignore[misc]
    with pytest.raises(ObjectiveError, match="callable"):
        optimize(42)  # type: ignore[arg-type]


def test_seed_errors_are_not_budget_errors() -> None:
    """optimize(seed=-1) says what is wrong with the seed, as learn() does."""
    with pytest.raises(InvalidParameterError, match="seed") as info:
        optimize(Bowl(), seed=-1)
    assert not isinstance(info.value, InvalidBudgetError)


def test_objectives_that_misbehave() -> None:
    with pytest.raises(ObjectiveError, match="must return a number"):
        optimize(lambda a, n: "cheap", budget=5)
    with pytest.raises(ObjectiveError, match=">= 0"):
        optimize(lambda a, n: -1.0, budget=5)

    def broken(alpha_z: float, nfs: int) -> float:
        raise ToolboxError("cannot fit")

    with pytest.raises(ObjectiveError, match="failed at all 5") as info:
        optimize(broken, budget=5)
    assert isinstance(info.value, TuningError)
    # NaN counts as a failed evaluation, not a value
    with pytest.raises(ObjectiveError, match="failed at all"):
        optimize(lambda a, n: math.nan, budget=5)


def test_bugs_in_an_objective_are_not_swallowed() -> None:
    def buggy(alpha_z: float, nfs: int) -> float:
        raise KeyError("a programming error")

    with pytest.raises(KeyError):
        optimize(buggy, budget=5)
