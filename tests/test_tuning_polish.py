"""polish_alpha: the gradient refinement of alpha_z at fixed nfs never worsens epsilon."""

from __future__ import annotations

import math

import pytest
from test_tuning_synthetic import Bowl, NoGradient

from toolbox.tuning.objective import Recorder
from toolbox.tuning.polish import METHOD, polish_alpha
from toolbox.tuning.space import SearchSpace


@pytest.mark.parametrize("start", [0.3, 1.0, 20.0])
def test_polish_reaches_the_minimum_in_alpha(start: float) -> None:
    obj, space = Bowl(), SearchSpace()
    rec = Recorder(obj)
    eps0 = rec(start, 40, "bayes")
    rep = polish_alpha(rec, space, alpha_z=start, nfs=40, epsilon=eps0)
    assert rep.done and rep.method == METHOD and rep.nfs == 40
    # at nfs = 40 the minimum over alpha_z is 1 at alpha_z = 3
    assert rep.epsilon_after < rep.epsilon_before and rep.epsilon_after <= 1.0 + 1e-6
    assert abs(math.log(rep.alpha_after / 3.0)) < 1e-3
    assert rep.improvement == pytest.approx(1.0 - rep.epsilon_after / eps0)
    assert 1 <= rep.n_evaluations <= 12 and obj.grad_calls == rep.n_evaluations
    assert (rec.history().stage[1:] == "polish").all()


def test_polish_respects_the_bounds_and_keeps_a_boundary_optimum() -> None:
    obj, space = Bowl(), SearchSpace(alpha_bounds=(5.0, 50.0))
    rec = Recorder(obj)
    eps0 = rec(5.0, 40, "bayes")  # the constrained optimum is the lower bound
    rep = polish_alpha(rec, space, alpha_z=5.0, nfs=40, epsilon=eps0)
    assert rep.alpha_after == pytest.approx(5.0) and rep.epsilon_after == pytest.approx(eps0)
    assert (rec.history().alpha_z >= 5.0).all()


def test_polish_keeps_the_start_when_nothing_is_better() -> None:
    obj, space = Bowl(), SearchSpace()
    rec = Recorder(obj)
    rep = polish_alpha(rec, space, alpha_z=3.0, nfs=40, epsilon=rec(3.0, 40, "bayes"))
    assert rep.epsilon_after == rep.epsilon_before == 1.0 and rep.alpha_after == 3.0
    assert rep.improvement == 0.0


def test_no_gradient_no_polish() -> None:
    rec = Recorder(NoGradient())
    rep = polish_alpha(rec, SearchSpace(), alpha_z=1.0, nfs=40, epsilon=rec(1.0, 40, "bayes"))
    assert not rep.done and rep.n_evaluations == 0 and rep.alpha_after == 1.0


def test_an_isolated_dip_in_nfs_next_to_the_best_is_found() -> None:
    from test_tuning_synthetic import Saturating

    from toolbox.tuning import optimize

    class Dip(Saturating):
        """Saturating, with nfs = 195 5 % below its neighbours (as the DMP basis can make it)."""

        def __call__(self, alpha_z: float, nfs: int) -> float:
            return super().__call__(alpha_z, nfs) * (0.95 if nfs == 195 else 1.0)

        def value_and_grad(self, alpha_z: float, nfs: int) -> tuple[float, float]:
            value, grad = super().value_and_grad(alpha_z, nfs)
            return (value * 0.95, grad * 0.95) if nfs == 195 else (value, grad)

    r = optimize(Dip(), budget=15, seed=0)
    assert r.nfs == 195 and r.epsilon == pytest.approx(0.95 * (1 + 50 / 195), rel=1e-6)
    assert r.polish.nfs == 195 and r.polish.epsilon_before > r.epsilon
    off = optimize(Dip(), budget=15, seed=0, polish=False)  # the search alone misses it
    assert off.nfs != 195
