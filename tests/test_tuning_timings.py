"""What a search costs (OptimizationResult.timings) and the polish's bound check."""

from __future__ import annotations

import pytest
from test_tuning_synthetic import Bowl

from toolbox.tuning import optimize
from toolbox.tuning.objective import Recorder
from toolbox.tuning.polish import AT_BOUND, METHOD, polish_alpha
from toolbox.tuning.space import SearchSpace


def test_timings_split_the_evaluations_and_the_wall_time() -> None:
    r = optimize(Bowl(), budget=12, seed=0)
    t = r.timings
    assert t is not None and t.gp_fits >= 1
    assert t.search.evaluations == 12
    assert t.search.evaluations + t.polish.evaluations == r.n_evaluations
    for stage in (t.search, t.polish):
        assert 0.0 <= stage.objective_seconds <= stage.seconds
        assert stage.overhead_seconds == pytest.approx(stage.seconds - stage.objective_seconds)
    assert r.history.seconds.shape == r.history.epsilon.shape and (r.history.seconds >= 0).all()


def test_a_minimum_on_a_bound_needs_no_gradient() -> None:
    obj, space = Bowl(), SearchSpace(alpha_bounds=(5.0, 50.0))  # the bowl's minimum is at 3
    rec = Recorder(obj)
    rep = polish_alpha(rec, space, alpha_z=5.0, nfs=40, epsilon=rec(5.0, 40, "bayes"))
    assert rep.done and rep.method == AT_BOUND and rep.n_evaluations == 1
    assert obj.grad_calls == 0 and rep.alpha_after == 5.0


def test_a_bound_start_with_a_lower_inside_is_polished() -> None:
    obj, space = Bowl(), SearchSpace(alpha_bounds=(1.0, 50.0))
    rec = Recorder(obj)
    rep = polish_alpha(rec, space, alpha_z=50.0, nfs=40, epsilon=rec(50.0, 40, "bayes"))
    assert rep.method == METHOD and obj.grad_calls >= 1
    assert rep.epsilon_after < rep.epsilon_before and abs(rep.alpha_after - 3.0) < 0.01
