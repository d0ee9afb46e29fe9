"""The Gaussian-process surrogate of -log(epsilon) over the unit square of :mod:`.space`.

The model is BoTorch's ``SingleTaskGP`` (BoTorch 0.18's default: an RBF kernel with one lengthscale
per input and the dimension-scaled log-normal lengthscale prior; a fixed, tiny observation noise,
since epsilon is deterministic) on inputs already normalised to ``[0, 1]^2`` and a target we
standardise ourselves: ``-log(epsilon)``, so that the GP models orders of magnitude and BoTorch
maximises. Failed evaluations (``epsilon = inf``) enter as the worst finite value seen.

Hyperparameters (two lengthscales and the constant mean) are fitted by maximum a posteriori
marginal likelihood: the objective ``fit_gpytorch_mll`` minimises for this model (the exact
marginal log likelihood plus the lengthscale prior, per point), with the prior, its bound and the
starting values read from a BoTorch model, and minimised by the same L-BFGS-B. The objective and
its gradient are evaluated here in float64 NumPy (:class:`MarginalLikelihood`): GPyTorch's
autograd through lazy tensors cost about 5 ms per evaluation of a 30-point GP, where the
arithmetic takes 0.1 ms. ``tests/test_tuning_gp.py`` checks value and gradient against GPyTorch's
``ExactMarginalLogLikelihood`` and the fitted hyperparameters against ``fit_gpytorch_mll``.

Refitting at every step is not needed, so :class:`Surrogate` refits on a schedule and, between
refits, reuses the last hyperparameters with the new data (the usual warm start; safe because one
more point barely moves the marginal-likelihood optimum).
"""

from __future__ import annotations

import math
import warnings
from typing import NamedTuple

import numpy as np
import scipy.linalg
import scipy.optimize
import torch
from botorch.exceptions.warnings import InputDataWarning
from botorch.models import SingleTaskGP
from numpy.typing import NDArray

from .exceptions import TuningError
from .posterior import BatchedPosterior, GPHyperparameters

__all__ = [
    "LengthscalePrior",
    "MarginalLikelihood",
    "Surrogate",
    "botorch_model",
    "fit_hyperparameters",
    "gp_target",
]

DTYPE = torch.float64

#: fixed observation noise variance, in standardised units: epsilon is deterministic, so the GP
#: interpolates (a learned noise level lets log EI re-sample the incumbent's neighbourhood)
NOISE = 1e-6

#: L-BFGS-B iterations of a hyperparameter fit (warm-started fits converge in a few)
FIT_MAXITER = 60

#: L-BFGS-B stopping tolerances of a fit: relative change of the (per-point) marginal likelihood
#: and projected gradient. scipy's defaults (2.2e-9, 1e-5) polish three hyperparameters (two
#: lengthscales and the mean) to digits the acquisition never sees; these stop a warm-started fit
#: after a few iterations (see docs/benchmarks/tuning.rst for what each setting cost and found)
FIT_FTOL = 1e-6
FIT_GTOL = 1e-4

#: jitter added to the diagonal when a Cholesky factorisation fails (as GPyTorch retries)
_JITTERS = (0.0, 1e-8, 1e-7, 1e-6)


def gp_target(epsilon: NDArray[np.float64]) -> tuple[NDArray[np.float64], float]:
    """Standardised ``-log(epsilon)``, shape (n,), and the best (largest) standardised value.

    Non-finite epsilon takes the worst finite value; zero is floored at 1e-12 of the largest.
    """
    eps = np.asarray(epsilon, dtype=float)
    finite = np.isfinite(eps)
    worst = float(eps[finite].max())
    floor = max(worst * 1e-12, np.finfo(float).tiny)
    y = -np.log(np.maximum(np.where(finite, eps, worst), floor))
    std = float(y.std(ddof=1)) if len(y) > 1 else 0.0
    y = (y - y.mean()) / (std if std > 1e-12 else 1.0)
    return y, float(y.max())


def botorch_model(
    x: NDArray[np.float64], y: NDArray[np.float64], hyper: GPHyperparameters | None = None
) -> SingleTaskGP:
    """BoTorch's ``SingleTaskGP`` on ``x`` (n, d) and ``y`` (n,) with the search's fixed noise.

    Args:
        x: inputs in the unit square, shape (n, d).
        y: standardised targets, shape (n,).
        hyper: hyperparameters to load; ``None`` keeps BoTorch's initial values.

    Returns:
        The model, in eval mode.
    """
    train_x = torch.as_tensor(x, dtype=DTYPE)
    train_y = torch.as_tensor(y, dtype=DTYPE).unsqueeze(-1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InputDataWarning)
        gp = SingleTaskGP(
            train_x, train_y, train_Yvar=torch.full_like(train_y, NOISE), outcome_transform=None
        )
    if hyper is not None:
        with torch.no_grad():
            gp.covar_module.lengthscale = torch.as_tensor(hyper.lengthscale, dtype=DTYPE)
            gp.mean_module.constant.fill_(hyper.mean)
    return gp.eval()


class LengthscalePrior(NamedTuple):
    """The lengthscale prior and bound of BoTorch's ``SingleTaskGP``, and its starting values.

    Attributes:
        loc: location of the log-normal prior of each lengthscale.
        scale: scale of the log-normal prior.
        lower: the lengthscales' lower bound.
        start: BoTorch's initial hyperparameters (the prior's mode, mean 0).
    """

    loc: float
    scale: float
    lower: float
    start: GPHyperparameters

    @classmethod
    def of(cls, model: SingleTaskGP) -> LengthscalePrior:
        """Read from a model (its initial values).

        Raises:
            TuningError: the model's lengthscale is transformed or its prior is not log-normal
                (a BoTorch release other than the one this was written for).
        """
        kernel = model.covar_module
        prior = getattr(kernel, "lengthscale_prior", None)
        constraint = kernel.raw_lengthscale_constraint
        if prior is None or not hasattr(prior, "loc") or constraint.enforced:
            raise TuningError(
                "the GP's lengthscale prior is not BoTorch 0.18's untransformed log-normal one; "
                "this BoTorch release is not supported by toolbox.tuning.gp"
            )
        return cls(
            float(prior.loc),
            float(prior.scale),
            float(constraint.lower_bound.reshape(-1)[0]),
            GPHyperparameters.of(model),
        )


class MarginalLikelihood:
    """The loss ``fit_gpytorch_mll`` minimises, with its gradient, in float64 NumPy.

    ``-(log N(y | m, K) + sum_j log p(l_j)) / n`` with ``K = k(X, X) + noise I``, the RBF kernel
    ``k = exp(-0.5 sum_j (x_j - x'_j)^2 / l_j^2)`` and the log-normal prior ``p`` of each
    lengthscale ``l_j``: GPyTorch's ``ExactMarginalLogLikelihood``, negated.

    Args:
        x: inputs, shape (n, d). y: targets, shape (n,).
        noise: the fixed observation noise variance.
        prior: the lengthscale prior.
    """

    def __init__(
        self, x: NDArray[np.float64], y: NDArray[np.float64], noise: float, prior: LengthscalePrior
    ) -> None:
        x = np.asarray(x, dtype=np.float64)
        self.y = np.asarray(y, dtype=np.float64)
        self.noise = float(noise)
        self.prior = prior
        self._sq = (x[:, None, :] - x[None, :, :]) ** 2  # (n, n, d)

    def __call__(self, theta: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        """Loss and gradient at ``theta = (l_1, ..., l_d, mean)``, shape (d + 1,)."""
        n, d = len(self.y), self._sq.shape[-1]
        ls, mean = theta[:d], float(theta[d])
        scaled = self._sq / (ls * ls)  # (n, n, d)
        kf = np.exp(-0.5 * scaled.sum(axis=-1))
        chol = _cholesky(kf, self.noise)
        resid = self.y - mean
        inv = scipy.linalg.cho_solve((chol, True), np.eye(n), check_finite=False)
        alpha = inv @ resid
        log_lik = (
            -0.5 * float(resid @ alpha)
            - float(np.log(np.diag(chol)).sum())
            - 0.5 * n * math.log(2 * math.pi)
        )
        w = (np.outer(alpha, alpha) - inv) * kf  # (n, n)
        d_lik_d_ls = 0.5 * np.einsum("ab,abj->j", w, scaled) / ls  # dK/dl_j = k * sq_j / l_j^3
        d_lik_d_mean = float(alpha.sum())
        p = self.prior
        log_ls = np.log(ls)
        log_prior = float(
            np.sum(
                -log_ls
                - math.log(p.scale)
                - 0.5 * math.log(2 * math.pi)
                - (log_ls - p.loc) ** 2 / (2 * p.scale**2)
            )
        )
        d_prior = (-1.0 - (log_ls - p.loc) / p.scale**2) / ls
        grad = -np.concatenate([d_lik_d_ls + d_prior, [d_lik_d_mean]]) / n
        return -(log_lik + log_prior) / n, grad


def _cholesky(kf: NDArray[np.float64], noise: float) -> NDArray[np.float64]:
    for jitter in _JITTERS:
        gram = kf.copy()
        gram[np.diag_indices_from(gram)] += noise + jitter
        try:
            return scipy.linalg.cholesky(gram, lower=True)
        except np.linalg.LinAlgError:
            continue
    raise np.linalg.LinAlgError("the GP's covariance is not positive definite")


def fit_hyperparameters(
    x: NDArray[np.float64],
    y: NDArray[np.float64],
    prior: LengthscalePrior,
    start: GPHyperparameters,
    *,
    noise: float = NOISE,
) -> GPHyperparameters:
    """Maximum a posteriori hyperparameters by L-BFGS-B from ``start`` (as ``fit_gpytorch_mll``).

    Args:
        x: inputs in the unit square, shape (n, d).
        y: standardised targets, shape (n,).
        prior: the lengthscale prior and bound.
        start: the starting hyperparameters (the last fit's: a warm start).
        noise: the fixed observation noise variance.

    Returns:
        The fitted hyperparameters; ``start`` if the fit failed (a non-finite loss).
    """
    loss = MarginalLikelihood(x, y, noise, prior)
    d = np.asarray(x).shape[1]
    theta0 = np.concatenate([np.maximum(start.lengthscale, prior.lower), [start.mean]])
    bounds = [(prior.lower, None)] * d + [(None, None)]
    try:
        res = scipy.optimize.minimize(
            loss,
            theta0,
            jac=True,
            method="L-BFGS-B",
            bounds=bounds,
            options={"maxiter": FIT_MAXITER, "ftol": FIT_FTOL, "gtol": FIT_GTOL},
        )
    except np.linalg.LinAlgError:
        return start
    if not np.all(np.isfinite(res.x)) or not np.isfinite(res.fun):
        return start
    return GPHyperparameters(res.x[:d].copy(), float(res.x[d]), noise)


class Surrogate:
    """Fits the GP to the data it is given, refitting hyperparameters every ``refit_every`` points.

    Args:
        refit_every: a full hyperparameter fit when at least this many points were added since
            the last one (1: always refit).
        seed: kept for the search's signature; the fit is deterministic (no random restarts).
    """

    def __init__(self, *, refit_every: int, seed: int) -> None:
        self.refit_every = max(1, int(refit_every))
        self.seed = int(seed)
        self._prior: LengthscalePrior | None = None
        self._hyper: GPHyperparameters | None = None
        self._n_at_fit = -math.inf
        self.n_fits = 0

    def due(self, n: int) -> bool:
        """Whether a surrogate of ``n`` points refits the hyperparameters."""
        return self._hyper is None or n - self._n_at_fit >= self.refit_every

    @property
    def hyperparameters(self) -> GPHyperparameters | None:
        """The last fitted hyperparameters (``None`` before the first fit)."""
        return self._hyper

    def posterior(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> BatchedPosterior:
        """The GP's posterior on ``x`` (n, 2) and ``y`` (n,), refitting when due.

        Between refits the last hyperparameters are used with the new data.
        """
        if self.due(len(y)):
            if self._prior is None:
                self._prior = LengthscalePrior.of(botorch_model(x, y))
            start = self._prior.start if self._hyper is None else self._hyper
            self._hyper = fit_hyperparameters(x, y, self._prior, start)
            self._n_at_fit = len(y)
            self.n_fits += 1
        assert self._hyper is not None
        return BatchedPosterior(x, y, self._hyper)

    def model(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> SingleTaskGP:
        """BoTorch's model on ``x`` and ``y`` with the hyperparameters :meth:`posterior` uses."""
        self.posterior(x, y)
        return botorch_model(x, y, self._hyper)
