import numpy as np
import pytest
from utils import assert_close, rel_rmse

from toolbox.dmp import RhythmicDMP
from toolbox.dmp.rhythmic import anchor_and_amplitude
from toolbox.exceptions import ConstantSignalError, InvalidParameterError, NotFittedError


@pytest.mark.parametrize("regression", ["lwr", "ridge"])
def test_reproduction_with_given_period(rhythmic, regression):
    t, y = rhythmic
    dmp = RhythmicDMP(25.0, 50, period=0.5, regression=regression).fit(t, y)
    assert rel_rmse(dmp.rollout().y, y) <= 0.01
    assert dmp.period_ == 0.5
    assert dmp.anchor_ == pytest.approx(0.3, abs=1e-3)
    assert dmp.weights_.shape == (50,)


def test_period_is_estimated(rhythmic):
    t, y = rhythmic
    dmp = RhythmicDMP(25.0, 50).fit(t, y)
    assert dmp.period_ == pytest.approx(0.5, rel=0.01)
    assert dmp.anchor_ == pytest.approx(0.3, abs=0.01)
    assert rel_rmse(dmp.rollout().y, y) <= 0.01


def test_period_is_kept_and_amplitude_scales(rhythmic):
    """rollout(amplitude=a) is exactly g + a (y - g); the period (autocorrelation peak) is kept."""
    t, y = rhythmic
    dmp = RhythmicDMP(25.0, 50, period=0.5).fit(t, y)
    base = dmp.rollout()
    big = dmp.rollout(amplitude=1.7)
    g = dmp.anchor_
    assert_close(big.y - g, 1.7 * (base.y - g), atol=1e-12, what="amplitude")
    x = big.y[1000:] - big.y[1000:].mean()  # the second half, steady
    ac = np.correlate(x, x, "full")[x.size - 1 :]
    lag = np.argmax(ac[300:700]) + 300  # search between 0.3 s and 0.7 s
    assert abs(t[lag] - 0.5) <= 0.002


def test_new_anchor(rhythmic):
    t, y = rhythmic
    dmp = RhythmicDMP(25.0, 50, period=0.5).fit(t, y)
    moved = dmp.rollout(goal=1.3)
    assert_close(moved.y - 1.3, dmp.rollout().y - dmp.anchor_, atol=1e-12, what="shift")


def test_temporal_scaling_stretches_the_period(rhythmic):
    t, y = rhythmic
    dmp = RhythmicDMP(25.0, 50, period=0.5).fit(t, y)
    slow = dmp.rollout(duration=2 * dmp.duration_)
    assert_close(slow.t, 2 * t, atol=1e-12, what="time")
    assert_close(slow.y, dmp.rollout().y, atol=1e-9, what="same path")


def test_start_from_rest_ramp():
    """A demonstration that starts from rest and ramps in is still reproduced."""
    t = np.linspace(0, 3, 3001)
    ramp = np.clip(t / 0.5, 0, 1)
    y = 0.1 + ramp * 0.2 * np.sin(2 * np.pi * t / 0.6)
    dmp = RhythmicDMP(25.0, 60, period=0.6).fit(t, y)
    # the phase-only forcing term cannot grow; the ramp biases the weights by ~ its share of time
    assert rel_rmse(dmp.rollout().y[1000:], y[1000:]) <= 0.05
    assert np.all(np.isfinite(dmp.weights_))


def test_known_anchor_and_amplitude(rhythmic):
    t, y = rhythmic
    dmp = RhythmicDMP(25.0, 50, period=0.5, anchor=0.31, amplitude=0.2).fit(t, y)
    assert (dmp.anchor_, dmp.amplitude_) == (0.31, 0.2)
    with pytest.raises(InvalidParameterError, match="amplitude"):
        RhythmicDMP(amplitude=0.0)
    with pytest.raises(InvalidParameterError, match="anchor"):
        RhythmicDMP(anchor=np.inf)


def test_anchor_and_amplitude_helper(rhythmic):
    t, y = rhythmic
    anchor, amp = anchor_and_amplitude(t, y, 0.5)
    assert anchor == pytest.approx(0.3, abs=1e-3)
    assert amp == pytest.approx(np.ptp(y) / 2, rel=1e-3)


def test_bad_inputs(rhythmic):
    t, y = rhythmic
    for bad in (0.0, -1.0, np.nan):
        with pytest.raises(InvalidParameterError, match="period"):
            RhythmicDMP(period=bad)
    with pytest.raises(InvalidParameterError, match="alpha_z"):
        RhythmicDMP(alpha_z=-3.0)
    with pytest.raises(NotFittedError):
        RhythmicDMP(period=0.5).rollout()
    with pytest.raises(ConstantSignalError):
        RhythmicDMP(period=0.5).fit(t, np.full_like(y, 2.0))


def test_drift_is_fitted_stored_and_defaults_for_older_states(tmp_path) -> None:
    """drift_, a fitted attribute added by one entry in toolbox.dmp.state.FIELDS."""
    import json

    from toolbox.dmp.state import dmp_from_state

    t = np.linspace(0.0, 6.0, 601)
    y = 0.2 + 0.01 * t + 0.05 * np.sin(2 * np.pi * t / 0.75)
    dmp = RhythmicDMP(10.0, 20).fit(t, y)
    assert dmp.drift_ == pytest.approx(0.01, abs=2e-3)  # [m/s], the line under the oscillation
    back = dmp_from_state(json.loads(json.dumps(dmp.state())))
    assert back.drift_ == dmp.drift_
    old = {k: v for k, v in dmp.state().items() if k != "drift"}  # written before drift existed
    assert dmp_from_state(old).drift_ == 0.0
    with pytest.raises(InvalidParameterError, match="drift"):
        dmp_from_state({**dmp.state(), "drift": float("nan")})
