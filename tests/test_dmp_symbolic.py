"""CasADi graphs vs the numeric path, and AD vs central finite differences."""

import casadi as ca
import numpy as np
import pytest
from utils import assert_close, discrete_demo, rhythmic_demo

from toolbox.dmp import DiscreteDMP, RhythmicDMP, epsilon_gradient, symbolic


def _models():
    t, y = discrete_demo(n=801)
    tr, yr = rhythmic_demo(n=801)
    tc, yc = discrete_demo(n=31)  # 30 Hz: substeps
    rng = np.random.default_rng(0)
    tj = np.sort(np.concatenate([[0.0, 1.0], rng.uniform(0, 1, 200)]))  # non-uniform: per-step maps
    yj = np.interp(tj, t, y)
    return [
        (DiscreteDMP(25.0, 15).fit(tj, yj), tj, yj),
        (DiscreteDMP(30.0, 40).fit(t, y), t, y),
        (DiscreteDMP(50.0, 20, regression="ridge").fit(tc, yc), tc, yc),
        (RhythmicDMP(30.0, 40, period=0.5).fit(tr, yr), tr, yr),
    ]


@pytest.mark.parametrize("case", range(4))
def test_casadi_rollout_equals_numeric(case):
    dmp, t, _ = _models()[case]
    a, w = ca.MX.sym("a"), ca.MX.sym("w", dmp.nfs)
    expr = symbolic.simulate_expr(
        dmp.pattern,
        dmp.problem(),
        t=t,
        substeps=dmp.substeps_,
        alpha_z=a,
        weights=w,
        alpha_value=dmp.alpha_z,
    )
    fn = ca.Function("rollout", [a, w], list(expr))
    out = dmp.rollout()
    for sym, num, name in zip(
        fn(dmp.alpha_z, dmp.weights_), (out.y, out.yd, out.ydd), ("y", "yd", "ydd"), strict=True
    ):
        assert_close(np.asarray(sym).ravel(), num, atol=1e-9 * np.abs(num).max(), what=name)


@pytest.mark.parametrize("case", range(4))
def test_gradient_matches_central_differences(case):
    """Smooth |.| (delta = 1e-3): AD vs central differences (step 1e-6 alpha_z), rel. 1e-5."""
    dmp, t, y = _models()[case]
    g = epsilon_gradient(dmp, t, y, smooth=1e-3)
    h = 1e-6 * dmp.alpha_z  # smooth |.| has curvature 1/delta near 0: keep the FD step small
    plus, minus = (type(dmp).__new__(type(dmp)) for _ in range(2))
    plus.__dict__.update(dmp.__dict__, alpha_z=dmp.alpha_z + h, _basis_cache=None)
    minus.__dict__.update(dmp.__dict__, alpha_z=dmp.alpha_z - h, _basis_cache=None)
    fd = (
        epsilon_gradient(plus, t, y, smooth=1e-3).value
        - epsilon_gradient(minus, t, y, smooth=1e-3).value
    ) / (2 * h)
    assert g.d_alpha_z == pytest.approx(fd, rel=1e-5, abs=1e-8 * abs(g.value))
    for i in (0, dmp.nfs // 2, dmp.nfs - 1):
        hw = 1e-6 * max(1.0, abs(dmp.weights_[i]))
        dmp.weights_[i] += hw
        up = epsilon_gradient(dmp, t, y, smooth=1e-3).value
        dmp.weights_[i] -= 2 * hw
        down = epsilon_gradient(dmp, t, y, smooth=1e-3).value
        dmp.weights_[i] += hw
        assert g.d_weights[i] == pytest.approx(
            (up - down) / (2 * hw), rel=1e-5, abs=1e-9 * abs(g.value)
        )


def test_exact_abs_value_and_gradient_shape():
    dmp, t, y = _models()[1]
    from toolbox.dmp import epsilon

    g = epsilon_gradient(dmp, t, y)
    assert g.value == pytest.approx(epsilon(dmp, t, y), rel=1e-9)
    assert g.d_weights.shape == (dmp.nfs,)
    smooth = epsilon_gradient(dmp, t, y, smooth=1e-6)
    assert 0 <= g.value - smooth.value <= 3 * y.size * 1e-6  # sqrt(x^2 + d^2) - d <= |x|
