"""FitObjective: epsilon as a function of (alpha_z, nfs), searched by Bayesian optimisation."""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..validation import check_pattern
from . import integration, symbolic
from ._checks import check_alpha_z, check_nfs
from .basis import (
    BandedBasis,
    discrete_basis,
    discrete_layout,
    normalized_forcing,
    rhythmic_basis,
)
from .canonical import rhythmic_phase
from .cost import check_k, check_smooth, demo_states, epsilon_of
from .discrete import DiscreteDMP
from .primitive import Primitive
from .regression import check_regression, fit_weights
from .rhythmic import RhythmicDMP

__all__ = ["FitObjective"]


class FitObjective:
    """epsilon (Eq. 9-12) of the DMP fitted at (alpha_z, nfs) to one demonstrated dimension.

    Everything that does not depend on (alpha_z, nfs) is computed once here: the demonstration's
    derivatives, the period, anchor and amplitude (rhythmic), start, goal and scale (discrete),
    the integration grid. For a rhythmic DMP the basis does not depend on alpha_z either, and the
    forcing-term target is a quadratic in alpha_z, so the fitted forcing term is cached per nfs as
    three vectors and a call costs one rollout.

    Args:
        pattern: ``"discrete"`` or ``"rhythmic"``.
        t: time stamps, shape (T,) [s]. y: the demonstrated dimension, shape (T,).
        k: (k1, k2, k3) of Eq. 9.
        period: the period [s] for ``"rhythmic"``; None estimates it (with the anchor and the
            amplitude) once, here; :meth:`fitted` models reuse them.
        regression: ``"lwr"`` or ``"ridge"``.

    Example:
        >>> obj = FitObjective("discrete", t, y)  # doctest: +SKIP
        >>> obj(25.0, 50), obj.value_and_grad(25.0, 50)  # doctest: +SKIP
    """

    def __init__(
        self,
        pattern: str,
        t: ArrayLike,
        y: ArrayLike,
        *,
        k: Any = (1.0, 1.0, 1.0),
        period: float | None = None,
        regression: str = "lwr",
    ) -> None:
        self.pattern = check_pattern(pattern).value
        self.k = check_k(k)
        self.regression = check_regression(regression)
        self.t, self._demo = demo_states(t, y)
        self.y = self._demo[0]
        template: Primitive = (
            DiscreteDMP(nfs=2, regression=regression)
            if pattern == "discrete"
            else RhythmicDMP(nfs=2, period=period, regression=regression)
        ).fit(self.t, self.y)
        self._template = template  # the fit of nfs = 2: start, goal, scale, period; never changed
        self.period: float | None = getattr(template, "period_", None)
        self.anchor: float | None = getattr(template, "anchor_", None)
        self.amplitude: float | None = getattr(template, "amplitude_", None)
        self._problem = template.problem()
        self._substeps = integration.default_substeps(self.t)
        self._fine = integration.fine_grid(self.t, self._substeps)
        self._rel = self.t - self.t[0]
        self._fine_rel = self._fine - self._fine[0]
        self._uniform = integration.is_uniform(self._fine)
        p = self._problem
        self._terms = Primitive.target_terms(p.tau, p.goal, *self._demo)
        self._cache: dict[int, NDArray[np.float64]] = {}
        self._graphs: dict[tuple[int, float | None, int], ca.Function] = {}

    # --- numeric ------------------------------------------------------------------------------
    def _basis(self, rel: NDArray[np.float64], alpha_z: float, nfs: int) -> BandedBasis:
        """The basis of ``nfs`` functions at times ``rel`` since the start (Eq. 4 or 7)."""
        tau = self._problem.tau
        if self.pattern == "discrete":
            return discrete_basis(rel / tau, nfs, alpha_z)
        return rhythmic_basis(rhythmic_phase(rel, tau), nfs)

    def _forcing_terms(
        self, alpha_z: float, nfs: int, target: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Fitted forcing term on the fine grid for each column of ``target`` (T, K): (N, K)."""
        p, tmpl = self._problem, self._template
        basis = self._basis(self._rel, alpha_z, nfs)
        xi = tmpl.xi(self._rel, p.tau, alpha_z) * p.scale
        w = fit_weights(basis, xi, target, regression=self.regression, ridge=tmpl.ridge)
        if self._substeps == 1:
            basis_f, xi_f = basis, xi
        else:
            basis_f = self._basis(self._fine_rel, alpha_z, nfs)
            xi_f = tmpl.xi(self._fine_rel, p.tau, alpha_z) * p.scale
        return normalized_forcing(basis_f, w) * xi_f[:, None]

    def _forcing(self, alpha_z: float, nfs: int) -> NDArray[np.float64]:
        powers = np.array([1.0, alpha_z, alpha_z * alpha_z])
        if self.pattern == "discrete":
            return self._forcing_terms(alpha_z, nfs, (powers @ self._terms)[:, None])[:, 0]
        # rhythmic: basis independent of alpha_z, target quadratic in it -> cache three columns
        terms = self._cache.get(nfs)
        if terms is None:
            terms = self._cache[nfs] = self._forcing_terms(alpha_z, nfs, self._terms.T)
        return terms @ powers

    def __call__(self, alpha_z: float, nfs: int) -> float:
        """Epsilon of the DMP refit at (alpha_z, nfs): numeric, fast."""
        a, n = check_alpha_z(alpha_z), check_nfs(nfs)
        p = self._problem
        run = integration.rollout_numeric if self._uniform else integration.rollout_loop
        states = run(
            alpha_z=a,
            tau=p.tau,
            t_fine=self._fine,
            forcing=self._forcing(a, n),
            x0=p.x0,
            goal=p.goal,
            every=self._substeps,
        )
        return epsilon_of(states, self._demo, self.k)

    def fitted(self, alpha_z: float, nfs: int) -> DiscreteDMP | RhythmicDMP:
        """The DMP fitted at (alpha_z, nfs); ``epsilon(obj.fitted(a, n), t, y) == obj(a, n)``."""
        if self.pattern == "discrete":
            return DiscreteDMP(alpha_z, nfs, regression=self.regression).fit(self.t, self.y)
        return RhythmicDMP(
            alpha_z,
            nfs,
            period=self.period,
            anchor=self.anchor,
            amplitude=self.amplitude,
            regression=self.regression,
        ).fit(self.t, self.y)

    # --- symbolic -----------------------------------------------------------------------------
    def _graph(self, alpha_z: float, nfs: int, smooth: float | None) -> ca.Function:
        p = self._problem
        width = 0  # the rhythmic band does not depend on alpha_z; the discrete one does, a little
        if self.pattern == "discrete":
            width = discrete_layout(self._rel / p.tau, nfs, alpha_z)[0].shape[1]
        key = (nfs, smooth, width)
        if key not in self._graphs:
            a = ca.MX.sym("alpha_z")
            psi, xi = symbolic.basis_and_xi(
                self.pattern, self._rel, p.tau, a, nfs, alpha_value=alpha_z
            )
            f0, f1, f2 = (ca.DM(v) for v in self._terms)
            target = f0 + a * f1 + a**2 * f2
            w = symbolic.weights_expr(
                psi, xi * p.scale, target, regression=self.regression, ridge=self._template.ridge
            )
            states = symbolic.simulate_expr(
                self.pattern,
                p,
                t=self.t,
                substeps=self._substeps,
                alpha_z=a,
                weights=w,
                alpha_value=alpha_z,
            )
            eps = symbolic.epsilon_expr(states, self._demo, self.k, smooth)
            self._graphs[key] = ca.Function("fit_objective", [a], [eps, ca.gradient(eps, a)])
        return self._graphs[key]

    def value_and_grad(
        self, alpha_z: float, nfs: int, *, smooth: float | None = None
    ) -> tuple[float, float]:
        """Epsilon and its total derivative d epsilon / d alpha_z, weights refit in the graph.

        CasADi AD through the closed-form regression, the basis and the rollout. The graph is built
        once per (nfs, smooth, band width of the basis) and reused.

        Args:
            alpha_z: spring gain > 0.
            nfs: number of basis functions >= 2.
            smooth: None for the exact ``|.|``, or delta > 0 (see :mod:`toolbox.dmp.cost`).
        """
        a, n = check_alpha_z(alpha_z), check_nfs(nfs)
        value, grad = self._graph(a, n, check_smooth(smooth))(a)
        return float(value), float(grad)
