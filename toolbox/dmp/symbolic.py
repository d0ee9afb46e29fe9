r"""The symbolic core: rollout, regression and cost as CasADi graphs, for exact derivatives.

Everything here mirrors the numeric path step for step: the same basis formulas
(:mod:`toolbox.dmp.basis`, here dense instead of banded), the same closed-form regression
(:mod:`toolbox.dmp.regression`) and the same exact one-step update
(:func:`toolbox.dmp.integration.casadi_step_maps`), chained over the grid with
``casadi.Function.mapaccum``. The graphs are built with ``MX`` (matrix) expressions, so their size
grows with T * nfs entries rather than with scalar operations.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from .basis import discrete_layout, rhythmic_basis
from .integration import casadi_step_maps, fine_grid, is_uniform, output_states
from .primitive import Problem

__all__ = [
    "SymBasis",
    "abs_value",
    "basis_and_xi",
    "epsilon_expr",
    "forcing_expr",
    "rollout_expr",
    "simulate_expr",
    "weights_expr",
]


def abs_value(x: Any, smooth: float | None) -> Any:
    r"""The absolute value :math:`|x|`, or :math:`\sqrt{x^2 + \delta^2} - \delta` (smooth=delta)."""
    return ca.fabs(x) if smooth is None else ca.sqrt(x**2 + smooth**2) - smooth


class SymBasis:
    """Basis values in the banded layout of :class:`toolbox.dmp.basis.BandedBasis`, symbolically.

    ``values`` is a (T W, 1) expression (or DM) ordered sample by sample; ``cols`` the (T, W)
    columns. Sums over a sample's band are column sums of a (W, T) reshape; sums per basis
    function are products with a constant sparse selection matrix.
    """

    def __init__(self, values: Any, cols: NDArray[np.intp], n: int) -> None:
        self.values, self.n = values, n
        self.T, self.W = cols.shape
        self._cols = np.ascontiguousarray(cols).ravel().tolist()
        self._rows = np.repeat(np.arange(self.T), self.W).tolist()
        self._select = ca.DM.triplet(
            self._cols,
            list(range(self.T * self.W)),
            ca.DM.ones(self.T * self.W),
            n,
            self.T * self.W,
        )

    def per_sample(self, x: Any) -> Any:
        """Sum over each sample's band of ``values * x``, x of shape (T W, 1): (T, 1)."""
        return ca.sum1(ca.reshape(self.values * x, self.W, self.T)).T

    def spread(self, x: Any) -> Any:
        """A per-sample (T, 1) quantity repeated over each band: (T W, 1)."""
        return x[self._rows]

    def gather(self, w: Any) -> Any:
        """Weights (n, 1) at each band entry: (T W, 1)."""
        return w[self._cols]

    def per_basis(self, x: Any) -> Any:
        """Sum per basis function of ``values * x``, x of shape (T W, 1): (n, 1)."""
        return ca.mtimes(self._select, self.values * x)

    def dense(self) -> Any:
        """The (T, n) basis matrix (for the global regression)."""
        scatter = ca.DM.triplet(
            [r + self.T * c for r, c in zip(self._rows, self._cols, strict=True)],
            list(range(self.T * self.W)),
            ca.DM.ones(self.T * self.W),
            self.T * self.n,
            self.T * self.W,
        )
        return ca.reshape(ca.mtimes(scatter, self.values), self.T, self.n)


def basis_and_xi(
    pattern: str,
    t_rel: NDArray[np.float64],
    tau: float,
    alpha_z: Any,
    nfs: int,
    *,
    alpha_value: float,
) -> tuple[SymBasis, Any]:
    """Basis (banded, the layout of the numeric path at ``alpha_value``) and xi (N, 1).

    The band is chosen numerically at ``alpha_value`` (the point where the graph is evaluated);
    the values are symbolic in ``alpha_z``. Entries dropped by the band are below 1e-15, and so
    are their derivatives' contributions.
    """
    u = t_rel / tau
    if pattern == "discrete":
        cols, rows, inside = discrete_layout(u, nfs, alpha_value)
        mask = np.ones(cols.shape)
        mask[rows] = inside
        a_s = alpha_z / 3.0
        c = ca.exp(-a_s * ca.DM(np.linspace(0.0, 1.0, nfs)))
        gaps = ca.fabs(c[1:] - c[:-1])
        h = 4.0 * np.log(2.0) / ca.vertcat(gaps, gaps[nfs - 2]) ** 2
        s = ca.exp(-a_s * ca.DM(u))
        flat = np.ascontiguousarray(cols).ravel().tolist()
        rows_flat = np.repeat(np.arange(u.size), cols.shape[1]).tolist()
        values = ca.exp(-h[flat] * (s[rows_flat] - c[flat]) ** 2) * ca.DM(mask.ravel())
        return SymBasis(values, cols, nfs), s
    banded = rhythmic_basis(u, nfs)
    return SymBasis(ca.DM(banded.values.ravel()), banded.cols, nfs), ca.DM.ones(u.size, 1)


def forcing_expr(basis: SymBasis, xi: Any, scale: float, weights: Any) -> Any:
    """Forcing term xi * scale * sum(psi w) / sum(psi), shape (N, 1)."""
    return xi * scale * basis.per_sample(basis.gather(weights)) / basis.per_sample(1.0)


def weights_expr(basis: SymBasis, xi: Any, target: Any, *, regression: str, ridge: float) -> Any:
    """Closed-form weights (nfs, 1) of :func:`toolbox.dmp.regression.fit_weights`, symbolically."""
    if regression == "lwr":
        num = basis.per_basis(basis.spread(xi * target))
        den = basis.per_basis(basis.spread(xi**2))
        return num / ca.fmax(den, 1e-300)
    psi, nfs = basis.dense(), basis.n
    feats = psi * ca.repmat(xi / ca.sum2(psi), 1, nfs)
    gram = ca.mtimes(feats.T, feats)
    lam = ridge * ca.fmax(ca.trace(gram) / nfs, 1e-300)
    return ca.solve(gram + lam * ca.DM.eye(nfs), ca.mtimes(feats.T, target))


def rollout_expr(
    *,
    alpha_z: Any,
    tau: float,
    t_fine: NDArray[np.float64],
    forcing: Any,
    x0: tuple[float, float],
    goal: float,
    every: int,
) -> tuple[Any, Any, Any]:
    """Position, velocity and acceleration (each (T, 1)) at every ``every``-th grid point."""
    if is_uniform(t_fine):  # one step map for all steps (as the numeric path)
        steps: Any = (t_fine[-1] - t_fine[0]) / (t_fine.size - 1)
    else:
        steps = ca.DM(np.diff(t_fine)).T
    maps = ca.vertcat(*casadi_step_maps(alpha_z, tau, steps))
    inputs = ca.vertcat(forcing[:-1].T, forcing[1:].T)
    x, p, u = ca.SX.sym("x", 2), ca.SX.sym("p", 8), ca.SX.sym("u", 2)
    nxt = ca.vertcat(
        p[0] * x[0] + p[1] * x[1] + p[4] * u[0] + p[6] * u[1],
        p[2] * x[0] + p[3] * x[1] + p[5] * u[0] + p[7] * u[1],
    )
    step = ca.Function("dmp_step", [x, p, u], [nxt])
    traj = step.mapaccum("dmp_rollout", t_fine.size - 1)(ca.DM(x0), maps, inputs)
    states = ca.horzcat(ca.DM(x0), traj)[:, ::every]
    f = forcing[::every]
    xy, xv = states[0, :].T, states[1, :].T
    y, yd, ydd = output_states(xy, xv, f, alpha_z=alpha_z, tau=tau, goal=goal)
    return y, yd, ydd


def simulate_expr(
    pattern: str,
    problem: Problem,
    *,
    t: NDArray[np.float64],
    substeps: int,
    alpha_z: Any,
    weights: Any,
    alpha_value: float,
) -> tuple[Any, Any, Any]:
    """Forcing term and rollout on the samples ``t`` (integrated on a substepped grid).

    ``problem`` gives tau, the goal, the initial state and the forcing term's scale (a model's
    :meth:`~toolbox.dmp.DiscreteDMP.problem`). ``alpha_value`` is the numeric alpha_z at which
    the graph will be evaluated (it fixes the band layout of the basis, see :func:`basis_and_xi`).
    """
    tau, goal, x0, scale = problem.tau, problem.goal, problem.x0, problem.scale
    fine = fine_grid(t, substeps)
    basis, xi = basis_and_xi(
        pattern, fine - fine[0], tau, alpha_z, weights.shape[0], alpha_value=alpha_value
    )
    f = forcing_expr(basis, xi, scale, weights)
    return rollout_expr(
        alpha_z=alpha_z, tau=tau, t_fine=fine, forcing=f, x0=x0, goal=goal, every=substeps
    )


def epsilon_expr(
    states: tuple[Any, Any, Any],
    demo: tuple[NDArray[np.float64], ...],
    k: tuple[float, float, float],
    smooth: float | None,
) -> Any:
    """Eq. 9-12 on symbolic rollout states against the demonstration's (y, yd, ydd)."""
    total = 0
    for ki, sim, ref in zip(k, states, demo, strict=True):
        total = total + ki * ca.sum1(abs_value(sim - ca.DM(ref), smooth))
    return total
