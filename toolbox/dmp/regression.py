r"""Closed-form, vectorised weight learning: a forcing term :math:`f(t) \approx \xi(t) \bar w(t)`.

Here :math:`\bar w(t) = \sum_i \psi_i w_i / \sum_i \psi_i` and :math:`\xi(t)` is the scaling of the
forcing term (``s (g - y0)`` for a discrete DMP, ``r`` for a rhythmic one).

``"lwr"``, locally weighted regression (the paper's ref. [17], as in Ijspeert et al. 2013): one
weighted least-squares problem per basis function,

.. math:: w_i = \frac{\sum_t \psi_i(t)\, \xi(t)\, f(t)}{\sum_t \psi_i(t)\, \xi(t)^2}.

``"ridge"``, global regularised least squares on the normalised features
:math:`\Phi_{ti} = \xi(t) \psi_i(t) / \sum_j \psi_j(t)`:

.. math:: w = (\Phi^T \Phi + \lambda I)^{-1} \Phi^T f, \qquad
   \lambda = \rho\, \mathrm{tr}(\Phi^T \Phi) / n,

with the relative regularisation :math:`\rho` = :data:`RIDGE` unless given.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy import linalg, sparse

from ..exceptions import InvalidParameterError
from .basis import BandedBasis

__all__ = ["REGRESSIONS", "RIDGE", "check_regression", "fit_weights"]

#: The accepted values of ``regression``.
REGRESSIONS = ("lwr", "ridge")
#: Default relative regularisation of ``"ridge"``.
RIDGE = 1e-8
_TINY = 1e-300


def check_regression(regression: str) -> str:
    """Validate a ``regression`` argument.

    Raises:
        InvalidParameterError: not one of :data:`REGRESSIONS`.
    """
    if regression not in REGRESSIONS:
        raise InvalidParameterError(
            f"regression must be one of {list(REGRESSIONS)}, got {regression!r}"
        )
    return regression


def fit_weights(
    basis: BandedBasis,
    xi: NDArray[np.float64],
    target: NDArray[np.float64],
    *,
    regression: str = "lwr",
    ridge: float = RIDGE,
) -> NDArray[np.float64]:
    """Weights w, shape (n,) or (n, K): ``xi * normalized_forcing(basis, w)`` fits ``target``.

    Args:
        basis: basis values at the T samples.
        xi: scaling of the forcing term at each sample, shape (T,).
        target: forcing term to fit, shape (T,) or (T, K) (K targets share one factorisation).
        regression: ``"lwr"`` or ``"ridge"``.
        ridge: relative regularisation of ``"ridge"``.
    """
    cols, vals, n = basis.cols.ravel(), basis.values, basis.n
    target2 = target.reshape(target.shape[0], -1)
    if regression == "lwr":
        den = np.bincount(cols, (vals * (xi**2)[:, None]).ravel(), minlength=n)
        rows = vals * xi[:, None]
        num = np.stack(
            [np.bincount(cols, (rows * col[:, None]).ravel(), minlength=n) for col in target2.T],
            axis=1,
        )
        w = num / np.maximum(den, _TINY)[:, None]
    else:
        feats = vals * (xi / vals.sum(axis=1))[:, None]
        t_idx = np.repeat(np.arange(vals.shape[0]), vals.shape[1])
        phi = sparse.csr_matrix((feats.ravel(), (t_idx, cols)), shape=(vals.shape[0], n))
        gram = (phi.T @ phi).toarray()
        lam = ridge * max(float(np.trace(gram)) / n, _TINY)
        rhs = np.asarray(phi.T @ target2)
        w = linalg.solve(gram + lam * np.eye(n), rhs, assume_a="pos")
    return w.reshape((n, *target.shape[1:]))
