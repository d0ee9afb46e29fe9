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

__all__ = ["REGRESSIONS", "RIDGE", "check_regression", "fit_weights", "per_basis_sums"]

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


def per_basis_sums(basis: BandedBasis, x: NDArray[np.float64]) -> NDArray[np.float64]:
    """``sum_t psi_i(t) x(t)`` for each basis function i over its window only.

    The products inside the band are summed run by run (samples that share a band row,
    :class:`~toolbox.dmp.basis.BandedBasis`), then each run's W sums are added to the W basis
    functions of its band row: T * W products and T * W additions per column of ``x``, where a
    dense basis would take T * nfs. The entries outside the band (values below
    :data:`~toolbox.dmp.basis.CUTOFF`) are left out, as everywhere in the numeric path.

    Args:
        basis: basis values at the T samples.
        x: a value per sample, shape (T,), or J of them, shape (J, T).

    Returns:
        Shape (n,), or (n, J).
    """
    values_t, starts = basis.values.T, basis.starts  # (W, T), contiguous per band position
    rows = x.reshape(-1, x.shape[-1])  # (J, T)
    run_cols = basis.band[basis.centre[starts]]  # (R, W): the functions of each run's band row
    out = np.zeros((basis.n, rows.shape[0]))
    per_run = np.empty((rows.shape[0], starts.size))  # (J, R)
    product = np.empty(rows.shape)  # one band position at a time: no (W, T) temporary
    for m in range(values_t.shape[0]):
        np.multiply(values_t[m], rows, out=product)
        np.add.reduceat(product, starts, axis=1, out=per_run)
        for j, part in enumerate(per_run):
            out[:, j] += np.bincount(run_cols[:, m], part, minlength=basis.n)
    return out[:, 0] if x.ndim == 1 else out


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
    n = basis.n
    target2 = target.reshape(target.shape[0], -1)
    if regression == "lwr":
        columns = np.empty((target2.shape[1] + 1, xi.size))  # xi f_k, then xi^2: (K + 1, T)
        np.multiply(xi, target2.T, out=columns[:-1])
        np.multiply(xi, xi, out=columns[-1])
        sums = per_basis_sums(basis, columns)  # (n, K + 1)
        w = sums[:, :-1] / np.maximum(sums[:, -1], _TINY)[:, None]
    else:
        feats = basis.values * (xi / basis.norm)[:, None]
        t_idx = np.repeat(np.arange(feats.shape[0]), feats.shape[1])
        phi = sparse.csr_matrix(
            (feats.ravel(), (t_idx, basis.cols.ravel())), shape=(feats.shape[0], n)
        )
        gram = (phi.T @ phi).toarray()
        lam = ridge * max(float(np.trace(gram)) / n, _TINY)
        rhs = np.asarray(phi.T @ target2)
        w = linalg.solve(gram + lam * np.eye(n), rhs, assume_a="pos")
    return w.reshape((n, *target.shape[1:]))
