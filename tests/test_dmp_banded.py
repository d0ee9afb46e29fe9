"""The banded basis and the windowed sums agree with a dense (T, nfs) reference.

The band leaves out only basis values below CUTOFF = 1e-15 (of a peak of 1); so every windowed
quantity (the values kept, the per-basis-function sums of the regression, the forcing term, the
weights) agrees with the dense computation over all T * nfs entries to within the sum of what was
left out, far below the 1e-10 relative asserted here.
"""

from __future__ import annotations

import numpy as np
import pytest

from toolbox.dmp.basis import (
    CUTOFF,
    discrete_basis,
    discrete_centers,
    normalized_forcing,
    rhythmic_basis,
    rhythmic_centers,
)
from toolbox.dmp.canonical import alpha_s_of
from toolbox.dmp.regression import fit_weights, per_basis_sums

RTOL = 1e-10


def dense_rhythmic(theta: np.ndarray, nfs: int) -> np.ndarray:
    """Eq. 7 over all basis functions, shape (T, nfs).

    As ``exp(-2 h sin^2((theta - c) / 2))``, which equals ``exp(h (cos(theta - c) - 1))`` and
    keeps the relative precision of the small values (``cos - 1`` loses it: h is ~5600 at 200).
    """
    c, h = rhythmic_centers(nfs)
    return np.exp(-2.0 * h * np.sin(0.5 * (theta[:, None] - c[None, :])) ** 2)


def dense_discrete(u: np.ndarray, nfs: int, alpha_z: float) -> np.ndarray:
    """Eq. 4 over all basis functions, shape (T, nfs)."""
    c, h = discrete_centers(nfs, alpha_z)
    s = np.exp(-alpha_s_of(alpha_z) * u)
    return np.exp(-h[None, :] * (s[:, None] - c[None, :]) ** 2)


def scatter(basis) -> np.ndarray:
    """The banded basis as a dense (T, nfs) matrix (zeros outside the band)."""
    out = np.zeros((basis.values.shape[0], basis.n))
    np.add.at(out, (np.arange(out.shape[0])[:, None], basis.cols), basis.values)
    return out


SETTINGS = [  # (pattern, T, nfs, periods or alpha_z, seed)
    ("rhythmic", 997, 200, 7.3, 0),
    ("rhythmic", 3000, 57, 2.6, 1),
    ("rhythmic", 400, 9, 4.0, 2),  # narrow band covering all nine functions: the dense layout
    ("discrete", 1500, 200, 25.0, 3),
    ("discrete", 800, 31, 3.0, 4),
    ("discrete", 300, 4, 48.0, 5),
]


def make(pattern: str, size: int, nfs: int, p: float, seed: int):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0.0, 1.0, size))
    t[0], t[-1] = 0.0, 1.0
    if pattern == "rhythmic":
        theta = 2.0 * np.pi * p * t + rng.uniform(0.0, 6.0)
        return rhythmic_basis(theta, nfs), dense_rhythmic(theta, nfs), np.ones(size)
    u = 1.1 * t  # a little past the end, as a longer rollout reaches
    xi = np.exp(-alpha_s_of(p) * u)
    return discrete_basis(u, nfs, p), dense_discrete(u, nfs, p), xi


@pytest.mark.parametrize(("pattern", "size", "nfs", "p", "seed"), SETTINGS)
def test_band_keeps_every_value_above_the_cutoff(pattern, size, nfs, p, seed):
    basis, dense, _ = make(pattern, size, nfs, p, seed)
    kept = scatter(basis)
    inside = kept != 0.0
    # inside the band: the dense values (to the precision of a phase of up to ~50 rad, times
    # the slope of exp(-2 h sin^2): a few 1e-12 relative); outside it: only values below the cutoff
    np.testing.assert_allclose(kept[inside], dense[inside], rtol=RTOL, atol=0.0)
    assert np.max(dense[~inside], initial=0.0) < CUTOFF
    np.testing.assert_allclose(basis.norm, dense.sum(axis=1), rtol=RTOL)
    assert basis.values.shape[1] < nfs or nfs <= 11  # the band is narrower than the basis


@pytest.mark.parametrize(("pattern", "size", "nfs", "p", "seed"), SETTINGS)
def test_windowed_sums_and_forcing_match_dense(pattern, size, nfs, p, seed):
    basis, dense, _ = make(pattern, size, nfs, p, seed)
    rng = np.random.default_rng(seed + 100)
    x = rng.standard_normal(size)
    sums = per_basis_sums(basis, x)
    ref = dense.T @ x
    scale = dense.T @ np.abs(x)  # the size of the sum without cancellation
    assert np.all(np.abs(sums - ref) <= RTOL * scale)
    w = rng.standard_normal((nfs, 3))
    f = normalized_forcing(basis, w)
    f_ref = dense @ w / dense.sum(axis=1)[:, None]
    np.testing.assert_allclose(f, f_ref, rtol=0.0, atol=RTOL * np.max(np.abs(w)))
    np.testing.assert_allclose(normalized_forcing(basis, w[:, 1]), f[:, 1], rtol=1e-15, atol=0.0)


@pytest.mark.parametrize(("pattern", "size", "nfs", "p", "seed"), SETTINGS)
def test_lwr_weights_match_dense(pattern, size, nfs, p, seed):
    basis, dense, xi = make(pattern, size, nfs, p, seed)
    target = np.random.default_rng(seed + 200).standard_normal((size, 2))
    w = fit_weights(basis, xi, target)
    den = dense.T @ xi**2
    ref = (dense * xi[:, None]).T @ target / den[:, None]
    # relative to what each weight is made of: sum psi xi |f| / sum psi xi^2
    scale = (dense * np.abs(xi)[:, None]).T @ np.abs(target) / den[:, None]
    assert np.all(np.abs(w - ref) <= RTOL * scale)


def test_ridge_weights_match_dense():
    basis, dense, xi = make("rhythmic", 900, 40, 3.0, 9)
    target = np.sin(np.linspace(0.0, 6.0 * np.pi, 900)) + 0.2
    w = fit_weights(basis, xi, target, regression="ridge", ridge=1e-8)
    phi = dense * (xi / dense.sum(axis=1))[:, None]
    gram = phi.T @ phi
    lam = 1e-8 * np.trace(gram) / 40
    ref = np.linalg.solve(gram + lam * np.eye(40), phi.T @ target)
    np.testing.assert_allclose(w, ref, rtol=1e-8, atol=1e-10 * np.max(np.abs(ref)))


def test_forcing_is_zero_where_every_basis_value_underflows():
    u = np.linspace(0.0, 1.5, 300)
    basis = discrete_basis(u, 200, 25.0)
    dead = basis.norm == 0.0
    assert dead.any() and not dead[u <= 1.0].any()  # after the movement (u = 1) only
    f = normalized_forcing(basis, np.linspace(-1.0, 2.0, 200))
    assert np.all(np.isfinite(f)) and np.all(f[dead] == 0.0)


def test_discrete_rollout_past_the_end_stays_finite():
    import toolbox as tb

    t = np.linspace(0.0, 2.0, 400)
    y = 0.1 + 0.4 * (1 - np.cos(np.pi * t / 2.0)) / 2
    dmp = tb.DiscreteDMP(25.0, 200).fit(t, y)
    longer = np.linspace(0.0, 2.6, 521)
    out = dmp.rollout(t=longer)
    assert np.all(np.isfinite(out.y)) and np.all(np.isfinite(out.ydd))
    # within 1 % of the movement's range of the goal (it was NaN once the basis underflowed)
    assert abs(out.y[-1] - dmp.goal_) < 0.01 * 0.4
