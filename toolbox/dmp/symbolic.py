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

from .integration import casadi_step_maps, fine_grid

__all__ = [
    "abs_value",
    "basis_and_xi",
    "epsilon_expr",
    "forcing_expr",
    "rollout_expr",
    "weights_expr",
]


def abs_value(x: Any, smooth: float | None) -> Any:
    r"""|x|, or its smooth variant :math:`\sqrt{x^2 + \delta^2} - \delta` for ``smooth = delta``."""
    return ca.fabs(x) if smooth is None else ca.sqrt(x**2 + smooth**2) - smooth


def basis_and_xi(
    pattern: str, t_rel: NDArray[np.float64], tau: float, alpha_z: Any, nfs: int
) -> tuple[Any, Any]:
    """Dense basis matrix (N, nfs) and phase factor xi (N, 1) at times ``t_rel`` [s]."""
    n = t_rel.size
    if pattern == "discrete":
        u = ca.DM(t_rel / tau)
        a_s = alpha_z / 3.0
        c = ca.exp(-a_s * ca.DM(np.linspace(0.0, 1.0, nfs)).T)
        gaps = ca.fabs(c[0, 1:] - c[0, :-1])
        gaps = ca.horzcat(gaps, gaps[0, nfs - 2])
        h = 4.0 * np.log(2.0) / gaps**2
        s = ca.exp(-a_s * u)
        diff = ca.repmat(s, 1, nfs) - ca.repmat(c, n, 1)
        return ca.exp(-ca.repmat(h, n, 1) * diff**2), s
    from .basis import rhythmic_centers

    centres, width = rhythmic_centers(nfs)
    theta = (t_rel / tau)[:, None]
    psi = np.exp(width * (np.cos(theta - centres[None, :]) - 1.0))
    return ca.DM(psi), ca.DM.ones(n, 1)


def forcing_expr(psi: Any, xi: Any, scale: float, weights: Any) -> Any:
    """F = xi * scale * (psi w) / (psi 1), shape (N, 1)."""
    return xi * scale * ca.mtimes(psi, weights) / ca.sum2(psi)


def weights_expr(psi: Any, xi: Any, target: Any, *, regression: str, ridge: float) -> Any:
    """Closed-form weights (nfs, 1) of :func:`toolbox.dmp.regression.fit_weights`, symbolically."""
    if regression == "lwr":
        num = ca.mtimes(psi.T, xi * target)
        den = ca.mtimes(psi.T, xi**2)
        return num / ca.fmax(den, 1e-300)
    nfs = psi.shape[1]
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
    steps = ca.DM(np.diff(t_fine)).T
    maps = ca.vertcat(*casadi_step_maps(alpha_z, tau, steps))
    inputs = ca.vertcat(forcing[:-1].T, forcing[1:].T)
    x, p, u = ca.MX.sym("x", 2), ca.MX.sym("p", 8), ca.MX.sym("u", 2)
    nxt = ca.vertcat(
        p[0] * x[0] + p[1] * x[1] + p[4] * u[0] + p[6] * u[1],
        p[2] * x[0] + p[3] * x[1] + p[5] * u[0] + p[7] * u[1],
    )
    step = ca.Function("dmp_step", [x, p, u], [nxt])
    traj = step.mapaccum("dmp_rollout", t_fine.size - 1)(ca.DM(x0), maps, inputs)
    states = ca.horzcat(ca.DM(x0), traj)[:, ::every]
    f = forcing[::every]
    xy, xv = states[0, :].T, states[1, :].T
    acc = (-(alpha_z**2) / 4.0 * xy - alpha_z * xv + f) / tau**2
    return xy + goal, xv / tau, acc


def simulate_expr(
    pattern: str,
    *,
    t: NDArray[np.float64],
    substeps: int,
    alpha_z: Any,
    weights: Any,
    tau: float,
    goal: float,
    x0: tuple[float, float],
    scale: float,
) -> tuple[Any, Any, Any]:
    """Forcing term and rollout on the samples ``t`` (integrated on a substepped grid)."""
    fine = fine_grid(t, substeps)
    psi, xi = basis_and_xi(pattern, fine - fine[0], tau, alpha_z, weights.shape[0])
    f = forcing_expr(psi, xi, scale, weights)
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
