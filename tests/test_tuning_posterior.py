"""The batched GP posterior and log EI agree with BoTorch's own (toolbox.tuning.posterior)."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from botorch.acquisition import LogExpectedImprovement

from toolbox.tuning.exceptions import TuningError
from toolbox.tuning.gp import Surrogate, gp_target
from toolbox.tuning.posterior import BatchedPosterior, log_h
from toolbox.tuning.space import SearchSpace


@pytest.fixture(scope="module")
def model_and_best() -> tuple[object, float]:
    space = SearchSpace()
    rng = np.random.default_rng(3)
    alpha = np.exp(rng.uniform(np.log(0.01), np.log(50.0), 20))
    nfs = rng.integers(2, 201, 20)
    eps = (np.log(alpha) - 1.0) ** 2 + 50.0 / nfs + 1.0
    y, best = gp_target(eps)
    return Surrogate(refit_every=1, seed=0).model(space.to_unit(alpha, nfs), y), best


def test_mean_and_sigma_match_the_botorch_posterior(model_and_best) -> None:
    model, _ = model_and_best
    x = torch.rand(300, 2, dtype=torch.float64, generator=torch.Generator().manual_seed(0))
    mean, sigma = BatchedPosterior.from_model(model).mean_and_sigma(x.numpy())
    mean, sigma = torch.from_numpy(mean), torch.from_numpy(sigma)
    post = model.posterior(x.unsqueeze(-2))  # one-point posteriors, as LogEI asks
    torch.testing.assert_close(mean, post.mean.reshape(-1), rtol=0, atol=1e-9)
    torch.testing.assert_close(sigma, post.variance.reshape(-1).sqrt(), rtol=1e-7, atol=1e-10)


def test_log_ei_matches_botorch_on_a_grid(model_and_best) -> None:
    model, best = model_and_best
    grid = torch.stack(
        torch.meshgrid(*(torch.linspace(0, 1, 25, dtype=torch.float64),) * 2, indexing="xy"), -1
    )  # (25, 25, 2): the shape maximize_acquisition gives
    ours = torch.from_numpy(BatchedPosterior.from_model(model).log_expected_improvement(grid, best))
    # best_f as a float64 tensor: LogExpectedImprovement(best_f=<float>) rounds it to float32
    acq = LogExpectedImprovement(model, best_f=torch.tensor(best, dtype=torch.float64))
    with torch.no_grad():
        theirs = acq(grid.reshape(-1, 1, 2)).reshape(25, 25)
    assert ours.shape == (25, 25)
    # relative: log EI reaches -2e6 far from the data, where the two summation orders differ by
    # about 1e-8 relative (0.02 absolute); near the maximum, where candidates are chosen, 1e-9
    torch.testing.assert_close(ours, theirs, rtol=1e-7, atol=1e-9)
    top = theirs > theirs.max() - 10.0
    torch.testing.assert_close(ours[top], theirs[top], rtol=0, atol=1e-9)


def test_a_model_with_a_transform_is_refused() -> None:
    from botorch.models import SingleTaskGP
    from botorch.models.transforms import Standardize

    x = torch.rand(5, 2, dtype=torch.float64)
    gp = SingleTaskGP(x, x.sum(-1, keepdim=True), outcome_transform=Standardize(1))
    with pytest.raises(TuningError, match="transforms"):
        BatchedPosterior.from_model(gp)


def test_the_surrogate_posterior_between_refits_is_the_model_with_the_new_data() -> None:
    """Between refits the NumPy posterior uses the last fit's hyperparameters on all the data."""
    space = SearchSpace()
    rng = np.random.default_rng(5)
    alpha = np.exp(rng.uniform(np.log(0.01), np.log(50.0), 12))
    nfs = rng.integers(2, 201, 12)
    x, (y, _) = space.to_unit(alpha, nfs), gp_target(np.log(alpha) ** 2 + 30.0 / nfs + 1.0)
    surrogate = Surrogate(refit_every=4, seed=0)
    surrogate.posterior(x[:10], y[:10])  # fits
    reused = surrogate.posterior(x, y)  # 2 more points: no refit
    assert surrogate.n_fits == 1
    reference = Surrogate(refit_every=4, seed=0)
    reference.model(x[:10], y[:10])
    model = reference.model(x, y)  # the old route: a BoTorch model with the stored state
    assert reference.n_fits == 1
    grid = np.random.default_rng(0).random((200, 2))
    post = model.posterior(torch.from_numpy(grid).unsqueeze(-2))
    mean, sigma = reused.mean_and_sigma(grid)
    np.testing.assert_allclose(mean, post.mean.detach().reshape(-1).numpy(), rtol=0, atol=1e-9)
    np.testing.assert_allclose(
        sigma, post.variance.detach().reshape(-1).sqrt().numpy(), rtol=1e-7, atol=1e-10
    )


def test_log_h_is_botorchs_log_ei_helper_over_the_whole_range() -> None:
    from botorch.acquisition.analytic import _log_ei_helper

    z = np.concatenate(
        [
            -np.logspace(-8, 12, 400),
            np.linspace(-40.0, 40.0, 801),
            np.logspace(-8, 3, 200),
            [-1.0, -1e6, 0.0],
        ]
    )
    theirs = _log_ei_helper(torch.from_numpy(z)).numpy()
    assert np.all(np.isfinite(theirs))
    np.testing.assert_allclose(log_h(z), theirs, rtol=1e-12, atol=1e-12)


def test_the_grid_posterior_is_the_pointwise_one(model_and_best) -> None:
    model, best = model_and_best
    posterior = BatchedPosterior.from_model(model)
    x_alpha, x_nfs = np.linspace(0.0, 1.0, 7), np.linspace(0.0, 1.0, 5) ** 2
    grid = np.stack(np.meshgrid(x_alpha, x_nfs, indexing="xy"), axis=-1)  # (5, 7, 2)
    mean, sigma = posterior.grid_mean_and_sigma(x_alpha, x_nfs)
    point_mean, point_sigma = posterior.mean_and_sigma(grid)
    assert mean.shape == (5, 7)
    np.testing.assert_allclose(mean, point_mean, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sigma, point_sigma, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(
        posterior.grid_log_expected_improvement(best, x_alpha, x_nfs),
        posterior.log_expected_improvement(grid, best),
        rtol=1e-9,
        atol=1e-9,
    )
    with pytest.raises(TuningError, match="one axis per input"):
        posterior.grid_mean_and_sigma(x_alpha)
