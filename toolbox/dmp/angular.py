r"""Angular velocity and acceleration of an orientation given in the tangent space at a goal.

The orientation DMPs move the *log error* :math:`e = \mathrm{Log}(g\,\bar q)` [rad] (the rotation
vector from q to the goal g, world frame); the orientation is :math:`q = \mathrm{Exp}(\varphi)\,g`
with :math:`\varphi = -e`. With the left Jacobian of SO(3),

.. math::
    J(\varphi) = I + a(\theta) [\varphi]_\times + b(\theta) [\varphi]_\times^2, \quad
    a = \frac{1 - \cos\theta}{\theta^2}, \quad b = \frac{\theta - \sin\theta}{\theta^3}, \quad
    \theta = |\varphi|,

the world-frame angular velocity and acceleration are

.. math::
    \omega = J \dot\varphi, \qquad
    \dot\omega = J \ddot\varphi + \dot a\, \varphi \times \dot\varphi
    + \dot b\, \varphi \times (\varphi \times \dot\varphi)
    + b\, \dot\varphi \times (\varphi \times \dot\varphi),

with :math:`\dot a = (a'/\theta)(\varphi\cdot\dot\varphi)` and the same for b. Every function of
:math:`\theta` is written in :math:`\theta^2`, as a power series below :data:`SERIES_BELOW`
(where the closed forms cancel) and in closed form above: the same code runs on NumPy arrays
(the fast path) and on CasADi expressions (exact derivatives, no NaN at :math:`\theta = 0`).
Vectors are tuples of three components, each of shape (T,) (NumPy) or (T, 1) (CasADi).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

__all__ = [
    "CASADI",
    "NUMPY",
    "SERIES_BELOW",
    "Backend",
    "angular_motion",
    "exp_quaternion",
    "norm",
    "rotation_angle",
]

#: theta^2 below which the functions of theta are summed as power series [rad^2].
SERIES_BELOW = 0.25
_TERMS = 12

Vec = tuple[Any, Any, Any]


class Backend(NamedTuple):
    """The elementwise operations of one array library."""

    sin: Callable[[Any], Any]
    cos: Callable[[Any], Any]
    sqrt: Callable[[Any], Any]
    atan2: Callable[[Any, Any], Any]
    fabs: Callable[[Any], Any]
    fmax: Callable[[Any, Any], Any]
    where: Callable[[Any, Any, Any], Any]


NUMPY = Backend(np.sin, np.cos, np.sqrt, np.arctan2, np.abs, np.maximum, np.where)


def _casadi() -> Backend:
    import casadi as ca

    return Backend(ca.sin, ca.cos, ca.sqrt, ca.atan2, ca.fabs, ca.fmax, ca.if_else)


CASADI = _casadi()


def _series(x: Any, coef: list[float]) -> Any:
    acc: Any = coef[-1]
    for c in reversed(coef[:-1]):
        acc = acc * x + c
    return acc


def _even(bk: Backend, t2: Any, coef: list[float], closed: Callable[[Any], Any]) -> Any:
    """f(theta) given as a series in theta^2 (small) and in closed form of theta (large)."""
    theta = bk.sqrt(bk.fmax(t2, SERIES_BELOW))  # never sqrt(0): finite derivatives everywhere
    return bk.where(t2 < SERIES_BELOW, _series(t2, coef), closed(theta))


_F = math.factorial
_A = [(-1) ** k / _F(2 * k + 2) for k in range(_TERMS)]
_B = [(-1) ** k / _F(2 * k + 3) for k in range(_TERMS)]
_DA = [(-1) ** k * 2 * k / _F(2 * k + 2) for k in range(1, _TERMS + 1)]
_DB = [(-1) ** k * 2 * k / _F(2 * k + 3) for k in range(1, _TERMS + 1)]
_COS_HALF = [(-1) ** k / (4.0**k * _F(2 * k)) for k in range(_TERMS)]
_SINC_HALF = [(-1) ** k / (2.0 * 4.0**k * _F(2 * k + 1)) for k in range(_TERMS)]


def _dot(u: Vec, v: Vec) -> Any:
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _cross(u: Vec, v: Vec) -> Vec:
    return (
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    )


def _axpy(*terms: tuple[Any, Vec]) -> Vec:
    """Sum of scalar * vector terms."""
    out: list[Any] = [0, 0, 0]
    for s, v in terms:
        for i in range(3):
            out[i] = out[i] + s * v[i]
    return out[0], out[1], out[2]


def angular_motion(bk: Backend, e: Vec, ed: Vec, edd: Vec) -> tuple[Vec, Vec]:
    """World-frame angular velocity [rad/s] and acceleration [rad/s^2] of ``q = Exp(-e) g``.

    Args:
        bk: :data:`NUMPY` or :data:`CASADI`.
        e: the log error [rad] (three components).
        ed: its first time derivative [rad/s].
        edd: its second time derivative [rad/s^2].

    Returns:
        ``(omega, omega_dot)``, three components each.
    """
    phi = (-e[0], -e[1], -e[2])
    pd = (-ed[0], -ed[1], -ed[2])
    pdd = (-edd[0], -edd[1], -edd[2])
    t2 = _dot(phi, phi)
    a = _even(bk, t2, _A, lambda t: (1.0 - bk.cos(t)) / t**2)
    b = _even(bk, t2, _B, lambda t: (t - bk.sin(t)) / t**3)
    da = _even(bk, t2, _DA, lambda t: bk.sin(t) / t**3 - 2.0 * (1.0 - bk.cos(t)) / t**4)
    db = _even(bk, t2, _DB, lambda t: (1.0 - bk.cos(t)) / t**4 - 3.0 * (t - bk.sin(t)) / t**5)

    def jac(v: Vec) -> Vec:
        pv = _cross(phi, v)
        return _axpy((1.0, v), (a, pv), (b, _cross(phi, pv)))

    omega = jac(pd)
    pxpd = _cross(phi, pd)
    rate = _dot(phi, pd)
    omega_dot = _axpy(
        (1.0, jac(pdd)),
        (da * rate, pxpd),
        (db * rate, _cross(phi, pxpd)),
        (b, _cross(pd, pxpd)),
    )
    return omega, omega_dot


def exp_quaternion(bk: Backend, phi: Vec) -> tuple[Any, Any, Any, Any]:
    """Exp of rotation vectors (three components): the quaternion (w, x, y, z) components."""
    t2 = _dot(phi, phi)
    w = _even(bk, t2, _COS_HALF, lambda t: bk.cos(t / 2.0))
    s = _even(bk, t2, _SINC_HALF, lambda t: bk.sin(t / 2.0) / t)
    return w, s * phi[0], s * phi[1], s * phi[2]


def rotation_angle(bk: Backend, p: tuple[Any, ...], q: tuple[Any, ...]) -> Any:
    """Angle between orientations p and q (quaternion components (w, x, y, z)) [rad], in [0, pi].

    The vector part's norm is taken as ``sqrt(max(n^2, tiny))``, so the derivative is 0 (not
    NaN) where the orientations coincide.
    """
    # rel = conj(p) q
    w1, x1, y1, z1 = p[0], -p[1], -p[2], -p[3]
    w2, x2, y2, z2 = q
    rw = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2
    rx = w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2
    ry = w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2
    rz = w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2
    vec = bk.sqrt(bk.fmax(rx * rx + ry * ry + rz * rz, 1e-300))
    return 2.0 * bk.atan2(vec, bk.fabs(rw))


def norm(bk: Backend, v: Vec, smooth: float | None = None) -> Any:
    """Euclidean norm of a vector (three components); ``smooth`` as in :mod:`toolbox.dmp.cost`."""
    n2 = _dot(v, v)
    if smooth is not None:
        return bk.sqrt(n2 + smooth**2) - smooth
    return bk.sqrt(bk.fmax(n2, 1e-300))
