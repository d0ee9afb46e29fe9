import numpy as np
import pytest
from utils import assert_close, discrete_demo, rel_rmse

import toolbox as tb
from toolbox.dmp import DiscreteDMP, Rollout
from toolbox.exceptions import (
    ConstantSignalError,
    InvalidParameterError,
    NotFittedError,
    ToolboxError,
)


@pytest.mark.parametrize("regression", ["lwr", "ridge"])
@pytest.mark.parametrize("nfs", [50, 120])
def test_reproduction_within_one_percent(discrete, regression, nfs):
    t, y = discrete
    dmp = DiscreteDMP(25.0, nfs, regression=regression).fit(t, y)
    out = dmp.rollout()
    assert rel_rmse(out.y, y) <= 0.01
    assert_close(out.t, t, atol=1e-12, what="time base")
    assert dmp.weights_.shape == (nfs,)
    assert dmp.scaling_ == "goal"


def test_public_api_names():
    assert tb.DiscreteDMP is DiscreteDMP
    out = tb.DiscreteDMP().fit(*discrete_demo()).rollout()
    assert isinstance(out, Rollout) and out.names == ("y",)
    assert out.y.shape == out.yd.shape == out.ydd.shape == out.t.shape


def test_rollout_converts_to_a_demonstration(discrete):
    """to_demonstration keeps the exact derivatives (not central differences) and the name."""
    out = DiscreteDMP().fit(*discrete, name="x").rollout(goal=0.9)
    demo = out.to_demonstration()
    assert isinstance(demo, tb.Demonstration) and demo.names == ("x",)
    assert np.array_equal(demo.t, out.t) and np.array_equal(demo.Y[:, 0], out.y)
    assert np.array_equal(demo.Yd[:, 0], out.yd) and np.array_equal(demo.Ydd[:, 0], out.ydd)
    assert out.to_demonstration(["z"]).names == ("z",)
    with pytest.raises(ToolboxError):
        out.to_demonstration(["a", "b"])  # one column, two names


def test_name_is_kept(discrete):
    out = DiscreteDMP().fit(*discrete, name="x").rollout()
    assert out.names == ("x",)


def test_new_goal_is_reached(discrete):
    t, y = discrete
    dmp = DiscreteDMP(25.0, 50).fit(t, y)
    for goal in (0.9, -0.2):
        out = dmp.rollout(goal=goal)
        assert abs(out.y[-1] - goal) <= 0.01 * abs(goal - y[0])
        assert abs(out.y[0] - y[0]) < 1e-12
    # a longer time base: converged (position, velocity) to the goal
    out = dmp.rollout(goal=0.9, t=np.linspace(0.0, 2.0, 2001))
    assert abs(out.y[-1] - 0.9) < 1e-4 and abs(out.yd[-1]) < 1e-3


def test_goal_scaling_shape_is_affine(discrete):
    """With goal scaling, (y - y0) scales by (g' - y0) / (g - y0) exactly (a linear system)."""
    t, y = discrete
    dmp = DiscreteDMP(25.0, 50).fit(t, y)
    base, moved = dmp.rollout(), dmp.rollout(goal=y[0] + 2 * (y[-1] - y[0]))
    assert_close(moved.y - y[0], 2 * (base.y - y[0]), atol=1e-12, what="scaled shape")


def test_temporal_scaling(discrete, rng):
    t, y = discrete
    dmp = DiscreteDMP(25.0, 50).fit(t, y)
    base = dmp.rollout()
    for factor in rng.uniform(0.5, 3.0, size=3):
        out = dmp.rollout(duration=factor * dmp.duration_)
        assert_close(out.t, factor * t, rtol=1e-12, atol=1e-12, what="stretched time")
        assert_close(out.y, base.y, atol=1e-9, what="same path")
        assert_close(out.yd, base.yd / factor, atol=1e-8, what="velocity / factor")
        assert_close(out.ydd, base.ydd / factor**2, atol=1e-7, what="acc / factor^2")


def test_amplitude_scales_forcing(discrete):
    t, y = discrete
    dmp = DiscreteDMP(25.0, 50).fit(t, y)
    spring_only = dmp.rollout(amplitude=0.0)
    base, double = dmp.rollout(), dmp.rollout(amplitude=2.0)
    assert_close(double.y - spring_only.y, 2 * (base.y - spring_only.y), atol=1e-12, what="amp")


def test_start_equal_to_goal_uses_range_scaling(wipe):
    t, y = wipe
    assert y[0] == y[-1]
    dmp = DiscreteDMP(25.0, 50).fit(t, y)
    assert dmp.scaling_ == "range" and dmp.scale_ == pytest.approx(np.ptp(y))
    # goal scaling would divide by g - y0 = 0 (pydmps 0.2 nudges g by 1e-4: weights 7e5 here)
    assert np.max(np.abs(dmp.weights_)) < 1e5
    out = dmp.rollout()
    assert rel_rmse(out.y, y) <= 0.01
    # a new start and goal move the end points; the stroke keeps its size (range scaling)
    moved = dmp.rollout(start=0.5, goal=0.5)
    assert abs(moved.y[-1] - 0.5) < 0.01 * np.ptp(y)
    assert np.ptp(moved.y) == pytest.approx(np.ptp(out.y), rel=0.02)


def test_almost_equal_start_and_goal(wipe):
    t, y = wipe
    y = y + 1e-9 * t  # tiny displacement: goal scaling would blow the weights up by 1e9
    dmp = DiscreteDMP(25.0, 50).fit(t, y)
    assert dmp.scaling_ == "range"
    assert rel_rmse(dmp.rollout().y, y) <= 0.01


@pytest.mark.parametrize("alpha_z", [0.01, 1.0, 50.0])
def test_extreme_gains_are_finite(discrete, alpha_z):
    out = DiscreteDMP(alpha_z, 30).fit(*discrete).rollout()
    assert np.all(np.isfinite(out.y)) and np.all(np.isfinite(out.ydd))


def test_coarse_camera_rate():
    """30 Hz samples: substeps make it as good as from 1 kHz samples; alpha_z = 50 is stable."""
    t, y = discrete_demo(n=31)
    t_k, y_k = discrete_demo(n=1001)
    for alpha_z in (25.0, 50.0):
        dmp = DiscreteDMP(alpha_z, 30).fit(t, y)
        assert dmp.substeps_ == 17  # steps of at most 2 ms
        out = dmp.rollout()
        assert np.all(np.isfinite(out.y))
        error = rel_rmse(out.y, y)
        reference = rel_rmse(DiscreteDMP(alpha_z, 30).fit(t_k, y_k).rollout().y, y_k)
        assert error <= 0.05 and error <= reference + 0.025  # 30 Hz derivatives are coarse
        fine = dmp.rollout(t=np.linspace(0, 1, 1001))  # 1 kHz grid, 1 ms steps
        assert_close(fine.y[::100], out.y[::3], atol=1e-5, what="same trajectory")


def test_non_uniform_grid(discrete, rng):
    t, y = discrete
    tj = np.sort(np.concatenate([[0.0, 1.0], rng.uniform(0, 1, 500)]))
    yj = np.interp(tj, t, y)
    dmp = DiscreteDMP(25.0, 30).fit(tj, yj)
    out = dmp.rollout()
    assert rel_rmse(out.y, yj) <= 0.02


def test_bad_parameters():
    for bad in (0.0, -1.0, np.nan, np.inf, "25", True):
        with pytest.raises(InvalidParameterError, match="alpha_z"):
            DiscreteDMP(alpha_z=bad)
    for bad in (1, 0, 2.5, "50", None):
        with pytest.raises(InvalidParameterError, match="nfs"):
            DiscreteDMP(nfs=bad)
    with pytest.raises(InvalidParameterError, match="regression"):
        DiscreteDMP(regression="gmr")
    with pytest.raises(InvalidParameterError, match="substeps"):
        DiscreteDMP(substeps=0)
    with pytest.raises(InvalidParameterError, match="goal_tolerance"):
        DiscreteDMP(goal_tolerance=1.5)


def test_bad_rollout_arguments(discrete):
    with pytest.raises(NotFittedError, match="fit"):
        DiscreteDMP().rollout()
    dmp = DiscreteDMP().fit(*discrete)
    with pytest.raises(InvalidParameterError, match="duration"):
        dmp.rollout(duration=0.0)
    with pytest.raises(InvalidParameterError, match="goal"):
        dmp.rollout(goal=np.nan)
    with pytest.raises(InvalidParameterError, match="amplitude"):
        dmp.rollout(amplitude="big")


def test_constant_signal():
    t = np.linspace(0, 1, 100)
    with pytest.raises(ConstantSignalError, match="constant"):
        DiscreteDMP().fit(t, np.full(100, 0.3))
    with pytest.raises(ValueError):  # ConstantSignalError is a ValueError too
        DiscreteDMP().fit(t, np.zeros(100))


def test_bad_fit_data(discrete):
    from toolbox.exceptions import (
        NonFiniteError,
        ShapeMismatchError,
        TimeNotIncreasingError,
        TooFewSamplesError,
    )

    t, y = discrete
    with pytest.raises(TooFewSamplesError, match="at least 5"):
        DiscreteDMP().fit(t[:4], y[:4])
    bad = y.copy()
    bad[10] = np.nan
    with pytest.raises(NonFiniteError, match="NaN"):
        DiscreteDMP().fit(t, bad)
    with pytest.raises(TimeNotIncreasingError):
        DiscreteDMP().fit(t[::-1], y)
    with pytest.raises(ShapeMismatchError, match="one dimension"):
        DiscreteDMP().fit(t, np.column_stack([y, y]))
    with pytest.raises(ShapeMismatchError, match="samples"):
        DiscreteDMP().fit(t, y[:-1])


@pytest.mark.parametrize("pattern", ["discrete", "rhythmic"])
def test_state_round_trip_through_json(pattern, discrete, rhythmic):
    import json

    from toolbox.dmp import RhythmicDMP

    if pattern == "discrete":
        dmp, make = DiscreteDMP(20.0, 30).fit(*discrete, name="x"), lambda: DiscreteDMP(20.0, 30)
    else:
        dmp = RhythmicDMP(20.0, 30, period=0.5).fit(*rhythmic, name="x")
        make = lambda: RhythmicDMP(20.0, 30)  # noqa: E731
    back = make().set_state(json.loads(json.dumps(dmp.state())))
    a, b = dmp.rollout(goal=0.7, duration=3.0), back.rollout(goal=0.7, duration=3.0)
    assert np.array_equal(a.y, b.y) and np.array_equal(a.t, b.t) and b.names == ("x",)


def test_bad_state(discrete):
    dmp = DiscreteDMP(20.0, 30).fit(*discrete)
    state = dmp.state()
    with pytest.raises(NotFittedError):
        DiscreteDMP().state()
    for key, value in (
        ("goal", "far"),
        ("weights", [1.0, 2.0]),
        ("scaling", "both"),
        ("t", [1, 0]),
    ):
        with pytest.raises(InvalidParameterError, match=key):
            DiscreteDMP(20.0, 30).set_state({**state, key: value})
    with pytest.raises(InvalidParameterError, match="dict"):
        DiscreteDMP(20.0, 30).set_state([1, 2])  # type: ignore[arg-type]


def test_from_state_rebuilds_an_independent_model(discrete):
    dmp = DiscreteDMP(20.0, 30).fit(*discrete, name="x")
    state = {**dmp.state(), "weights": dmp.weights_, "t": dmp.t_}  # arrays, not lists
    back = DiscreteDMP.from_state(state, alpha_z=20.0, nfs=30)
    assert back.alpha_z == 20.0 and back.nfs == 30 and back.scaling_ == dmp.scaling_
    assert np.array_equal(back.rollout(start=0.1).y, dmp.rollout(start=0.1).y)
    back.weights_[0] += 1.0  # the rebuilt model owns its arrays
    assert back.weights_[0] == dmp.weights_[0] + 1.0
    with pytest.raises(InvalidParameterError, match="weights"):
        DiscreteDMP.from_state(state, alpha_z=20.0, nfs=31)
