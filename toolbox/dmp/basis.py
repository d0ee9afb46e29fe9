r"""Basis functions, evenly distributed in time, evaluated in a banded layout.

Discrete (Eq. 4): Gaussians in the phase, :math:`\psi_i(s) = \exp(-h_i (s - c_i)^2)`, with centres
:math:`c_i = \exp(-\alpha_s\, i / (n - 1))` (even in time from the start to the end of the movement)
and widths :math:`h_i = 4 \ln 2 / (c_{i+1} - c_i)^2` (neighbours cross at one half; the last width
repeats the one before).

Rhythmic (Eq. 7): von Mises functions of the phase angle,
:math:`\phi_i(\theta) = \exp(h (\cos(\theta - c_i) - 1))` with :math:`c_i = 2\pi i / n` and
:math:`h = \ln 2 / (1 - \cos(\pi / n))` (neighbours cross at one half).

Each basis function is local, so it is evaluated only where it exceeds :data:`CUTOFF`: sample k sees
the ``W`` functions nearest to it (:class:`BandedBasis`, columns ``cols[k]``). Dropping values below
1e-15 changes forcing terms and weights by less than about 1e-13 relative, which is what lets the
numeric path agree with the dense CasADi one (:mod:`toolbox.dmp.symbolic`) to 1e-9.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .canonical import alpha_s_of

__all__ = [
    "CUTOFF",
    "BandedBasis",
    "discrete_basis",
    "discrete_centers",
    "discrete_layout",
    "normalized_forcing",
    "rhythmic_basis",
    "rhythmic_centers",
]

#: Basis values below this are treated as zero by the banded evaluation.
CUTOFF = 1e-15
_K = -np.log(CUTOFF)


class BandedBasis(NamedTuple):
    """Basis values at T samples, W functions per sample.

    Attributes:
        cols: index of the basis function of each entry, shape (T, W), in ``[0, n)``.
        values: its value (zero for padding), shape (T, W).
        n: the number of basis functions (nfs).
    """

    cols: NDArray[np.intp]
    values: NDArray[np.float64]
    n: int


def discrete_centers(nfs: int, alpha_z: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Centres c and widths h of the discrete basis, each shape (nfs,)."""
    c = np.exp(-alpha_s_of(alpha_z) * np.linspace(0.0, 1.0, nfs))
    gaps = np.abs(np.diff(c))
    h = 4.0 * np.log(2.0) / np.append(gaps, gaps[-1]) ** 2
    return c, h


def rhythmic_centers(nfs: int) -> tuple[NDArray[np.float64], float]:
    """Centres c, shape (nfs,) [rad], and the common width h of the rhythmic basis."""
    return 2.0 * np.pi * np.arange(nfs) / nfs, float(np.log(2.0) / (1.0 - np.cos(np.pi / nfs)))


def _band(j0: NDArray[np.intp], half: int, n: int) -> NDArray[np.intp]:
    """Columns ``j0 - half ... j0 + half`` of each sample (all n if that covers them)."""
    if 2 * half + 1 >= n:
        return np.broadcast_to(np.arange(n), (j0.size, n))
    return j0[:, None] + np.arange(-half, half + 1)


def discrete_layout(
    u: NDArray[np.float64], nfs: int, alpha_z: float
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.bool_]]:
    """Columns (T, W) of the discrete band at normalised times u, and where it overhangs.

    Returns:
        ``(cols, rows, inside)``: near the ends the band reaches past ``[0, nfs)``; those entries
        are clipped into range, and ``inside`` (len(rows), W) flags which entries of the listed
        ``rows`` are real (the others must be zeroed).
    """
    a_s = alpha_s_of(alpha_z)
    c, h = discrete_centers(nfs, alpha_z)
    delta = np.sqrt(_K / h)
    with np.errstate(divide="ignore", invalid="ignore"):
        u_lo = np.maximum(-np.log(c + delta) / a_s, 0.0)
        u_hi = np.where(c > delta, -np.log(np.maximum(c - delta, 1e-300)) / a_s, np.inf)
    u_hi = np.minimum(u_hi, max(float(u.max()), 1.0))
    idx = np.arange(nfs)
    reach = np.maximum(idx - u_lo * (nfs - 1), u_hi * (nfs - 1) - idx)
    half = int(np.ceil(reach.max())) + 1
    j0 = np.clip(np.rint(u * (nfs - 1)).astype(np.intp), 0, nfs - 1)
    cols = _band(j0, half, nfs)
    if cols.shape[1] == nfs:
        return cols, np.zeros(0, np.intp), np.ones((0, nfs), bool)
    rows = np.flatnonzero((j0 < half) | (j0 > nfs - 1 - half))
    inside = (cols[rows] >= 0) & (cols[rows] < nfs)
    return np.clip(cols, 0, nfs - 1), rows, inside


def discrete_basis(u: NDArray[np.float64], nfs: int, alpha_z: float) -> BandedBasis:
    """Discrete basis at normalised times ``u = (t - t0) / tau``, shape (T,).

    Args:
        u: normalised time, 0 at the start and 1 at the end of the movement.
        nfs: number of basis functions, >= 2.
        alpha_z: spring gain (sets alpha_s = alpha_z / 3 and so the phase).
    """
    c, h = discrete_centers(nfs, alpha_z)
    cols, rows, inside = discrete_layout(u, nfs, alpha_z)
    diff = np.exp(-alpha_s_of(alpha_z) * u)[:, None] - c[cols]
    diff *= diff
    diff *= -h[cols]
    values = np.exp(diff, out=diff)
    values[rows] *= inside
    return BandedBasis(cols, values, nfs)


def rhythmic_basis(theta: NDArray[np.float64], nfs: int) -> BandedBasis:
    """Rhythmic basis at phase angles ``theta`` [rad], shape (T,)."""
    _, h = rhythmic_centers(nfs)
    step = 2.0 * np.pi / nfs
    ratio = 1.0 - _K / h
    half = nfs if ratio <= -1.0 else int(np.ceil(np.arccos(ratio) / step)) + 1
    if 2 * half + 1 >= nfs:
        cols = np.broadcast_to(np.arange(nfs), (theta.size, nfs))
        values = np.exp(h * (np.cos(theta[:, None] - step * cols) - 1.0))
        return BandedBasis(cols, values, nfs)
    # nearest centre j0 (any integer, unwrapped) and the offset delta in [-step/2, step/2] from
    # it; h (cos(x) - 1) = -2 h sin(x / 2)^2 with x = delta - step m, and
    # sin(x / 2) = sin(delta / 2) cos(step m / 2) - cos(delta / 2) sin(step m / 2), so only
    # T + W sines and cosines are taken instead of T * W cosines (and the argument of exp keeps
    # its relative precision near the centres)
    nearest = np.floor(theta / step + 0.5)
    half_delta = 0.5 * (theta - step * nearest)
    half_offsets = 0.5 * step * np.arange(-half, half + 1)
    arg = np.multiply.outer(np.sin(half_delta), np.cos(half_offsets))
    arg -= np.multiply.outer(np.cos(half_delta), np.sin(half_offsets))
    arg *= arg
    arg *= -2.0 * h
    values = np.exp(arg, out=arg)
    offsets = np.arange(-half, half + 1)
    return BandedBasis(_wrap(nearest.astype(np.intp), offsets, nfs), values, nfs)


def _wrap(nearest: NDArray[np.intp], offsets: NDArray[np.intp], n: int) -> NDArray[np.intp]:
    """Columns ``(nearest[:, None] + offsets) mod n``, shape (T, W), through a lookup table.

    The table covers the range of ``nearest`` widened by the offsets; one table lookup per entry
    is faster than an integer modulo on every entry.
    """
    lo = int(nearest.min()) + int(offsets[0])
    table = np.mod(np.arange(lo, int(nearest.max()) + int(offsets[-1]) + 1), n)
    return table[(nearest - lo)[:, None] + offsets]


def normalized_forcing(basis: BandedBasis, weights: NDArray[np.float64]) -> NDArray[np.float64]:
    """The basis-weighted mean sum_i psi_i w_i / sum_i psi_i at each sample, shape (T,)."""
    return np.einsum("tw,tw->t", basis.values, weights[basis.cols]) / basis.values.sum(axis=1)
