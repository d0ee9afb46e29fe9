r"""The fitting cost epsilon (Eq. 9-12) and its exact derivatives.

.. math::
    \varepsilon = k_1 \sum_t |y_{demo} - y_{dmp}| + k_2 \sum_t |\dot y_{demo} - \dot y_{dmp}|
    + k_3 \sum_t |\ddot y_{demo} - \ddot y_{dmp}|,

sums over the samples of the grid t (not means: the paper's definition, so epsilon grows with T).
:math:`y_{dmp}` is the rollout of the fitted DMP on t with the integrator's exact velocity and
acceleration; :math:`\dot y_{demo}, \ddot y_{demo}` are those of
:class:`~toolbox.demonstration.Demonstration`: second-order central differences
(:func:`numpy.gradient`, ``edge_order=2``), acceleration as the difference of the velocity.

Derivatives are CasADi AD through :mod:`toolbox.dmp.symbolic`. :math:`|x|` has the derivative
:math:`\mathrm{sign}(x)`, exact wherever no residual is exactly zero; ``smooth = delta`` replaces
it by :math:`\sqrt{x^2 + \delta^2} - \delta` (within :math:`\delta` of :math:`|x|`, infinitely
differentiable), for optimisers that need a smooth cost.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..demonstration import Demonstration
from ..exceptions import InvalidParameterError
from . import symbolic
from ._checks import check_fit_data, require_fitted

__all__ = [
    "EpsilonGradient",
    "check_k",
    "check_smooth",
    "demo_states",
    "epsilon",
    "epsilon_gradient",
    "epsilon_of",
    "fitted_demo_states",
]


class EpsilonGradient(NamedTuple):
    """epsilon and its derivatives at the model's parameters (weights held fixed).

    Attributes:
        value: epsilon (with the smooth ``|.|`` if one was asked for).
        d_alpha_z: d epsilon / d alpha_z.
        d_weights: d epsilon / d w, shape (nfs,).
    """

    value: float
    d_alpha_z: float
    d_weights: NDArray[np.float64]


def check_k(k: Any) -> tuple[float, float, float]:
    """The weights (k1, k2, k3) of Eq. 9: three finite numbers >= 0."""
    try:
        out = tuple(float(v) for v in k)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"k must be three numbers (k1, k2, k3), got {k!r}") from None
    if len(out) != 3 or not all(math.isfinite(v) and v >= 0 for v in out):
        raise InvalidParameterError(f"k must be three finite numbers >= 0, got {k!r}")
    return out[0], out[1], out[2]


def check_smooth(smooth: Any) -> float | None:
    """None (exact ``|.|``) or a finite delta > 0."""
    if smooth is None:
        return None
    value = float(smooth)
    if not math.isfinite(value) or value <= 0:
        raise InvalidParameterError(f"smooth must be None or a finite delta > 0, got {smooth!r}")
    return value


def epsilon_of(
    states: tuple[NDArray[np.float64], ...],
    demo: tuple[NDArray[np.float64], ...],
    k: tuple[float, float, float],
) -> float:
    """Eq. 9-12 on numeric arrays: states and demo are (y, yd, ydd), each (T,)."""
    return float(sum(ki * np.abs(a - b).sum() for ki, a, b in zip(k, states, demo, strict=True)))


def demo_states(
    t: ArrayLike, y: ArrayLike
) -> tuple[NDArray[np.float64], tuple[NDArray[np.float64], ...]]:
    """A checked demonstration dimension and what epsilon compares a rollout with.

    Returns:
        ``t`` (T,) and ``(y, yd, ydd)``, each (T,): the positions and their derivatives as
        :class:`~toolbox.demonstration.Demonstration` computes them.

    Raises:
        DemonstrationError: (subclasses) as :meth:`toolbox.dmp.DiscreteDMP.fit`.
    """
    tt, yy = check_fit_data(t, y)
    d = Demonstration(tt, yy)
    return tt, (yy, d.Yd[:, 0], d.Ydd[:, 0])


def fitted_demo_states(
    dmp: Any, t: ArrayLike, y: ArrayLike
) -> tuple[NDArray[np.float64], tuple[NDArray[np.float64], ...]]:
    """:func:`demo_states`, reusing those ``dmp`` was fitted to when ``t`` and ``y`` equal them.

    The comparison is of the values (``t`` (T,), ``y`` (T,) or (T, 1), float), so a changed
    array is validated and differentiated afresh; equal values give what :func:`demo_states`
    would (the derivatives depend on ``t`` and ``y`` only).
    """
    known = getattr(dmp, "fit_data_", None)
    if known is not None:
        tt, yy, ta, ya = known[0], known[1], np.asarray(t), np.asarray(y)
        if (
            ta.dtype.kind == "f"
            and ya.dtype.kind == "f"
            and ta.shape == tt.shape
            and ya.shape in (yy.shape, (yy.size, 1))
            and np.array_equal(ta, tt)
            and np.array_equal(ya.reshape(-1), yy)
        ):
            return tt, tuple(known[1:])
    return demo_states(t, y)


def epsilon(dmp: Any, t: ArrayLike, y: ArrayLike, k: Any = (1.0, 1.0, 1.0)) -> float:
    """Eq. 9-12: how far the rollout of a fitted DMP is from a demonstration.

    Args:
        dmp: a fitted :class:`DiscreteDMP` or :class:`RhythmicDMP`.
        t: the grid, shape (T,) [s]; the rollout starts at ``t[0]``.
        y: the demonstration on that grid, shape (T,).
        k: (k1, k2, k3), the weights of position, velocity and acceleration errors.

    Returns:
        epsilon (units of y summed over samples, mixed with their derivatives).

    Raises:
        NotFittedError: ``dmp`` is not fitted. DemonstrationError / InvalidParameterError: bad
            ``t``, ``y`` or ``k``.
    """
    require_fitted(dmp)
    kk = check_k(k)
    tt, demo = fitted_demo_states(dmp, t, y)
    out = dmp.rollout(t=tt)
    return epsilon_of((out.y, out.yd, out.ydd), demo, kk)


def epsilon_gradient(
    dmp: Any,
    t: ArrayLike,
    y: ArrayLike,
    k: Any = (1.0, 1.0, 1.0),
    smooth: float | None = None,
) -> EpsilonGradient:
    """Epsilon and its exact derivatives with respect to alpha_z and the weights (CasADi AD).

    The weights are held fixed (they are not refit when alpha_z changes; for that total
    derivative see :meth:`FitObjective.value_and_grad`). The rollout starts at ``t[0]``.

    Args:
        dmp: a fitted DMP.
        t: the grid, shape (T,) [s].
        y: the demonstration on that grid, shape (T,).
        k: (k1, k2, k3) of Eq. 9.
        smooth: None for the exact ``|.|``, or delta > 0 for ``sqrt(x^2 + delta^2) - delta``.

    Returns:
        :class:`EpsilonGradient`.
    """
    require_fitted(dmp)
    tt, demo = demo_states(t, y)
    a, w = ca.MX.sym("alpha_z"), ca.MX.sym("weights", dmp.nfs)
    m = dmp.substeps_for(tt)
    states = symbolic.simulate_expr(
        dmp.pattern, dmp.problem(), t=tt, substeps=m, alpha_z=a, weights=w, alpha_value=dmp.alpha_z
    )
    eps = symbolic.epsilon_expr(states, demo, check_k(k), check_smooth(smooth))
    fn = ca.Function("epsilon", [a, w], [eps, ca.gradient(eps, ca.vertcat(a, w))])
    value, grad = fn(dmp.alpha_z, dmp.weights_)
    g = np.asarray(grad).ravel()
    return EpsilonGradient(float(value), float(g[0]), g[1:])
