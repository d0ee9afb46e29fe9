"""optimize: finds known optima, is deterministic, respects bounds, keeps the whole history."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_tuning_synthetic import Bowl, NoGradient

import toolbox as tb
from toolbox.exceptions import ToolboxError
from toolbox.tuning import OptimizationResult, optimize


@pytest.fixture(scope="module")
def bowl_run() -> tuple[Bowl, OptimizationResult, list[tuple[int, int, float]]]:
    obj = Bowl()
    ticks: list[tuple[int, int]] = []
    result = optimize(obj, budget=40, seed=0, progress=lambda i, n: ticks.append((i, n)))
    return obj, result, ticks


def test_finds_the_known_optimum_of_a_mixed_function(bowl_run) -> None:
    _, r, _ = bowl_run
    # minimum 1 at (alpha_z, nfs) = (3, 40); one step in nfs costs about 3e-4 near it
    assert r.epsilon <= 1.01 * Bowl.minimum
    assert 34 <= r.nfs <= 46
    assert abs(math.log(r.alpha_z / Bowl.alpha_star)) < 0.1
    assert r.objective == "paper" and r.best_nfs == r.nfs and r.best_epsilon == r.epsilon


def test_history_is_complete_and_in_order(bowl_run) -> None:
    obj, r, ticks = bowl_run
    h = r.history
    # every call the objective saw is in the history, in order, with its value
    # (the polish's evaluations go through value_and_grad, the rest through __call__)
    assert len(h) == r.n_evaluations == len(obj.calls) + (h.stage == "polish").sum()
    # the scans: every nfs within 8 of the search's best, and 16 alpha_z at the chosen nfs
    scan = h.stage == "scan"
    first = ~np.isin(h.stage, ["scan", "polish"])
    b = int(h.nfs[first][np.argmin(h.epsilon[first])])
    assert set(range(b - 8, b + 9)) <= set(h.nfs[scan].tolist()) | {b}
    assert (h.nfs[scan] == r.nfs).sum() >= 16
    called = h.stage != "polish"
    assert [
        (float(a), int(n)) for a, n in zip(h.alpha_z[called], h.nfs[called], strict=True)
    ] == obj.calls
    search = ~np.isin(h.stage, ["scan", "polish"])
    assert np.allclose(
        h.epsilon, [Bowl()(a, int(n)) for a, n in zip(h.alpha_z, h.nfs, strict=True)], rtol=1e-12
    )
    assert list(h.stage[:10]) == ["initial"] * 10  # default design: budget // 4 = 10 points
    assert (h.stage[10:40] == "bayes").all() and search.sum() == 40
    pairs = set(zip(h.alpha_z, h.nfs, strict=True))
    assert len(pairs) == len(h)  # no point evaluated twice
    # the best is the history's best, after the polish
    assert r.epsilon == pytest.approx(h.epsilon.min(), rel=0, abs=0)
    # progress: once per search evaluation, counting up, with the running best
    assert [i for i, _ in ticks] == list(range(1, 41))  # progress(done, total), one protocol
    assert all(n == 40 for _, n in ticks)


def test_result_fields(bowl_run) -> None:
    _, r, _ = bowl_run
    assert isinstance(r.nfs, int) and isinstance(r.alpha_z, float)
    assert r.pattern == "discrete"  # taken from the objective
    assert r.dmp is None and r.weights is None  # Bowl has no fitted()
    assert r.polished and r.polish.done and r.polish.nfs == r.nfs
    assert r.polish.epsilon_after <= r.polish.epsilon_before
    assert r.seed == 0 and r.budget == 40
    assert "nfs=" in r.summary()
    assert tb.optimize is optimize and tb.OptimizationResult is OptimizationResult
    with pytest.raises(AttributeError):
        r.nfs = 3  # frozen


def test_same_seed_same_result_other_seed_other_design() -> None:
    a = optimize(Bowl(), budget=14, seed=3)
    b = optimize(Bowl(), budget=14, seed=3)
    c = optimize(Bowl(), budget=14, seed=4)
    for field in ("alpha_z", "nfs", "epsilon", "stage"):
        x, y = getattr(a.history, field), getattr(b.history, field)
        assert np.array_equal(x, y), field
    assert (a.alpha_z, a.nfs, a.epsilon) == (b.alpha_z, b.nfs, b.epsilon)
    assert not np.array_equal(a.history.alpha_z[:5], c.history.alpha_z[:5])


def test_bounds_respected_and_nfs_integer() -> None:
    seen: list[tuple[object, object]] = []

    class Spy(Bowl):
        def __call__(self, alpha_z: float, nfs: int) -> float:
            seen.append((alpha_z, nfs))
            return super().__call__(alpha_z, nfs)

    r = optimize(Spy(), budget=15, seed=1, alpha_bounds=(5.0, 20.0), nfs_bounds=(50, 60))
    h = r.history
    assert ((h.alpha_z >= 5.0) & (h.alpha_z <= 20.0)).all()
    assert ((h.nfs >= 50) & (h.nfs <= 60)).all() and h.nfs.dtype.kind == "i"
    assert all(type(n) is int for _, n in seen) and all(type(a) is float for a, _ in seen)
    # the constrained optimum sits on the corner nearest (3, 40)
    assert r.nfs == 50 and r.alpha_z == pytest.approx(5.0, rel=1e-3)


def test_a_single_nfs_value_is_a_one_dimensional_search() -> None:
    r = optimize(Bowl(), budget=10, seed=0, nfs_bounds=(40, 40))
    assert set(r.history.nfs.tolist()) == {40}
    assert r.alpha_z == pytest.approx(3.0, rel=1e-3)


def test_without_gradient_no_polish_and_said_so() -> None:
    r = optimize(NoGradient(), budget=12, seed=0)
    assert not r.polished and "value_and_grad" in r.polish.method
    assert r.polish.epsilon_after == r.epsilon <= r.polish.epsilon_before  # the scan still ran
    r = optimize(Bowl(), budget=12, seed=0, polish=False)
    assert not r.polished and (r.history.stage != "polish").all()


def test_failed_evaluations_are_recorded_as_inf_and_avoided() -> None:
    class Fragile(Bowl):
        def __call__(self, alpha_z: float, nfs: int) -> float:
            if alpha_z > 10.0:
                raise ToolboxError("unstable")
            return super().__call__(alpha_z, nfs)

        def value_and_grad(self, alpha_z: float, nfs: int) -> tuple[float, float]:
            if alpha_z > 10.0:
                return math.nan, math.nan
            return super().value_and_grad(alpha_z, nfs)

    r = optimize(Fragile(), budget=25, seed=0)
    h = r.history
    assert np.isinf(h.epsilon[h.alpha_z > 10.0]).all() and (h.alpha_z > 10.0).any()
    assert math.isfinite(r.epsilon) and r.alpha_z <= 10.0 and r.epsilon < 1.05


def test_silent_by_default(capsys) -> None:
    import warnings

    optimize(Bowl(), budget=6, seed=0)  # imports and first-use warnings of the libraries
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        optimize(Bowl(), budget=14, seed=0)
    assert [str(w.message) for w in caught] == []
    out = capsys.readouterr()
    assert out.out == "" and out.err == ""
