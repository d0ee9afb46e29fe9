"""optimize on the real objective (toolbox.dmp.FitObjective): near a dense grid's optimum.

The rhythmic signal has about 91 samples per period and nfs stays <= 40: with few samples per
basis function, RhythmicDMP's epsilon dips sharply at nfs near an integer fraction of the samples
per period (e.g. 96 at nfs = 50 against 143 and 138 at 48 and 51 for 100 samples per period),
which no smooth surrogate can predict; docs/benchmarks/tuning.rst measures its effect.
"""

from __future__ import annotations

import numpy as np
import pytest
from utils import discrete_demo, rhythmic_demo

from toolbox.dmp import DiscreteDMP, FitObjective, RhythmicDMP
from toolbox.tuning import optimize_fit


def _grid_min(obj: FitObjective, alphas: np.ndarray, nfs_values: range) -> float:
    return min(obj(float(a), n) for n in nfs_values for a in alphas)


@pytest.mark.parametrize(
    ("pattern", "demo", "cls"),
    [
        ("discrete", discrete_demo(n=301), DiscreteDMP),
        ("rhythmic", rhythmic_demo(n=401), RhythmicDMP),
    ],
    ids=["discrete", "rhythmic"],
)
def test_bo_on_the_papers_epsilon(pattern, demo, cls) -> None:
    t, y = demo
    obj = FitObjective(pattern, t, y)
    r = optimize_fit(pattern, t, y, budget=25, seed=0, nfs_bounds=(2, 40))
    # a dense grid over the same space (all 39 nfs x 20 log-spaced alpha_z)
    best = _grid_min(obj, np.geomspace(0.01, 50.0, 20), range(2, 41))
    assert r.epsilon <= 1.02 * best, (r.summary(), best)
    # the result carries the fitted model at the chosen parameters, with its weights
    assert isinstance(r.dmp, cls) and r.dmp.nfs == r.nfs
    assert r.weights is not None and r.weights.shape == (r.nfs,)
    assert np.array_equal(r.weights, np.asarray(r.dmp.weights_))
    assert r.pattern == pattern
    assert r.epsilon == pytest.approx(obj(r.alpha_z, r.nfs), rel=1e-9)
    # the polish used the exact gradient and did not make things worse
    assert r.polished and r.polish.epsilon_after <= r.polish.epsilon_before


def test_parsimonious_on_the_papers_epsilon() -> None:
    t, y = discrete_demo(n=301)
    paper = optimize_fit("discrete", t, y, budget=20, seed=0, nfs_bounds=(2, 60))
    r = optimize_fit(
        "discrete",
        t,
        y,
        budget=20,
        seed=0,
        nfs_bounds=(2, 60),
        objective="parsimonious",
        tolerance=0.5,
    )
    assert r.nfs < paper.nfs and r.epsilon <= 1.5 * r.best_epsilon
    obj = FitObjective("discrete", t, y)
    # one basis function fewer does not reach the bound at the alpha_z found (bisection's claim)
    assert obj(r.alpha_z, r.nfs - 1) > 1.5 * r.best_epsilon * 0.98
