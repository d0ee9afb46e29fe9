"""The Gaussian-process surrogate of -log(epsilon) over the unit square of :mod:`.space`.

A BoTorch ``SingleTaskGP`` (BoTorch 0.18's default: an RBF kernel with one lengthscale per input
and the dimension-scaled log-normal lengthscale prior; a fixed, tiny observation noise, since
epsilon is deterministic) on inputs already normalised to ``[0, 1]^2`` and a target we
standardise ourselves:
``-log(epsilon)``, so that the GP models orders of magnitude and BoTorch maximises. Failed
evaluations (``epsilon = inf``) enter as the worst finite value seen.

Hyperparameters are fitted by maximum marginal likelihood (``fit_gpytorch_mll``). Refitting at
every step dominates the cost of a search, so :class:`Surrogate` refits on a schedule and, between
refits, reuses the last hyperparameters with the new data (the usual warm start; safe because one
more point barely moves the marginal-likelihood optimum).
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np
import torch
from botorch.exceptions.errors import ModelFittingError
from botorch.exceptions.warnings import InputDataWarning
from botorch.fit import fit_gpytorch_mll
from botorch.models import SingleTaskGP
from gpytorch.mlls import ExactMarginalLogLikelihood
from numpy.typing import NDArray

from .posterior import BatchedPosterior, GPHyperparameters

__all__ = ["Surrogate", "gp_target"]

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


class Surrogate:
    """Fits the GP to the data it is given, refitting hyperparameters every ``refit_every`` points.

    Args:
        refit_every: a full hyperparameter fit when at least this many points were added since
            the last one (1: always refit).
        seed: seeds the (rare) random restarts of the hyperparameter fit.
    """

    def __init__(self, *, refit_every: int, seed: int) -> None:
        self.refit_every = max(1, int(refit_every))
        self.seed = int(seed)
        self._state: dict[str, Any] | None = None
        self._hyper: GPHyperparameters | None = None
        self._n_at_fit = -math.inf
        self.n_fits = 0

    def due(self, n: int) -> bool:
        """Whether a surrogate of ``n`` points refits the hyperparameters."""
        return self._state is None or n - self._n_at_fit >= self.refit_every

    def posterior(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> BatchedPosterior:
        """The GP's posterior on ``x`` (n, 2) and ``y`` (n,), with the current hyperparameters.

        A BoTorch model is built (and its hyperparameters fitted) only when a refit is due;
        between refits the last hyperparameters are used with the new data, in NumPy.
        """
        if self._hyper is None or self.due(len(y)):
            self.model(x, y)
        assert self._hyper is not None
        return BatchedPosterior(x, y, self._hyper)

    def model(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> SingleTaskGP:
        """The GP on inputs ``x`` (n, 2) in the unit square and standardised targets ``y`` (n,)."""
        train_x = torch.as_tensor(x, dtype=DTYPE)
        train_y = torch.as_tensor(y, dtype=DTYPE).unsqueeze(-1)
        noise = torch.full_like(train_y, NOISE)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", InputDataWarning)
            gp = SingleTaskGP(train_x, train_y, train_Yvar=noise, outcome_transform=None)
        refit = self.due(len(y))
        if self._state is not None:
            gp.load_state_dict(self._state)  # warm start (and the whole state between refits)
        if refit:
            mll = ExactMarginalLogLikelihood(gp.likelihood, gp)
            torch.manual_seed(self.seed + len(y))
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # fit retries are handled by BoTorch; stay silent
                try:
                    fit_gpytorch_mll(
                        mll,
                        optimizer_kwargs={
                            "options": {"maxiter": FIT_MAXITER, "ftol": FIT_FTOL, "gtol": FIT_GTOL}
                        },
                        warning_handler=lambda _w: True,  # an early stop is not a failure
                    )
                except ModelFittingError:
                    pass  # keep the warm-start (or default) hyperparameters
            self._n_at_fit = len(y)
            self.n_fits += 1
            self._state = {k: v.detach().clone() for k, v in gp.state_dict().items()}
        gp.eval()
        self._hyper = GPHyperparameters.of(gp)
        return gp
