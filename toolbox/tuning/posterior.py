r"""The GP's log expected improvement at many points in one batched call, in float64 NumPy.

BoTorch's ``LogExpectedImprovement`` evaluates the posterior of a batch ``b x 1 x 2`` as ``b``
separate one-point posteriors (GPyTorch broadcasts the prediction over the batch); asking for the
whole grid as one ``N x 2`` posterior forms the ``N x N`` covariance instead. For the search's
grid of every nfs times 33 alpha_z (6,567 points on the paper's bounds) both cost 20 ms to 1 s
per acquisition maximisation. The marginal posterior of an exact GP needs neither:

.. math::

    \mu(x) = m + k(x, X) K^{-1} (y - m), \qquad
    \sigma^2(x) = k(x, x) - \lVert L^{-1} k(X, x) \rVert^2, \qquad K = k(X, X) + \Sigma = L L^T,

with the fitted hyperparameters (:class:`GPHyperparameters`: the RBF lengthscales of BoTorch's
``SingleTaskGP``, its constant mean and the fixed observation noise :math:`\Sigma`).
:class:`BatchedPosterior` factors :math:`K` once and then evaluates :math:`\mu, \sigma` for any
number of points with one kernel matrix and two matrix products, in NumPy: the kernel of a
30-point GP on the whole grid is a few hundred thousand numbers, where GPyTorch's dispatch on
such small tensors cost more than the arithmetic. The log EI is BoTorch's numerically safe form
(``botorch.acquisition.analytic._log_ei_helper``, the formula of ``LogExpectedImprovement``)
written with SciPy's ``erfc`` and ``erfcx`` (:func:`log_h`; torch's dispatch on the search's
small batches cost more than the formula). ``tests/test_tuning_posterior.py`` checks
:func:`log_h` against BoTorch's helper and the log EI against ``model.posterior`` and
``LogExpectedImprovement`` to 1e-9.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import scipy.linalg
import scipy.special
import torch
from botorch.models import SingleTaskGP
from gpytorch.kernels import RBFKernel
from numpy.typing import ArrayLike, NDArray

from .exceptions import TuningError

__all__ = ["BatchedPosterior", "GPHyperparameters", "log_h"]

#: smallest posterior variance used (standardised units): keeps log sigma finite at data points
MIN_VARIANCE = 1e-12

_LOG_SQRT_2PI = 0.5 * math.log(2.0 * math.pi)
_LOG_SQRT_PI_DIV_2 = 0.5 * math.log(math.pi / 2.0)
_INV_SQRT_2PI = 1.0 / math.sqrt(2.0 * math.pi)
#: below this z the last factor of log h is its leading order (BoTorch's float64 branch point)
_NEG_INV_SQRT_EPS = -1e6


def log_h(z: NDArray[np.float64]) -> NDArray[np.float64]:
    """``log(phi(z) + z Phi(z))``, accurate for any float64 z: log EI is ``log_h(z) + log sigma``.

    BoTorch's ``_log_ei_helper``, in NumPy: for ``z > -1`` the direct form; below, ``log phi(z) +
    log(1 - exp(w))`` with ``w = log(|z| Phi(z) / phi(z))`` from the scaled complementary error
    function, and the leading order ``-2 log|z|`` of the last term below -1e6.

    Args:
        z: standardised improvement ``(mean - best_f) / sigma``, any shape.

    Returns:
        ``log h(z)``, the shape of ``z``.
    """
    z = np.asarray(z, dtype=np.float64)
    upper = np.maximum(z, -1.0)
    log_upper = np.log(
        _INV_SQRT_2PI * np.exp(-0.5 * upper * upper)
        + upper * 0.5 * scipy.special.erfc(-upper / math.sqrt(2.0))
    )
    lower = np.minimum(z, -1.0)
    lower_eps = np.maximum(lower, _NEG_INV_SQRT_EPS)
    w = np.log(scipy.special.erfcx(-lower_eps / math.sqrt(2.0)) * np.abs(lower_eps))
    w += _LOG_SQRT_PI_DIV_2
    # log(1 - exp(w)) for w < 0 (Maechler's two branches)
    log1mexp = np.where(w > -math.log(2.0), np.log(-np.expm1(w)), np.log1p(-np.exp(w)))
    tail = np.where(z > _NEG_INV_SQRT_EPS, log1mexp, -2.0 * np.log(np.abs(lower)))
    log_lower = -0.5 * z * z - _LOG_SQRT_2PI + tail
    return np.where(z > -1.0, log_upper, log_lower)


class GPHyperparameters(NamedTuple):
    """The fitted hyperparameters of the search's GP (an RBF kernel of unit output scale).

    Attributes:
        lengthscale: one per input, shape (d,), in unit-square units.
        mean: the constant prior mean, in standardised target units.
        noise: the observation noise variance, in standardised target units squared.
    """

    lengthscale: NDArray[np.float64]
    mean: float
    noise: float

    @classmethod
    def of(cls, model: SingleTaskGP) -> GPHyperparameters:
        """The hyperparameters of a BoTorch ``SingleTaskGP`` as :mod:`.gp` makes it.

        Raises:
            TuningError: the model has an input or outcome transform, or a kernel other than
                BoTorch's RBF (not modelled here).
        """
        if getattr(model, "input_transform", None) is not None or (
            getattr(model, "outcome_transform", None) is not None
        ):
            raise TuningError("BatchedPosterior supports models without input/outcome transforms")
        if not isinstance(model.covar_module, RBFKernel):
            raise TuningError(
                "BatchedPosterior supports an RBF kernel of unit output scale (BoTorch's "
                f"SingleTaskGP default), got {type(model.covar_module).__name__}"
            )
        with torch.no_grad():
            lengthscale = model.covar_module.lengthscale.reshape(-1).double().numpy().copy()
            mean = float(model.mean_module.constant.reshape(()))
            noise = float(model.likelihood.noise.reshape(-1)[0])
        return cls(lengthscale, mean, noise)


class BatchedPosterior:
    """The marginal posterior of an exact RBF GP, factored once, evaluated in batches.

    Args:
        train_x: the inputs, shape (n, d), in the unit square.
        train_y: the standardised targets, shape (n,).
        hyper: the kernel's lengthscales, the constant mean and the noise.
    """

    def __init__(self, train_x: ArrayLike, train_y: ArrayLike, hyper: GPHyperparameters) -> None:
        self._scale = 1.0 / np.asarray(hyper.lengthscale, dtype=np.float64)
        self._x = np.asarray(train_x, dtype=np.float64) * self._scale
        self._mean = float(hyper.mean)
        gram = self._kernel(self._x)
        gram[np.diag_indices_from(gram)] += float(hyper.noise)
        chol = scipy.linalg.cholesky(gram, lower=True)
        resid = np.asarray(train_y, dtype=np.float64) - self._mean
        self._weights = scipy.linalg.cho_solve((chol, True), resid, check_finite=False)
        # L^-T, so that L^-1 k(X, x) for a batch is one matrix product (a solve per batch with
        # thousands of right-hand sides cost ten times as much)
        eye = np.eye(len(chol))
        self._inv_chol_t = scipy.linalg.solve_triangular(
            chol, eye, lower=True, check_finite=False
        ).T

    @classmethod
    def from_model(cls, model: SingleTaskGP) -> BatchedPosterior:
        """The posterior of a BoTorch ``SingleTaskGP`` (see :meth:`GPHyperparameters.of`)."""
        hyper = GPHyperparameters.of(model)
        x = model.train_inputs[0].detach().double().numpy()
        y = model.train_targets.detach().double().numpy()
        return cls(x, y, hyper)

    def _kernel(self, scaled: NDArray[np.float64]) -> NDArray[np.float64]:
        """k(scaled, X) for inputs already divided by the lengthscales: shape (N, n)."""
        sq = (
            (scaled * scaled).sum(axis=1)[:, None]
            + (self._x * self._x).sum(axis=1)[None, :]
            - 2.0 * scaled @ self._x.T
        )
        return np.exp(-0.5 * np.maximum(sq, 0.0))

    def mean_and_sigma(self, x: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Posterior mean and standard deviation (no observation noise) at ``x``.

        Args:
            x: points in the unit square, shape (..., d).

        Returns:
            ``(mean, sigma)``, each of shape ``x.shape[:-1]``, in the model's (standardised) units.
        """
        points = np.asarray(x, dtype=np.float64)
        flat = points.reshape(-1, points.shape[-1]) * self._scale
        mean, sigma = self._from_cross(self._kernel(flat))
        shape = points.shape[:-1]
        return mean.reshape(shape), sigma.reshape(shape)

    def grid_mean_and_sigma(
        self, *axes: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """As :meth:`mean_and_sigma` on the grid of every combination of the ``axes``' values.

        The RBF kernel is a product over inputs, so ``k(x, X)`` on the grid is the product of
        one small kernel matrix per axis (no distance or exponential per grid point).

        Args:
            axes: the grid's values along each input, ``d`` arrays of shapes (N_1,) ... (N_d,).

        Returns:
            ``(mean, sigma)``, each of shape (N_d, ..., N_1): the last axis varies first, as
            ``np.meshgrid(*axes, indexing="xy")`` for two axes.
        """
        if len(axes) != self._x.shape[1]:
            raise TuningError(f"give one axis per input ({self._x.shape[1]}), got {len(axes)}")
        cross: NDArray[np.float64] = np.ones((1, len(self._x)))
        shape: tuple[int, ...] = ()
        for j, values in enumerate(axes):
            scaled = np.asarray(values, dtype=np.float64).reshape(-1) * self._scale[j]
            factor = np.exp(-0.5 * (scaled[:, None] - self._x[None, :, j]) ** 2)  # (N_j, n)
            cross = (factor[:, None, :] * cross[None, :, :]).reshape(-1, len(self._x))
            shape = (len(scaled), *shape)
        mean, sigma = self._from_cross(cross)
        return mean.reshape(shape), sigma.reshape(shape)

    def _from_cross(
        self, cross: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Mean and sigma, shapes (N,), from ``k(x, X)``, shape (N, n)."""
        mean = self._mean + cross @ self._weights
        v = cross @ self._inv_chol_t  # (N, n): rows L^-1 k(X, x)
        var = np.maximum(1.0 - (v * v).sum(axis=1), MIN_VARIANCE)  # k(x, x) = 1 for the RBF
        return mean, np.sqrt(var)

    def log_expected_improvement(self, x: ArrayLike, best_f: float) -> NDArray[np.float64]:
        """Analytic log EI over ``best_f`` (maximisation) at ``x`` (..., d); shape ``x.shape[:-1]``.

        The same value as BoTorch's ``LogExpectedImprovement(model, best_f)(x[..., None, :])``.
        """
        return _log_ei(*self.mean_and_sigma(x), best_f)

    def grid_log_expected_improvement(self, best_f: float, *axes: ArrayLike) -> NDArray[np.float64]:
        """:meth:`log_expected_improvement` on a grid, shaped as :meth:`grid_mean_and_sigma`."""
        return _log_ei(*self.grid_mean_and_sigma(*axes), best_f)


def _log_ei(
    mean: NDArray[np.float64], sigma: NDArray[np.float64], best_f: float
) -> NDArray[np.float64]:
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return log_h((mean - best_f) / sigma) + np.log(sigma)
