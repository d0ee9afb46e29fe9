r"""Refinement of a coarse period (steps 3 and 4 of :func:`toolbox.dmp.period.estimate_period`).

- :func:`fit_fourier`: a linear trend plus a Fourier series with the frequency free, fitted by
  variable projection around the coarse period.
- :func:`mean_period`: the mean of the jittered cycles, timed by hysteresis crossings of the
  moving centre of the oscillation (the midline through the midpoints of neighbouring extrema).

See the module docstring of :mod:`toolbox.dmp.period` for the method.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage, signal

__all__ = ["FourierFit", "fit_fourier", "mean_period"]

#: The crossing period replaces the fitted one if they agree within this fraction.
AGREE = 0.1
#: A crossing counts only after the stroke reached this fraction of the fitted extreme.
ARM = 0.5
#: Grid points per main lobe of the residual over the frequency (its width is ~1 / cycles).
GRID_PER_LOBE = 6.0
#: Samples per period and harmonic kept for the frequency search (the final fit uses all).
SEARCH_PER_HARMONIC = 8
#: Phases of one period on which the fitted wave is evaluated (for its extremes).
WAVE_PHASES = 2048
#: The polishing cubic's two points lie this many grid steps either side of the first estimate.
POLISH = 0.02


class FourierFit(NamedTuple):
    """The trend + Fourier fit of :func:`fit_fourier` on the active span of N samples.

    Attributes:
        omega: fitted angular frequency [rad/s].
        coef: coefficients, shape (2 + 2K,): the trend c0, c1 (c1 per unit of ``centred``), then
            a_k, b_k of the cos and sin of harmonic k = 1..K [units of y].
        resid: residual of the fit, shape (N,) [units of y].
        centred: the span's time scaled to [-0.5, 0.5], shape (N,).
        wave: the fitted periodic component (trend excluded) over one period, on 2048 equally
            spaced phases in [0, 2 pi), shape (2048,) [units of y].
    """

    omega: float
    coef: NDArray[np.float64]
    resid: NDArray[np.float64]
    centred: NDArray[np.float64]
    wave: NDArray[np.float64]


def _designs(
    s: NDArray[np.float64], omegas: NDArray[np.float64], harmonics: int
) -> NDArray[np.float64]:
    """The transposed design matrices of several frequencies at once, shape (G, 2 + 2K, N).

    Rows: the linear trend (1, s), then per harmonic k = 1..K cos(k omega s) and sin(k omega s),
    the harmonics by the angle-addition recurrence from the first (one cosine and one sine per
    sample and frequency). ``s`` is the time on the active span scaled to [-0.5, 0.5], shape (N,);
    ``omegas`` are in rad per unit of s, shape (G,).
    """
    out = np.empty((omegas.size, 2 + 2 * harmonics, s.size))
    out[:, 0] = 1.0
    out[:, 1] = s
    phase = np.multiply.outer(omegas, s)
    cos1 = np.cos(phase, out=out[:, 2])
    sin1 = np.sin(phase, out=out[:, 3])
    for k in range(1, harmonics):
        cos_k, sin_k = out[:, 2 * k], out[:, 2 * k + 1]
        np.subtract(cos_k * cos1, sin_k * sin1, out=out[:, 2 * k + 2])
        np.add(sin_k * cos1, cos_k * sin1, out=out[:, 2 * k + 3])
    return out


def _solve(design_t: NDArray[np.float64], ys: NDArray[np.float64]) -> NDArray[np.float64]:
    """Least-squares coefficients of each design, shape (G, 2 + 2K): normal equations, batched.

    The rows are O(1) on [-0.5, 0.5], so the systems are well conditioned; a singular one (too
    few samples for the harmonics) is solved by ``lstsq``.
    """
    gram = design_t @ design_t.transpose(0, 2, 1)
    rhs = design_t @ ys
    try:
        return np.asarray(np.linalg.solve(gram, rhs[..., None])[..., 0], dtype=float)
    except np.linalg.LinAlgError:
        return np.stack([np.linalg.lstsq(d.T, ys, rcond=None)[0] for d in design_t])


def _cost_and_slope(
    s: NDArray[np.float64], omegas: NDArray[np.float64], harmonics: int, ys: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The residual R(omega) = ||y - A(omega) c(omega)||^2 of each frequency and dR/domega.

    Variable projection: ``c(omega)`` are the least-squares coefficients, so (the gradient in c
    being zero there) ``dR/domega = -2 r^T (dA/domega) c`` with ``r`` the residual; the
    derivative of the harmonic-k rows is ``k s (-sin, cos)``. Both have shape (G,); ``omegas`` in
    rad per unit of ``s``. The residual is summed explicitly (not as ``||y||^2 - b^T c``, which
    loses its digits when the fit is nearly exact).
    """
    design_t = _designs(s, omegas, harmonics)
    coef = _solve(design_t, ys)
    resid = ys - np.einsum("gm,gmn->gn", coef, design_t)
    k = np.arange(1, harmonics + 1)
    slope = np.einsum("gk,gkn->gn", k * coef[:, 3::2], design_t[:, 2::2])
    slope -= np.einsum("gk,gkn->gn", k * coef[:, 2::2], design_t[:, 3::2])
    slope *= s
    return np.einsum("gn,gn->g", resid, resid), -2.0 * np.einsum("gn,gn->g", resid, slope)


def _cubic_minimum(
    x: tuple[float, float], f: tuple[float, float], d: tuple[float, float]
) -> float | None:
    """The minimiser of the cubic through values ``f`` and slopes ``d`` at the two points ``x``.

    Nocedal & Wright, Numerical Optimization (2006), Eq. 3.59. None if that cubic has no
    minimum between the two points.
    """
    (x0, x1), (f0, f1), (d0, d1) = x, f, d
    a = d0 + d1 - 3.0 * (f0 - f1) / (x0 - x1)
    disc = a * a - d0 * d1
    if not disc >= 0.0:
        return None
    b = float(np.sign(x1 - x0)) * float(np.sqrt(disc))
    den = d1 - d0 + 2.0 * b
    if den == 0.0:
        return None
    out = x1 - (x1 - x0) * (d1 + b - a) / den
    return float(out) if min(x0, x1) <= out <= max(x0, x1) else None


def _minimise_residual(
    s: NDArray[np.float64], grid: NDArray[np.float64], harmonics: int, ys: NDArray[np.float64]
) -> float:
    """The frequency of least residual, searched from an evenly spaced ``grid`` (G >= 2).

    The residual and its slope on the grid (one batch) bracket the minimum between the best
    point and the neighbour its slope points to; the cubic through the values and slopes at the
    bracket's ends locates it, and one more cubic through two points :data:`POLISH` grid steps
    either side of that polishes it (one more batch). A minimum at the end of the grid is that
    end.
    """
    f, d = _cost_and_slope(s, grid, harmonics, ys)
    j = int(np.argmin(f))
    if d[j] > 0.0 and j > 0:
        a, b = j - 1, j
    elif d[j] < 0.0 and j < grid.size - 1:
        a, b = j, j + 1
    else:
        return float(grid[j])
    omega = _cubic_minimum((grid[a], grid[b]), (f[a], f[b]), (d[a], d[b]))
    if omega is None:
        return float(grid[j])
    h = POLISH * float(grid[1] - grid[0])
    pair = np.array([omega - h, omega + h])
    f2, d2 = _cost_and_slope(s, pair, harmonics, ys)
    polished = _cubic_minimum((pair[0], pair[1]), (f2[0], f2[1]), (d2[0], d2[1]))
    return omega if polished is None else polished


def fit_fourier(
    ts: NDArray[np.float64], ys: NDArray[np.float64], coarse: float, harmonics: int
) -> FourierFit:
    """Fit a linear trend plus ``harmonics`` Fourier terms with the frequency free.

    For each frequency the coefficients are linear least squares (normal equations); the
    frequency minimises the residual, searched over a grid of +-10 % of ``2 pi / coarse`` and
    located between grid points from the residual's values and slopes
    (:func:`_minimise_residual`). The search runs on the signal decimated (every q-th sample) to
    about :data:`SEARCH_PER_HARMONIC` samples per period and harmonic, which locates the minimum
    as well as all samples do at a fraction of the cost; the final fit uses every sample.

    Args:
        ts: time stamps of the active span, shape (N,), uniform [s].
        ys: values, shape (N,) [units of y].
        coarse: the coarse period [s], > 0.
        harmonics: number of Fourier terms K, >= 1.

    Returns:
        The :class:`FourierFit`.
    """
    span = float(ts[-1] - ts[0])
    s = ts - ts[0]
    centred = s / max(span, 1e-12) - 0.5  # time on [-0.5, 0.5], well conditioned
    # the search runs on every q-th sample: SEARCH_PER_HARMONIC samples per period and harmonic
    q = max(
        int(np.floor((coarse / (span / max(ts.size - 1, 1))) / (SEARCH_PER_HARMONIC * harmonics))),
        1,
    )
    w0 = 2.0 * np.pi / coarse
    cycles = max(span / coarse, 1.0)
    grid = w0 * (1.0 + np.arange(-0.1, 0.1 + 1e-12, 1.0 / (GRID_PER_LOBE * cycles)))
    omega = _minimise_residual(centred[::q], grid * span, harmonics, ys[::q]) / span
    design_t = _designs(centred, np.array([omega * span]), harmonics)
    coef = _solve(design_t, ys)[0]
    resid = ys - coef @ design_t[0]
    # sum_k a_k cos(k phi) + b_k sin(k phi) on WAVE_PHASES phases: an inverse real FFT of
    # (a_k - i b_k) N / 2
    spectrum = np.zeros(WAVE_PHASES // 2 + 1, dtype=complex)
    spectrum[1 : harmonics + 1] = (coef[2::2] - 1j * coef[3::2]) * (WAVE_PHASES / 2)
    wave = np.fft.irfft(spectrum, WAVE_PHASES)
    return FourierFit(omega, coef, resid, centred, wave)


def _midline(
    x: NDArray[np.float64], t: NDArray[np.float64], period: float, height: float
) -> NDArray[np.float64]:
    """The moving centre of an oscillation: midpoints of consecutive maxima and minima.

    Extrema are those of ``x`` (lightly smoothed over a tenth of a period) with a prominence of at
    least half ``height`` (the fitted peak-to-peak); each pair of neighbours gives its mean value
    at its mean time, and the midline interpolates them (constant beyond the first and last).
    """
    dt = float(t[1] - t[0])
    smooth = ndimage.uniform_filter1d(x, size=max(round(0.1 * period / dt), 1), mode="nearest")
    hi, _ = signal.find_peaks(smooth, prominence=0.5 * height)
    lo, _ = signal.find_peaks(-smooth, prominence=0.5 * height)
    ext = np.sort(np.concatenate([hi, lo]))
    if ext.size < 2:
        return np.zeros_like(x)
    mids_t = 0.5 * (t[ext[1:]] + t[ext[:-1]])
    mids_v = 0.5 * (smooth[ext[1:]] + smooth[ext[:-1]])
    return np.interp(t, mids_t, mids_v)


def _crossings(x: NDArray[np.float64], t: NDArray[np.float64], level: float) -> NDArray[np.float64]:
    """Times of the upward zero crossings of ``x``, with hysteresis: re-armed below ``-level``."""
    idx = np.arange(x.size)
    last_low = np.maximum.accumulate(np.where(x < -level, idx, -1))  # latest sample below -level
    ups = np.flatnonzero((x[:-1] < 0.0) & (x[1:] >= 0.0)) + 1  # x[i-1] < 0 <= x[i]
    times: list[float] = []
    done = -1  # index of the last counted crossing
    for i in ups:
        if last_low[i - 1] >= max(done, 0):  # armed since the last counted crossing
            frac = -x[i - 1] / (x[i] - x[i - 1])
            times.append(float(t[i - 1] + frac * (t[i] - t[i - 1])))
            done = int(i)
    return np.asarray(times)


def _crossing_period(
    x: NDArray[np.float64], t: NDArray[np.float64], arms: tuple[float, float], guess: float
) -> tuple[float, int]:
    """Mean period from the first to the last crossing of zero, up and down averaged.

    An upward crossing counts only after ``x`` went below ``-arms[0]``, a downward one only after
    it went above ``arms[1]`` (strokes of the ramp-in and noise add no crossings). For each
    direction the time from the first to the last crossing is divided by the whole number of
    cycles nearest to it at ``guess``. A slowly moving anchor delays the crossings of one
    direction as much as it advances those of the other, so the two directions' periods are
    averaged. Returns the period and the fewest cycles a direction saw (0: fall back to ``guess``).
    """
    periods, counts = [], []
    for sign, arm in ((1.0, arms[0]), (-1.0, arms[1])):
        times = _crossings(sign * x, t, arm)
        n = round(float(times[-1] - times[0]) / guess) if times.size >= 2 else 0
        if n >= 1:
            periods.append(float(times[-1] - times[0]) / n)
            counts.append(n)
    if not periods:
        return guess, 0
    return float(np.mean(periods)), min(counts)


def mean_period(ts: NDArray[np.float64], ys: NDArray[np.float64], fit: FourierFit) -> float:
    """The mean period of the cycles, timed by crossings of the midline (step 4).

    An upward crossing counts only after the stroke went below :data:`ARM` times the fitted
    minimum, a downward one after it went above :data:`ARM` times the fitted maximum. The result
    replaces the fitted period ``2 pi / fit.omega`` only if both agree within :data:`AGREE`.

    Args:
        ts: time stamps of the active span, shape (N,), uniform [s].
        ys: values, shape (N,) [units of y].
        fit: the :func:`fit_fourier` result on the same span.

    Returns:
        The mean period [s].
    """
    period = 2.0 * np.pi / fit.omega
    wave_x = ys - fit.coef[0] - fit.coef[1] * fit.centred
    arms = (-ARM * float(np.min(fit.wave)), ARM * float(np.max(fit.wave)))
    wave_x = wave_x - _midline(wave_x, ts, period, float(np.ptp(fit.wave)))
    p_cross, n_cross = _crossing_period(wave_x, ts, arms, period)
    if n_cross >= 1 and abs(p_cross - period) <= AGREE * period:
        period = p_cross
    return period
