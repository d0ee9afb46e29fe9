"""objective="parsimonious": the smallest nfs within the stated tolerance of the best."""

from __future__ import annotations

import numpy as np
import pytest
from test_tuning_synthetic import Bowl, Saturating

from toolbox.tuning import optimize


@pytest.mark.parametrize("tolerance", [0.25, 0.5])
def test_parsimonious_picks_the_smallest_nfs_within_tolerance(tolerance: float) -> None:
    obj = Saturating()
    paper = optimize(obj, budget=20, seed=0)
    assert paper.nfs == 200  # like the paper's epsilon: more basis functions always help
    r = optimize(obj, budget=20, seed=0, objective="parsimonious", tolerance=tolerance)
    assert r.objective == "parsimonious" and r.tolerance == tolerance
    assert r.best_nfs == 200 and r.best_epsilon == pytest.approx(paper.epsilon, rel=1e-9)
    assert r.epsilon <= (1.0 + tolerance) * r.best_epsilon
    # exact answer: the least integer nfs whose best epsilon (at alpha_z = 3) meets the bound;
    # Brent's line search places alpha_z to ~1e-2 in log, which can cost at most one step in nfs
    expected = obj.smallest_nfs(tolerance)
    assert expected <= r.nfs <= expected + 1 and r.nfs < paper.nfs
    assert r.polished and r.polish.nfs == r.nfs
    assert (r.history.stage == "parsimony").sum() > 0
    # the search part of the history is the paper run's
    search = r.history.stage != "parsimony"
    n = int((paper.history.stage != "polish").sum())
    assert np.array_equal(r.history.alpha_z[search][:n], paper.history.alpha_z[:n])


def test_parsimonious_with_zero_tolerance_keeps_the_best_model() -> None:
    r = optimize(Saturating(), budget=15, seed=0, objective="parsimonious", tolerance=0.0)
    assert r.nfs == r.best_nfs == 200 and r.epsilon == r.best_epsilon


def test_parsimonious_on_an_interior_optimum_never_goes_above_it() -> None:
    r = optimize(Bowl(), budget=30, seed=0, objective="parsimonious", tolerance=0.05)
    assert r.nfs <= r.best_nfs and r.epsilon <= 1.05 * r.best_epsilon
    # 1 + 0.5 log(n / 40)^2 <= 1.05 (at alpha_z = 3) needs n >= 40 exp(-sqrt(0.1)) = 29.1
    assert 29 <= r.nfs <= 33
