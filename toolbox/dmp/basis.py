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

The layout holds no (T, W) array of column indices: a sample's band is a row of a small table
(``band``, one row per nearest centre), and consecutive samples share it (a run). The regression
(:mod:`toolbox.dmp.regression`) sums each basis function's window run by run, and the forcing term
(:func:`normalized_forcing`) gathers the weights of each band row once; both touch only the
T * W values inside the band, never the T * nfs zeros outside it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .canonical import alpha_s_of

__all__ = [
    "CUTOFF",
    "BandedBasis",
    "banded",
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
    """Basis values at T samples, W functions per sample, in a band layout.

    Sample k sees the W basis functions ``band[centre[k]]``; its values are ``values[k]``. The
    values are stored column-major (``values.T`` is contiguous, shape (W, T)): each position of
    the band is one contiguous row over time, so that sums over the band and per basis function
    run over contiguous memory, and no (T, W) array of column indices is needed.

    Attributes:
        values: the basis values (zero for padding), shape (T, W).
        centre: the row of ``band`` each sample uses, shape (T,).
        band: the basis functions of each band row, shape (B, W), in ``[0, n)``.
        n: the number of basis functions (nfs).
        starts: the first sample of each run of samples with the same ``centre``, shape (R,).
        norm: the sum of each sample's values, shape (T,).
    """

    values: NDArray[np.float64]
    centre: NDArray[np.intp]
    band: NDArray[np.intp]
    n: int
    starts: NDArray[np.intp]
    norm: NDArray[np.float64]

    @property
    def cols(self) -> NDArray[np.intp]:
        """The basis function of each entry of ``values``, shape (T, W), in ``[0, n)``."""
        return np.asarray(self.band[self.centre])


def banded(
    values_t: NDArray[np.float64], centre: NDArray[np.intp], band: NDArray[np.intp], n: int
) -> BandedBasis:
    """A :class:`BandedBasis` from its values by band position, shape (W, T).

    Args:
        values_t: the basis values, shape (W, T), C-contiguous (the transposed layout).
        centre: the row of ``band`` of each sample, shape (T,).
        band: the basis functions of each band row, shape (B, W).
        n: the number of basis functions.
    """
    starts = np.flatnonzero(centre[1:] != centre[:-1])
    starts = np.concatenate(([0], starts + 1))
    return BandedBasis(values_t.T, centre, band, n, starts, values_t.sum(axis=0))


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


def _discrete_band(
    u: NDArray[np.float64], nfs: int, alpha_z: float
) -> tuple[NDArray[np.intp], int]:
    """The nearest centre j0 (T,) of each normalised time u and the band's half width."""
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
    return j0, half


def discrete_layout(
    u: NDArray[np.float64], nfs: int, alpha_z: float
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.bool_]]:
    """Columns (T, W) of the discrete band at normalised times u, and where it overhangs.

    Returns:
        ``(cols, rows, inside)``: near the ends the band reaches past ``[0, nfs)``; those entries
        are clipped into range, and ``inside`` (len(rows), W) flags which entries of the listed
        ``rows`` are real (the others must be zeroed).
    """
    j0, half = _discrete_band(u, nfs, alpha_z)
    cols = _band(j0, half, nfs)
    if cols.shape[1] == nfs:
        return cols, np.zeros(0, np.intp), np.ones((0, nfs), bool)
    rows = np.flatnonzero((j0 < half) | (j0 > nfs - 1 - half))
    inside = (cols[rows] >= 0) & (cols[rows] < nfs)
    return np.clip(cols, 0, nfs - 1), rows, inside


def discrete_basis(u: NDArray[np.float64], nfs: int, alpha_z: float) -> BandedBasis:
    """Discrete basis at normalised times ``u = (t - t0) / tau``, shape (T,).

    The band of sample k holds the functions ``j0 - half ... j0 + half`` around its nearest
    centre j0 (clipped into ``[0, nfs)``, the overhang zeroed): the layout of
    :func:`discrete_layout`, with the same values.

    Args:
        u: normalised time, 0 at the start and 1 at the end of the movement.
        nfs: number of basis functions, >= 2.
        alpha_z: spring gain (sets alpha_s = alpha_z / 3 and so the phase).
    """
    c, h = discrete_centers(nfs, alpha_z)
    j0, half = _discrete_band(u, nfs, alpha_z)
    if 2 * half + 1 >= nfs:
        centre, raw = np.zeros(u.size, np.intp), np.arange(nfs)[None, :]
    else:
        centre, raw = j0, np.arange(nfs)[:, None] + np.arange(-half, half + 1)
    band = np.clip(raw, 0, nfs - 1)
    # (W, T): band position by sample; s - c_i, squared, times -h_i, exponentiated
    diff = np.take(c[band].T, centre, axis=1)
    np.subtract(np.exp(-alpha_s_of(alpha_z) * u), diff, out=diff)
    diff *= diff
    diff *= np.take(-h[band].T, centre, axis=1)
    values_t = np.exp(diff, out=diff)
    outside: NDArray[np.bool_] = (raw < 0) | (raw >= nfs)
    if outside.any():
        overhangs: NDArray[np.bool_] = np.any(outside, axis=1)
        rows = np.flatnonzero(overhangs[centre])
        values_t[:, rows] *= ~outside[centre[rows]].T
    return banded(values_t, centre, band, nfs)


def rhythmic_basis(theta: NDArray[np.float64], nfs: int) -> BandedBasis:
    """Rhythmic basis at phase angles ``theta`` [rad], shape (T,).

    The band of sample k holds the functions ``j0 - half ... j0 + half`` (modulo nfs) around its
    nearest centre j0, ``half`` the fewest that keep every value of at least :data:`CUTOFF`.
    """
    _, h = rhythmic_centers(nfs)
    step = 2.0 * np.pi / nfs
    ratio = 1.0 - _K / h
    half = nfs if ratio <= -1.0 else int(np.ceil(np.arccos(ratio) / step)) + 1
    if 2 * half + 1 >= nfs:
        centres = step * np.arange(nfs)
        values_t = np.exp(h * (np.cos(theta[None, :] - centres[:, None]) - 1.0))
        band = np.arange(nfs)[None, :]
        return banded(values_t, np.zeros(theta.size, np.intp), band, nfs)
    # nearest centre j0 (any integer, unwrapped) and the offset delta in [-step/2, step/2] from
    # it; h (cos(x) - 1) = -2 h sin(x / 2)^2 with x = delta - step m, and
    # sin(x / 2) = sin(delta / 2) cos(step m / 2) - cos(delta / 2) sin(step m / 2): a (W, 2) by
    # (2, T) product of T + W sines and cosines instead of T * W cosines (and the argument of exp
    # keeps its relative precision near the centres)
    # (in place, a few (T,) arrays at a time: what a fit allocates is fresh memory to the OS)
    nearest = np.divide(theta, step)
    nearest += 0.5
    np.floor(nearest, out=nearest)
    per_sample = np.empty((2, theta.size))
    half_delta = np.multiply(step, nearest, out=per_sample[1])
    np.subtract(theta, half_delta, out=half_delta)
    half_delta *= 0.5
    np.sin(half_delta, out=per_sample[0])
    np.cos(half_delta, out=per_sample[1])
    per_sample *= np.sqrt(2.0 * h)
    centre = nearest.astype(np.intp)
    del nearest
    np.mod(centre, nfs, out=centre)
    half_offsets = 0.5 * step * np.arange(-half, half + 1)
    per_offset = np.stack([np.cos(half_offsets), -np.sin(half_offsets)], axis=1)
    arg = per_offset @ per_sample  # (W, T): sqrt(2 h) sin(x / 2)
    del per_sample
    np.square(arg, out=arg)
    np.negative(arg, out=arg)
    values_t = np.exp(arg, out=arg)
    band = np.mod(np.arange(nfs)[:, None] + np.arange(-half, half + 1), nfs)
    return banded(values_t, centre, band, nfs)


def normalized_forcing(basis: BandedBasis, weights: NDArray[np.float64]) -> NDArray[np.float64]:
    """The basis-weighted mean sum_i psi_i w_i / sum_i psi_i at each sample.

    Args:
        basis: basis values at T samples.
        weights: shape (n,) or (n, K).

    Returns:
        Shape (T,) or (T, K); 0 where every basis value underflows (long after a discrete
        movement).
    """
    values_t = basis.values.T  # (W, T)
    per_band = weights[basis.band]  # (B, W) or (B, W, K)
    columns = per_band[..., None] if weights.ndim == 1 else per_band
    out = np.zeros((columns.shape[2], basis.centre.size))
    for j in range(columns.shape[2]):
        table = np.ascontiguousarray(columns[:, :, j].T)  # (W, B)
        for m in range(values_t.shape[0]):  # one band position at a time: (T,) temporaries
            gathered = table[m][basis.centre]
            gathered *= values_t[m]
            out[j] += gathered
    # long after a discrete movement every value of a sample's band underflows to 0: no basis
    # function is active there, and the mean is taken as 0 (as toolbox.execution does), not 0/0
    np.divide(out, basis.norm, out=out, where=basis.norm > 0.0)
    out = out.T
    return out[:, 0] if weights.ndim == 1 else out
