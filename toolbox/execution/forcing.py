r"""The forcing terms of several DMPs at arbitrary phases, for stepping (banded, vectorised).

Both bases are written as one Gaussian of a point on a curve, so that discrete and rhythmic
dimensions are evaluated by the same few array operations:

- discrete (Eq. 4): :math:`\psi_i = \exp(-h_i (s - c_i)^2)`, the point :math:`(s, 0)`, the centre
  :math:`(c_i, 0)`;
- rhythmic (Eq. 7): :math:`\phi_i = \exp(h (\cos(\theta - c_i) - 1))
  = \exp(-\tfrac{h}{2} \lVert (\cos\theta, \sin\theta) - (\cos c_i, \sin c_i) \rVert^2)`.

Each sample sees a window of ``W`` neighbouring basis functions (at least the band of
:mod:`toolbox.dmp.basis`, which drops values below 1e-15), gathered from one flat table: a
rhythmic row is extended by ``W`` entries so that the window wraps without a modulo, and each
row ends with ``W`` padding entries whose value is exactly zero (for models with fewer than ``W``
functions). :meth:`BandedForcing.shape_at` returns the forcing term without its scale (the
phase factor ``s`` times the normalised weighted sum for a discrete DMP, the normalised sum for
a rhythmic one): the executor multiplies it by the scale, which may move while it runs.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from ..dmp.basis import discrete_centers, discrete_layout, rhythmic_centers
from ..dmp.canonical import alpha_s_of

__all__ = ["BandedForcing", "BasisModel", "window_width"]

#: Centre of the padding entries: far from every point of the unit circle, so their value is 0.
_FAR = 1e6


class BasisModel(Protocol):
    """What the forcing terms are built from: a fitted DMP (or one axis of a quaternion DMP)."""

    @property
    def pattern(self) -> str:
        """``"discrete"`` or ``"rhythmic"``."""
        ...

    @property
    def nfs(self) -> int:
        """The number of basis functions."""
        ...

    @property
    def alpha_z(self) -> float:
        """The spring gain (sets the discrete phase's decay)."""
        ...

    @property
    def weights_(self) -> NDArray[np.float64] | None:
        """The weights (nfs,)."""
        ...


def window_width(model: BasisModel) -> int:
    """Basis functions a sample of ``model`` sees: its band in :mod:`toolbox.dmp.basis`."""
    n = model.nfs
    if model.pattern == "discrete":
        cols, _, _ = discrete_layout(np.array([0.0, 0.5, 1.0]), n, model.alpha_z)
        return int(cols.shape[1])
    _, h = rhythmic_centers(n)
    ratio = 1.0 - 34.538776394910684 / h  # -log(CUTOFF) / h, as in rhythmic_basis
    if ratio <= -1.0:
        return n
    half = int(np.ceil(np.arccos(ratio) / (2.0 * np.pi / n))) + 1
    return min(n, 2 * half + 1)


class BandedForcing:
    """The unscaled forcing terms of D fitted DMPs at phases u, shape (B, D).

    Args:
        models: fitted :class:`~toolbox.dmp.DiscreteDMP` / :class:`~toolbox.dmp.RhythmicDMP`
            (or anything with their ``pattern``, ``nfs``, ``alpha_z`` and ``weights_``).

    Attributes:
        rhythmic: per-model flag (D,).
        width: the common window W.
    """

    def __init__(self, models: Sequence[BasisModel]) -> None:
        self.width = w = max(window_width(m) for m in models)
        self.rhythmic = np.array([m.pattern == "rhythmic" for m in models])
        cx: list[NDArray[np.float64]] = []
        cy: list[NDArray[np.float64]] = []
        hh: list[NDArray[np.float64]] = []
        ww: list[NDArray[np.float64]] = []
        base, nfs, ext = [], [], []
        offset = 0
        for m in models:
            assert m.weights_ is not None  # the executor checks that every model is fitted
            n = m.nfs
            if m.pattern == "discrete":
                c, h = discrete_centers(n, m.alpha_z)
                x, y, hw, wt = c, np.zeros(n), h, m.weights_
            else:
                c, h0 = rhythmic_centers(n)
                x, y, hw, wt = np.cos(c), np.sin(c), np.full(n, h0 / 2.0), m.weights_
                if n > w:  # extend by W so that a window starting anywhere in [0, n) fits
                    x, y, hw, wt = (np.concatenate([a, a[:w]]) for a in (x, y, hw, wt))
            pad = np.full(w, _FAR)
            cx.append(np.concatenate([x, pad]))
            cy.append(np.concatenate([y, np.zeros(w)]))
            hh.append(np.concatenate([hw, np.ones(w)]))
            ww.append(np.concatenate([wt, np.zeros(w)]))
            base.append(offset)
            nfs.append(n)
            ext.append(n > w)
            offset += cx[-1].size
        self._cx, self._cy = np.concatenate(cx), np.concatenate(cy)
        self._h, self._w = np.concatenate(hh), np.concatenate(ww)
        self._base = np.array(base, dtype=np.intp)
        n_arr = np.array(nfs, dtype=float)
        big = np.array(ext)
        # window start: discrete rint(u (n-1)) - half clipped into [0, n - W]; rhythmic
        # floor(theta / step + 0.5) - half, taken mod n (only when n > W, else always 0)
        self._half = (w - 1) // 2
        self._n = n_arr
        self._last = np.where(big, n_arr - w, 0.0)  # largest discrete start
        self._slope = np.where(self.rhythmic, n_arr / (2.0 * np.pi), n_arr - 1.0)
        self._shift = np.where(self.rhythmic, 0.5, 0.0)
        self._big = big
        self._alpha_s = np.array([alpha_s_of(m.alpha_z) for m in models])
        self._cols = np.arange(w)
        self._all_discrete = not self.rhythmic.any()
        self._zeros = np.zeros((1, len(models)))

    def shape_at(self, u: NDArray[np.float64]) -> NDArray[np.float64]:
        """The forcing terms without their scale at phases ``u``.

        Args:
            u: per sample and model, shape (B, D): normalised time ``t / tau`` for a discrete
                model, the phase angle theta [rad] for a rhythmic one.

        Returns:
            Shape (B, D): ``s * sum(psi w) / sum(psi)`` (discrete), ``sum(phi w) / sum(phi)``
            (rhythmic); 0 where every basis value underflows (long after a discrete movement).
        """
        r = self.rhythmic
        if self._all_discrete:
            x = np.exp(-self._alpha_s * u)
            y = self._zeros if u.shape == self._zeros.shape else np.zeros_like(u)
            start = np.minimum(np.maximum(np.rint(u * self._slope) - self._half, 0.0), self._last)
        else:
            x = np.where(r, np.cos(u), np.exp(-self._alpha_s * u))
            y = np.where(r, np.sin(u), 0.0)
            j = np.floor(u * self._slope + self._shift)
            if not r.all():
                j = np.where(r, j, np.rint(u * self._slope))
            j -= self._half
            start = np.where(r, np.mod(j, self._n), np.clip(j, 0.0, self._last))
            start = np.where(self._big, start, 0.0)
        idx = (start.astype(np.intp) + self._base)[..., None] + self._cols  # (B, D, W)
        dx = x[..., None] - self._cx[idx]
        dy = y[..., None] - self._cy[idx]
        dx *= dx
        dy *= dy
        dx += dy
        dx *= self._h[idx]
        np.negative(dx, out=dx)
        psi = np.exp(dx, out=dx)
        total = psi.sum(axis=-1)
        num = (self._w[idx] * psi).sum(axis=-1)
        out: NDArray[np.float64] = num / np.maximum(total, 1e-300)
        if self._all_discrete:
            out *= x
            return out
        return np.where(r, out, out * x)
