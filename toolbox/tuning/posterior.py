r"""The GP's log expected improvement at many points in one batched call.

BoTorch's ``LogExpectedImprovement`` evaluates the posterior of a batch ``b x 1 x 2`` as ``b``
separate one-point posteriors (GPyTorch broadcasts the prediction over the batch); asking for the
whole grid as one ``N x 2`` posterior forms the ``N x N`` covariance instead. For the search's
grid of every nfs times 33 alpha_z (6,567 points on the paper's bounds) both cost 20 ms to 1 s
per acquisition maximisation. The marginal posterior of an exact GP needs neither:

.. math::

    \mu(x) = m + k(x, X) K^{-1} (y - m), \qquad
    \sigma^2(x) = k(x, x) - \lVert L^{-1} k(X, x) \rVert^2, \qquad K = k(X, X) + \Sigma = L L^T,

with the model's own kernel (its fitted hyperparameters, through GPyTorch), constant mean and
fixed observation noise :math:`\Sigma`. :class:`BatchedPosterior` factors :math:`K` once per model
and then evaluates :math:`\mu, \sigma` for any number of points with one kernel matrix and one
triangular solve (about 4 ms for the whole grid); the log EI is BoTorch's own
(``_log_ei_helper``, the numerically safe form of ``LogExpectedImprovement``).
``tests/test_tuning_posterior.py`` checks it against ``model.posterior`` and
``LogExpectedImprovement`` to 1e-9.
"""

from __future__ import annotations

import torch
from botorch.acquisition.analytic import _log_ei_helper
from botorch.models import SingleTaskGP

from .exceptions import TuningError

__all__ = ["BatchedPosterior"]

#: smallest posterior variance used (standardised units): keeps log sigma finite at data points
MIN_VARIANCE = 1e-12


class BatchedPosterior:
    """The marginal posterior of a fitted exact GP, factored once, evaluated in batches.

    Args:
        model: a ``SingleTaskGP`` in eval mode with fixed observation noise, a constant mean and
            neither input nor outcome transform (as :class:`toolbox.tuning.gp.Surrogate` makes).

    Raises:
        TuningError: the model has an input or outcome transform (not modelled here).
    """

    def __init__(self, model: SingleTaskGP) -> None:
        if getattr(model, "input_transform", None) is not None or (
            getattr(model, "outcome_transform", None) is not None
        ):
            raise TuningError("BatchedPosterior supports models without input/outcome transforms")
        self.model = model
        with torch.no_grad():
            train_x = model.train_inputs[0]
            self._train_x = train_x
            self._mean = model.mean_module(train_x[:1]).reshape(())
            noise = model.likelihood.noise.reshape(-1).expand(train_x.shape[0])
            gram = model.covar_module(train_x).to_dense() + torch.diag(noise)
            self._chol = torch.linalg.cholesky(gram)
            resid = (model.train_targets - self._mean).unsqueeze(-1)
            self._weights = torch.cholesky_solve(resid, self._chol).squeeze(-1)

    def mean_and_sigma(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Posterior mean and standard deviation (no observation noise) at ``x``.

        Args:
            x: points in the unit square, shape (..., 2).

        Returns:
            ``(mean, sigma)``, each of shape ``x.shape[:-1]``, in the model's (standardised) units.
        """
        flat = x.reshape(-1, x.shape[-1])
        with torch.no_grad():
            cross = self.model.covar_module(flat, self._train_x).to_dense()  # (N, n)
            mean = self._mean + cross @ self._weights
            prior = self.model.covar_module(flat, flat, diag=True)
            v = torch.linalg.solve_triangular(self._chol, cross.T, upper=False)  # (n, N)
            var = (prior - (v * v).sum(dim=0)).clamp_min(MIN_VARIANCE)
        shape = x.shape[:-1]
        return mean.reshape(shape), var.sqrt().reshape(shape)

    def log_expected_improvement(self, x: torch.Tensor, best_f: float) -> torch.Tensor:
        """Analytic log EI over ``best_f`` (maximisation) at ``x`` (..., 2); shape ``x.shape[:-1]``.

        The same value as BoTorch's ``LogExpectedImprovement(model, best_f)(x[..., None, :])``.
        """
        mean, sigma = self.mean_and_sigma(x)
        with torch.no_grad():
            return _log_ei_helper((mean - best_f) / sigma) + sigma.log()
