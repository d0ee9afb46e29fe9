import numpy as np
import pytest
from scipy.linalg import expm
from utils import assert_close

from toolbox.dmp import integration


def _exact_foh(alpha_z, tau, h):
    """Reference: the exact first-order-hold update from the 4x4 augmented matrix exponential."""
    a = np.array([[0.0, 1.0], [-(alpha_z**2) / 4, -alpha_z]]) / tau
    b = np.array([0.0, 1.0 / tau])
    m = np.zeros((4, 4))
    m[:2, :2], m[:2, 2], m[2, 3] = a * h, b * h, 1.0
    ex = expm(m)
    return ex[:2, :2], ex[:2, 2] - ex[:2, 3], ex[:2, 3]  # E, G0, G1


@pytest.mark.parametrize(
    ("alpha_z", "tau", "h"),
    [
        (25.0, 1.0, 1e-3),
        (50.0, 0.08, 1 / 30),
        (0.01, 10.0, 1e-3),
        (50.0, 0.05, 0.5),
        (3.0, 2.0, 0.3),
    ],
)
def test_step_maps_match_matrix_exponential(alpha_z, tau, h):
    e, g0, g1 = _exact_foh(alpha_z, tau, h)
    got = integration.step_maps(alpha_z, tau, np.array(h))
    assert_close(np.array(got[:4]).reshape(2, 2), e, rtol=1e-10, atol=1e-14, what="E")
    assert_close(np.array(got[4:6]), g0, rtol=1e-9, atol=1e-16, what="G0")
    assert_close(np.array(got[6:8]), g1, rtol=1e-9, atol=1e-16, what="G1")


def test_phi_series_and_closed_forms_agree_at_the_switch():
    z = -integration.SERIES_BELOW
    em1 = np.expm1(z)
    closed = (em1 / z, (em1 - z) / z**2, (em1 - z - z**2 / 2) / z**3)
    for k, value in zip((1, 2, 3), closed, strict=True):
        assert abs(integration._series(z, k) - value) < 1e-15


def test_lfilter_equals_loop_and_is_stable(rng):
    t = np.linspace(0.0, 2.0, 2001)
    f = rng.normal(size=t.size).cumsum() * 0.1
    for alpha_z, tau in ((25.0, 2.0), (50.0, 0.05), (0.01, 2.0)):
        kw = dict(alpha_z=alpha_z, tau=tau, t_fine=t, forcing=f, x0=(0.3, -0.2), goal=1.0)
        a, b = integration.rollout_numeric(**kw), integration.rollout_loop(**kw)
        for u, v, name in zip(a, b, ("y", "yd", "ydd"), strict=True):
            assert_close(u, v, rtol=1e-9, atol=1e-9 * np.abs(v).max(), what=name)
        assert np.all(np.isfinite(a.y))


def test_spring_converges_to_goal():
    t = np.linspace(0.0, 3.0, 3001)
    out = integration.rollout_numeric(
        alpha_z=25.0, tau=0.5, t_fine=t, forcing=np.zeros_like(t), x0=(-1.0, 0.0), goal=2.0
    )
    assert abs(out.y[-1] - 2.0) < 1e-12 and abs(out.yd[-1]) < 1e-10
    assert np.all(np.diff(out.y) >= -1e-15)  # critically damped: no overshoot


def test_fine_grid_and_substeps():
    t = np.linspace(0.0, 1.0, 31)
    assert integration.default_substeps(t) == 17
    fine = integration.fine_grid(t, 4)
    assert fine.size == 30 * 4 + 1 and np.all(fine[::4] == t)
    assert integration.is_uniform(fine)
    assert integration.default_substeps(np.linspace(0, 1, 1001)) == 1
