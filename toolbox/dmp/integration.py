r"""Rollout of the transformation system (Eq. 1-2): exact discretisation, numeric and CasADi.

With the state :math:`x = (y - g, v)` the transformation system is linear and time-invariant,

.. math:: \dot x = A x + B f(t), \qquad
   A = \frac{1}{\tau}\begin{pmatrix} 0 & 1 \\ -\alpha_z \beta_z & -\alpha_z \end{pmatrix}, \quad
   B = \frac{1}{\tau}\begin{pmatrix} 0 \\ 1 \end{pmatrix},

and the forcing term f depends on time only (through the phase). With :math:`\beta_z = \alpha_z/4`
the spring is critically damped: A has the double eigenvalue :math:`\lambda = -\alpha_z / (2\tau)`
and :math:`A = \lambda I + N` with :math:`N^2 = 0`. Between two integration points (step h) f is
interpolated linearly (first-order hold) and the step is integrated *exactly* (exponential
integrator):

.. math:: x_{k+1} = e^{hA} x_k + h\,\varphi_1(hA) B f_k + h\,\varphi_2(hA) B (f_{k+1} - f_k),

where :math:`\varphi_j(hA) = \varphi_j(z) I + \varphi_j'(z)\, h N`, :math:`z = \lambda h`,
:math:`\varphi_1(z) = (e^z - 1)/z`, :math:`\varphi_2(z) = (e^z - 1 - z)/z^2` and
:math:`\varphi_j' = \varphi_j - j \varphi_{j+1}` (power series below :data:`SERIES_BELOW`).
The update is stable for every step and gain; on coarse grids (a 30 Hz camera) each sample interval
is split into ``substeps`` so that f is sampled densely rather than interpolated.

Two implementations of the same update: :func:`rollout_numeric` evaluates the recurrence on a
uniform grid with :func:`scipy.signal.lfilter` (in C), and :func:`casadi_step_maps` builds it
symbolically for :mod:`toolbox.dmp.symbolic` (``casadi.Function.mapaccum``); a test shows they
agree.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy import signal

__all__ = [
    "SERIES_BELOW",
    "States",
    "casadi_step_maps",
    "default_substeps",
    "fine_grid",
    "is_uniform",
    "output_states",
    "phi_functions",
    "rollout_loop",
    "rollout_numeric",
    "step_maps",
]

#: ``|z|`` below which phi_j(z) are summed as power series (closed forms lose digits near 0).
SERIES_BELOW = 0.5
_SERIES_TERMS = 18
#: Largest integration step chosen by :func:`default_substeps` [s].
MAX_STEP = 2e-3
_UNIFORM_RTOL = 1e-6


class States(NamedTuple):
    """Position, velocity and acceleration of a rollout at the requested samples, each (T,)."""

    y: NDArray[np.float64]
    yd: NDArray[np.float64]
    ydd: NDArray[np.float64]


def default_substeps(t: NDArray[np.float64]) -> int:
    """Substeps per sample interval so that the integration step is at most :data:`MAX_STEP`.

    Raises:
        InvalidParameterError: the grid would exceed the bound of :func:`fine_grid`.
    """
    from ._checks import check_grid_size

    step = float(np.max(np.diff(t)))
    substeps = max(1, math.ceil(min(step / MAX_STEP, 1e12) - 1e-9))
    check_grid_size(t, substeps)
    return substeps


def fine_grid(t: NDArray[np.float64], substeps: int) -> NDArray[np.float64]:
    """The integration grid: every interval of ``t`` split into ``substeps``; shape ((T-1)m+1,).

    Raises:
        InvalidParameterError: the grid would exceed
            :data:`toolbox.dmp._checks.MAX_GRID_POINTS` points (checked before allocating).
    """
    from ._checks import check_grid_size

    check_grid_size(t, substeps)
    if substeps == 1:
        return t
    frac = np.arange(substeps) / substeps
    inner = (t[:-1, None] + np.diff(t)[:, None] * frac).ravel()
    return np.append(inner, t[-1])


def is_uniform(t: NDArray[np.float64]) -> bool:
    """Whether the steps of ``t`` agree to 1e-6 relative (the numeric path's requirement)."""
    steps = np.diff(t)
    return bool(np.ptp(steps) <= _UNIFORM_RTOL * steps.mean())


#: 1 / (j + k)! for j = 0.._SERIES_TERMS, by k = 1, 2, 3 (the power series of phi_k).
_SERIES_COEFFICIENTS = {
    k: [1.0 / math.factorial(j + k) for j in range(_SERIES_TERMS + 1)] for k in (1, 2, 3)
}


def _series(z: Any, k: int) -> Any:
    coef = _SERIES_COEFFICIENTS[k]
    acc = coef[_SERIES_TERMS]
    for j in range(_SERIES_TERMS - 1, -1, -1):
        acc = acc * z + coef[j]
    return acc


def phi_functions(z: Any, *, expm1: Any = np.expm1, where: Any = None) -> tuple[Any, Any, Any]:
    """phi_1, phi_2, phi_3 of z (numpy arrays or CasADi expressions; z must be nonzero).

    Args:
        z: lambda * h, negative.
        expm1: the backend's ``expm1``.
        where: ``where(cond, a, b)`` of the backend (``numpy.where`` by default).
    """
    where = np.where if where is None else where
    em1 = expm1(z)
    closed = (em1 / z, (em1 - z) / z**2, (em1 - z - z**2 / 2.0) / z**3)
    small = abs(z) < SERIES_BELOW
    p1, p2, p3 = (where(small, _series(z, k), c) for k, c in zip((1, 2, 3), closed, strict=True))
    return p1, p2, p3


def step_maps(alpha_z: Any, tau: Any, h: Any, **backend: Any) -> tuple[Any, ...]:
    """Entries of the one-step update ``x' = E x + G0 f_k + G1 f_{k+1}`` for steps h.

    Returns:
        ``(E11, E12, E21, E22, G0y, G0v, G1y, G1v)``, each shaped like ``h``.
    """
    exp = backend.pop("exp", np.exp)
    z = -alpha_z * h / (2.0 * tau)
    p1, p2, p3 = phi_functions(z, **backend)
    ez = exp(z)
    hn11, hn12 = alpha_z * h / (2.0 * tau), h / tau
    hn21, hn22 = -(alpha_z**2) * h / (4.0 * tau), -alpha_z * h / (2.0 * tau)
    e11, e12, e21, e22 = ez * (1 + hn11), ez * hn12, ez * hn21, ez * (1 + hn22)
    # G1 = h phi2(hA) B, h phi1(hA) B - G1 = G0; B = (0, 1/tau): second columns only.
    d1, d2 = p1 - p2, p2 - 2.0 * p3
    g1y, g1v = h * d2 * hn12 / tau, h * (p2 + d2 * hn22) / tau
    g0y = h * d1 * hn12 / tau - g1y
    g0v = h * (p1 + d1 * hn22) / tau - g1v
    return e11, e12, e21, e22, g0y, g0v, g1y, g1v


def casadi_step_maps(alpha_z: Any, tau: Any, h: Any) -> tuple[Any, ...]:
    """:func:`step_maps` with CasADi operations (``alpha_z`` symbolic, ``h`` a DM row of steps)."""
    import casadi as ca

    return step_maps(alpha_z, tau, h, expm1=ca.expm1, where=ca.if_else, exp=ca.exp)


def output_states(
    xy: Any, xv: Any, f: Any, *, alpha_z: Any, tau: Any, goal: Any
) -> tuple[Any, ...]:
    """Position, velocity and acceleration from the state ``x = (y - g, v)`` and the forcing term.

    Eq. 1-2 solved for the outputs: ``y = x_y + g``, ``dy/dt = v / tau`` and
    ``d2y/dt2 = (-alpha_z beta_z x_y - alpha_z v + f) / tau^2``; numpy arrays or CasADi
    expressions, all of one shape (the samples).
    """
    acc = (-(alpha_z**2) / 4.0 * xy - alpha_z * xv + f) / tau**2
    return xy + goal, xv / tau, acc


def rollout_numeric(
    *,
    alpha_z: float,
    tau: float,
    t_fine: NDArray[np.float64],
    forcing: NDArray[np.float64],
    x0: tuple[float, float],
    goal: float,
    every: int = 1,
) -> States:
    """Integrate on a uniform fine grid with :func:`scipy.signal.lfilter`.

    Args:
        alpha_z: spring gain (beta_z = alpha_z / 4).
        tau: time constant [s].
        t_fine: the uniform integration grid, shape (N,) [s].
        forcing: f at the grid points, shape (N,).
        x0: initial ``(y0 - g, v0)``; v0 = tau * dy/dt(0).
        goal: g (the anchor for rhythmic DMPs).
        every: return every ``every``-th point (the samples of a substepped grid).

    Returns:
        :class:`States` at ``t_fine[::every]``.
    """
    n = t_fine.size
    h = (t_fine[-1] - t_fine[0]) / (n - 1)
    e11, e12, e21, e22, g0y, g0v, g1y, g1v = step_maps(alpha_z, tau, h)
    # e_k = x_k - G1 f_k obeys e_{k+1} = E e_k + (E G1 + G0) f_k: a strictly proper filter.
    gy, gv = e11 * g1y + e12 * g1v + g0y, e21 * g1y + e22 * g1v + g0v
    a = np.array([1.0, -(e11 + e22), e11 * e22 - e12 * e21])
    ey = signal.lfilter([0.0, gy, e12 * gv - e22 * gy], a, forcing)
    ev = signal.lfilter([0.0, gv, e21 * gy - e11 * gv], a, forcing)
    # the free response E^k e_0 = exp(k z) (I + k h N) e_0, in closed form
    lam = -alpha_z / (2.0 * tau)
    tk = np.arange(n) * h
    decay = np.exp(lam * tk)
    e0y, e0v = x0[0] - g1y * forcing[0], x0[1] - g1v * forcing[0]
    n11, n12, n21, n22 = (
        alpha_z / (2 * tau),
        1 / tau,
        -(alpha_z**2) / (4 * tau),
        -alpha_z / (2 * tau),
    )
    ey += decay * (e0y + tk * (n11 * e0y + n12 * e0v))
    ev += decay * (e0v + tk * (n21 * e0y + n22 * e0v))
    xy, xv, f = (ey + g1y * forcing)[::every], (ev + g1v * forcing)[::every], forcing[::every]
    return States(*output_states(xy, xv, f, alpha_z=alpha_z, tau=tau, goal=goal))


def rollout_loop(
    *,
    alpha_z: float,
    tau: float,
    t_fine: NDArray[np.float64],
    forcing: NDArray[np.float64],
    x0: tuple[float, float],
    goal: float,
    every: int = 1,
) -> States:
    """:func:`rollout_numeric` for a non-uniform grid: the same update, one step at a time."""
    maps = step_maps(alpha_z, tau, np.diff(t_fine))
    xy, xv = np.empty(t_fine.size), np.empty(t_fine.size)
    xy[0], xv[0] = x0
    e11, e12, e21, e22, g0y, g0v, g1y, g1v = (m.tolist() for m in maps)
    f = forcing.tolist()
    y, v = x0
    for k in range(t_fine.size - 1):
        y, v = (
            e11[k] * y + e12[k] * v + g0y[k] * f[k] + g1y[k] * f[k + 1],
            e21[k] * y + e22[k] * v + g0v[k] * f[k] + g1v[k] * f[k + 1],
        )
        xy[k + 1], xv[k + 1] = y, v
    xy, xv, ff = xy[::every], xv[::every], forcing[::every]
    return States(*output_states(xy, xv, ff, alpha_z=alpha_z, tau=tau, goal=goal))
