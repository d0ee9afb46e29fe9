"""Gradient refinement of alpha_z at a fixed nfs with the objective's exact derivative.

The Bayesian search places alpha_z to within the GP's resolution; the objective's exact
derivative d epsilon / d alpha_z (CasADi AD in :class:`toolbox.dmp.FitObjective`) then takes it to
the local minimum: L-BFGS-B (scipy) on ``u = log alpha_z`` within the log bounds, minimising
``epsilon / epsilon_0`` (scale-free) with gradient ``alpha_z * d epsilon / d alpha_z / epsilon_0``.
The result never gets worse: the polish keeps the start when it finds nothing better.

The exact gradient costs a symbolic graph per nfs (0.1 to 0.5 s at 10,000 samples, against 3 to
30 ms for a numeric epsilon), so a start on a bound of alpha_z is checked first: when epsilon one
step of :data:`BOUND_STEP` inside the bound is not lower (one numeric evaluation), the start is a
bound-constrained minimum, where L-BFGS-B's projected gradient vanishes and it would stop at once;
the report says so and no graph is built (the paper's epsilon often prefers alpha_z = 50). After
the search, :func:`scan_and_polish` first checks the nfs next to the best and a short log-spaced
scan of alpha_z, then polishes from the best point seen.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.optimize
from numpy.typing import NDArray

from .objective import Recorder
from .result import PolishReport
from .space import SearchSpace

__all__ = [
    "AT_BOUND",
    "BOUND_STEP",
    "METHOD",
    "NFS_WINDOW",
    "SCAN_POINTS",
    "polish_alpha",
    "scan_and_polish",
]

METHOD = "L-BFGS-B on log alpha_z, exact gradient of the objective"

#: the method reported when the start is a minimum on a bound of alpha_z
AT_BOUND = "alpha_z at its bound and epsilon higher just inside: a bound-constrained minimum"

#: the step inside a bound of the check, in log alpha_z (0.1 % of alpha_z)
BOUND_STEP = 1e-3

#: alpha_z values of the scan that precedes the polish (log-spaced over the bounds)
SCAN_POINTS = 16

#: nfs values either side of the search's best that are checked before the polish
NFS_WINDOW = 8

#: relative value the line search sees where the objective failed (rejected as a step)
_FAILED = 1e6


def polish_alpha(
    recorder: Recorder,
    space: SearchSpace,
    *,
    alpha_z: float,
    nfs: int,
    epsilon: float,
    max_evaluations: int = 12,
    stage: str = "polish",
) -> PolishReport:
    """Refine alpha_z at ``nfs`` from ``alpha_z`` (where epsilon is ``epsilon``).

    Args:
        recorder: evaluates the objective and keeps the history.
        space: the search space (its alpha_z bounds are respected).
        alpha_z: the start [1/s].
        nfs: the fixed number of basis functions.
        epsilon: epsilon at the start.
        max_evaluations: value-and-gradient evaluations at most. L-BFGS-B stops earlier when
            epsilon changes by less than 1e-12 relative or the gradient in log alpha_z is below
            1e-10 relative (the search has usually placed alpha_z close already; a looser stop
            left epsilon up to 2e-6 relative above the minimum along alpha_z).
        stage: the label of the evaluations in the history.

    Returns:
        The :class:`PolishReport`; ``done`` is ``False`` when the objective has no gradient.
    """
    if not recorder.has_gradient:
        return PolishReport(
            done=False,
            method="not run: the objective has no value_and_grad",
            nfs=int(nfs),
            alpha_before=float(alpha_z),
            alpha_after=float(alpha_z),
            epsilon_before=float(epsilon),
            epsilon_after=float(epsilon),
            n_evaluations=0,
        )
    scale = epsilon if math.isfinite(epsilon) and epsilon > 0.0 else 1.0
    best = [float(alpha_z), float(epsilon)]
    calls = 0

    def fun(u: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        nonlocal calls
        calls += 1
        alpha = float(np.clip(math.exp(float(u[0])), *space.alpha_bounds))
        value, grad = recorder.value_and_grad(alpha, nfs, stage)
        if not (math.isfinite(value) and math.isfinite(grad)):
            return _FAILED, np.zeros(1)
        if value < best[1]:
            best[0], best[1] = alpha, value
        return value / scale, np.array([alpha * grad / scale])

    lo, hi = space.log_alpha_bounds
    u0 = float(np.clip(math.log(alpha_z), lo, hi))
    inward = 1.0 if u0 <= lo else -1.0 if u0 >= hi else 0.0
    if inward and hi - lo > BOUND_STEP and math.isfinite(epsilon):
        trial = float(np.clip(math.exp(u0 + inward * BOUND_STEP), *space.alpha_bounds))
        if recorder(trial, nfs, stage) >= epsilon:
            return PolishReport(
                done=True,
                method=AT_BOUND,
                nfs=int(nfs),
                alpha_before=float(alpha_z),
                alpha_after=float(alpha_z),
                epsilon_before=float(epsilon),
                epsilon_after=float(epsilon),
                n_evaluations=1,
            )
    scipy.optimize.minimize(
        fun,
        np.array([u0]),
        jac=True,
        method="L-BFGS-B",
        bounds=[(lo, hi)],
        options={
            "maxiter": int(max_evaluations),
            "maxfun": int(max_evaluations),
            "ftol": 1e-12,
            "gtol": 1e-10,
        },
    )
    return PolishReport(
        done=True,
        method=METHOD,
        nfs=int(nfs),
        alpha_before=float(alpha_z),
        alpha_after=best[0],
        epsilon_before=float(epsilon),
        epsilon_after=best[1],
        n_evaluations=calls,
    )


def scan_and_polish(
    recorder: Recorder,
    space: SearchSpace,
    *,
    alpha_z: float,
    nfs: int,
    epsilon: float,
    n_scan: int = SCAN_POINTS,
    nfs_window: int = NFS_WINDOW,
) -> PolishReport:
    """The nfs neighbours, a log-spaced scan of alpha_z, then the gradient polish.

    Two cheap checks precede the polish, each with fast numeric evaluations. epsilon is not smooth
    in nfs: single values can sit a few percent below their neighbours (basis functions in step
    with the sampling), which no smooth surrogate predicts; so every nfs within ``nfs_window`` of
    the best is evaluated at the best alpha_z, and the best of them kept. epsilon in alpha_z can
    hold a narrow dip beside a cliff (where the DMP turns stiff), which the GP resolves poorly with
    a small budget; so ``n_scan`` log-spaced alpha_z are evaluated at that nfs. The gradient polish
    starts from the best point seen. The report's ``*_before`` fields are the search's best, so
    ``improvement`` counts all three steps together.

    Args:
        recorder: evaluates the objective and keeps the history (scan points are ``"scan"``).
        space: the search space.
        alpha_z: the search's best alpha_z [1/s].
        nfs: the search's best nfs.
        epsilon: epsilon there.
        n_scan: scan points (0: none).
        nfs_window: how many nfs either side of the best are checked (0: none).

    Returns:
        The :class:`PolishReport` of the gradient polish (``done=False`` without a gradient); its
        ``nfs`` is the nfs finally chosen.
    """
    start_alpha, start_eps = float(alpha_z), float(epsilon)
    lo, hi = space.nfs_bounds
    window = [n for n in range(nfs - nfs_window, nfs + nfs_window + 1) if lo <= n <= hi]
    for n in window:
        value = recorder(start_alpha, n, "scan")
        if value < start_eps:
            nfs, start_eps = n, value
    for trial in np.geomspace(*space.alpha_bounds, int(n_scan)) if n_scan > 0 else ():
        value = recorder(float(trial), nfs, "scan")
        if value < start_eps:
            start_alpha, start_eps = float(trial), value
    report = polish_alpha(recorder, space, alpha_z=start_alpha, nfs=nfs, epsilon=start_eps)
    method = f"nfs +-{nfs_window} and {n_scan}-point alpha_z scans, then {report.method}"
    return report._replace(
        method=method,
        alpha_before=float(alpha_z),
        epsilon_before=float(epsilon),
        n_evaluations=report.n_evaluations + int(n_scan) + len(window),
    )
