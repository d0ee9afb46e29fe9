"""The NumPy marginal likelihood and fit are GPyTorch's and BoTorch's (toolbox.tuning.gp)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import torch
from botorch.fit import fit_gpytorch_mll
from gpytorch.mlls import ExactMarginalLogLikelihood

from toolbox.tuning.gp import (
    NOISE,
    LengthscalePrior,
    MarginalLikelihood,
    Surrogate,
    botorch_model,
    fit_hyperparameters,
    gp_target,
)
from toolbox.tuning.posterior import GPHyperparameters
from toolbox.tuning.space import SearchSpace


def _data(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    space = SearchSpace()
    rng = np.random.default_rng(seed)
    alpha = np.exp(rng.uniform(np.log(0.01), np.log(50.0), n))
    nfs = rng.integers(2, 201, n)
    eps = (np.log(alpha) - 1.0) ** 2 + 50.0 / nfs + 1.0
    return space.to_unit(alpha, nfs), gp_target(eps)[0]


def _gpytorch_loss(x: np.ndarray, y: np.ndarray, theta: np.ndarray) -> tuple[float, np.ndarray]:
    gp = botorch_model(x, y, GPHyperparameters(theta[:2], float(theta[2]), NOISE)).train()
    mll = ExactMarginalLogLikelihood(gp.likelihood, gp)
    loss = -mll(gp(*gp.train_inputs), gp.train_targets)
    loss.backward()
    grad = [*gp.covar_module.raw_lengthscale.grad.reshape(-1), gp.mean_module.constant.grad]
    return loss.item(), np.array([float(g) for g in grad])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_loss_and_its_gradient_are_gpytorchs(seed: int) -> None:
    x, y = _data(25, seed)
    prior = LengthscalePrior.of(botorch_model(x, y))
    theta = np.array([0.05 + 0.4 * seed, 0.7, 0.3 - 0.2 * seed])
    ours, grad = MarginalLikelihood(x, y, NOISE, prior)(theta)
    theirs, their_grad = _gpytorch_loss(x, y, theta)
    # GPyTorch evaluates the log-normal prior in float32 (its parameters are float32 buffers):
    # about 1e-7 of the loss; the likelihood itself agrees to 1e-10
    assert ours == pytest.approx(theirs, rel=1e-6)
    np.testing.assert_allclose(grad, their_grad, rtol=1e-5, atol=1e-7)


def test_the_fit_finds_what_fit_gpytorch_mll_finds() -> None:
    x, y = _data(30, 4)
    gp = botorch_model(x, y).train()
    prior = LengthscalePrior.of(gp)
    ours = fit_hyperparameters(x, y, prior, prior.start)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fit_gpytorch_mll(
            ExactMarginalLogLikelihood(gp.likelihood, gp),
            optimizer_kwargs={"options": {"maxiter": 200, "ftol": 1e-12, "gtol": 1e-9}},
        )
    theirs = GPHyperparameters.of(gp.eval())
    loss = MarginalLikelihood(x, y, NOISE, prior)
    ours_loss = loss(np.r_[ours.lengthscale, ours.mean])[0]
    theirs_loss = loss(np.r_[theirs.lengthscale, theirs.mean])[0]
    # the fit stops at ftol 1e-6 (relative), BoTorch's reference here runs to convergence
    assert ours_loss == pytest.approx(theirs_loss, rel=1e-5)
    np.testing.assert_allclose(ours.lengthscale, theirs.lengthscale, rtol=0.02)
    assert ours.mean == pytest.approx(theirs.mean, abs=0.02)
    start_loss = loss(np.r_[prior.start.lengthscale, prior.start.mean])[0]
    assert ours_loss < start_loss - 1e-3  # the fit moved


def test_the_surrogate_refits_on_its_schedule_only() -> None:
    x, y = _data(20, 5)
    surrogate = Surrogate(refit_every=4, seed=0)
    for n in range(10, 21):
        surrogate.posterior(x[:n], y[:n])
    assert surrogate.n_fits == 3  # at 10, 14 and 18 points
    assert surrogate.hyperparameters is not None
    with torch.no_grad():
        model = surrogate.model(x, y)  # 20 points: no refit
    assert surrogate.n_fits == 3
    np.testing.assert_allclose(
        model.covar_module.lengthscale.detach().reshape(-1).numpy(),
        surrogate.hyperparameters.lengthscale,
    )
