"""Quaternion DMPs: unit norm, reproduction, new goals, state, stepper, CasADi vs NumPy, input."""

import json
import math
import warnings

import casadi as ca
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from utils import assert_close

from toolbox.dmp import (
    DiscreteQuaternionDMP,
    OrientationFitObjective,
    RhythmicQuaternionDMP,
    orientation_epsilon,
    orientation_epsilon_gradient,
)
from toolbox.dmp import quaternion as quat
from toolbox.dmp.angular import CASADI, NUMPY, angular_motion
from toolbox.dmp.orientation_state import quaternion_dmp_from_state
from toolbox.dmp.quaternion_errors import (
    NotARotationError,
    OrientationFlipError,
    QuaternionError,
    QuaternionNormWarning,
)
from toolbox.exceptions import ConstantSignalError, ToolboxError


def turn_demo(n=1501, duration=3.0, degrees=90.0):
    """A smooth 90-degree turn about z with a side wobble about x, at rest at both ends."""
    t = np.linspace(0.0, duration, n)
    u = t / duration
    ramp = u**3 * (10 - 15 * u + 6 * u**2)
    rv = np.outer(ramp, [0.0, 0.0, math.radians(degrees)])
    rv += np.outer(0.3 * np.sin(np.pi * u) ** 2, [1.0, 0.0, 0.0])
    return t, Rotation.from_rotvec(rv).as_quat(scalar_first=True)


def wrist_demo(n=1201, duration=6.0, period=1.5):
    """A +-20 degree wrist oscillation about a tilted axis, about a turned anchor."""
    t = np.linspace(0.0, duration, n)
    angle = math.radians(20.0) * np.sin(2 * np.pi * t / period)
    axis = np.array([1.0, 0.2, 0.0]) / math.hypot(1.0, 0.2)
    anchor = Rotation.from_euler("z", 30, degrees=True)
    rot = Rotation.from_rotvec(np.outer(angle, axis)) * anchor
    return t, rot.as_quat(scalar_first=True)


def rms_degrees(a, b):
    return math.degrees(float(np.sqrt(np.mean(quat.angle_between(a, b) ** 2))))


def test_discrete_reproduces_within_one_degree_and_unit_norm():
    t, q = turn_demo()
    out = DiscreteQuaternionDMP(25.0, 50).fit(t, q).rollout()
    assert out.names == ("qw", "qx", "qy", "qz")
    assert rms_degrees(out.y, q) <= 1.0
    assert np.max(np.abs(np.linalg.norm(out.y, axis=1) - 1.0)) <= 1e-9


def test_discrete_reaches_new_goals_within_half_a_degree():
    t, q = turn_demo()
    dmp = DiscreteQuaternionDMP(25.0, 50).fit(t, q)
    for goal in (
        Rotation.from_euler("z", 150, degrees=True),
        Rotation.from_euler("xyz", [40, -30, 60], degrees=True),
        Rotation.from_euler("x", -45, degrees=True),  # a turn about another axis
    ):
        g = goal.as_quat(scalar_first=True)
        out = dmp.rollout(goal=g)
        assert math.degrees(float(quat.angle_between(out.y[-1], g))) <= 0.5
        assert math.degrees(float(quat.angle_between(out.y[0], q[0]))) <= 1e-9
        assert np.max(np.abs(np.linalg.norm(out.y, axis=1) - 1.0)) <= 1e-9


def test_spatial_scaling_rotates_the_whole_turn():
    """With goal scaling, a rollout to a new goal is the fitted one rotated and scaled in e."""
    t, q = turn_demo(n=301)
    dmp = DiscreteQuaternionDMP(20.0, 30).fit(t, q)
    assert dmp.scaling_ == "goal"
    g2 = Rotation.from_euler("y", 60, degrees=True).as_quat(scalar_first=True)
    a, b = dmp.motion(), dmp.motion(goal=g2)
    mix = dmp.problem(goal=g2).mix / dmp.scale_
    assert_close(b.e, a.e @ mix.T, atol=1e-12, what="e of the new goal = M e of the fitted")


def test_rhythmic_reproduces_period_and_anchor():
    t, q = wrist_demo()
    dmp = RhythmicQuaternionDMP(25.0, 50).fit(t, q)
    assert abs(dmp.period_ - 1.5) <= 0.01
    assert abs(math.degrees(dmp.amplitude_) - 20.0) <= 1.0
    anchor = Rotation.from_euler("z", 30, degrees=True).as_quat(scalar_first=True)
    assert math.degrees(float(quat.angle_between(dmp.anchor_, anchor))) <= 1.0
    out = dmp.rollout()
    assert rms_degrees(out.y, q) <= 1.0
    assert np.max(np.abs(np.linalg.norm(out.y, axis=1) - 1.0)) <= 1e-9
    # a new anchor keeps the oscillation: the rotation to the anchor is the same
    g2 = Rotation.from_euler("x", 50, degrees=True).as_quat(scalar_first=True)
    moved = dmp.motion(goal=g2)
    assert_close(moved.e, dmp.motion().e, atol=1e-12, what="log error about the new anchor")


def test_quaternion_derivatives_match_finite_differences():
    t, q = turn_demo(n=3001)
    out = DiscreteQuaternionDMP(25.0, 40).fit(t, q).rollout()
    assert_close(out.yd[5:-5], np.gradient(out.y, t, axis=0)[5:-5], atol=2e-5, what="dq/dt")
    mo = DiscreteQuaternionDMP(25.0, 40).fit(t, q).motion()
    fd = np.gradient(mo.omega, t, axis=0)
    assert_close(mo.omega_dot[5:-5], fd[5:-5], atol=2e-3, what="d omega / dt")


def test_angular_motion_numpy_equals_casadi_and_is_finite_at_zero():
    rng = np.random.default_rng(1)
    e = rng.normal(size=(6, 3))
    e[0] = 0.0  # the series branch at theta = 0
    e[1] *= 1e-4
    ed, edd = rng.normal(size=(6, 3)), rng.normal(size=(6, 3))
    w_np, a_np = angular_motion(NUMPY, tuple(e.T), tuple(ed.T), tuple(edd.T))
    x = ca.MX.sym("x", 6, 3)
    cols = tuple(x[:, i] for i in range(3))
    w_ca, a_ca = angular_motion(
        CASADI,
        cols,
        tuple(ca.DM(ed[:, i]) for i in range(3)),
        tuple(ca.DM(edd[:, i]) for i in range(3)),
    )
    fn = ca.Function(
        "f", [x], [ca.horzcat(*w_ca), ca.horzcat(*a_ca), ca.jacobian(ca.horzcat(*a_ca), x)]
    )
    wv, av, jac = fn(e)
    assert_close(np.asarray(wv), np.stack(w_np, 1), atol=1e-12, what="omega")
    assert_close(np.asarray(av), np.stack(a_np, 1), atol=1e-12, what="omega dot")
    assert np.all(np.isfinite(np.asarray(jac)))


def test_state_round_trip_gives_the_same_rollout():
    t, q = turn_demo(n=301)
    discrete = DiscreteQuaternionDMP(20.0, 25).fit(t, q)
    rhythmic = RhythmicQuaternionDMP(20.0, 25).fit(*wrist_demo(n=601))
    for dmp in (discrete, rhythmic):
        state = json.loads(json.dumps(dmp.state()))
        back = type(dmp).from_state(state, alpha_z=20.0, nfs=25)
        assert_close(back.rollout().y, dmp.rollout().y, atol=1e-15, what="restored rollout")
    state = discrete.state()
    with pytest.raises(ToolboxError, match="'goal' must be a unit quaternion"):
        DiscreteQuaternionDMP(20.0, 25).set_state({**state, "goal": [2.0, 0, 0, 0]})
    with pytest.raises(ToolboxError, match="'nfs' is 25; the model has 24"):
        DiscreteQuaternionDMP(20.0, 24).set_state(state)
    with pytest.raises(ToolboxError, match="'weights' must be finite numbers of shape"):
        DiscreteQuaternionDMP(20.0, 25).set_state({**state, "weights": [[1.0, 2.0]] * 25})
    with pytest.raises(ToolboxError, match="'weights' must lie within"):
        DiscreteQuaternionDMP(20.0, 25).set_state({**state, "weights": [[1e300] * 3] * 25})
    with pytest.raises(ToolboxError, match="is 'discrete'; this model is 'rhythmic'"):
        RhythmicQuaternionDMP(20.0, 25).set_state(state)
    with pytest.raises(ToolboxError, match="unknown keys"):
        DiscreteQuaternionDMP(20.0, 25).set_state({**state, "exec": "rm"})
    with pytest.raises(ToolboxError, match="'duration' must be a finite number in"):
        DiscreteQuaternionDMP(20.0, 25).set_state({**state, "duration": 1e9})
    back = quaternion_dmp_from_state(json.loads(json.dumps(rhythmic.state())))
    assert_close(back.rollout().y, rhythmic.rollout().y, atol=1e-15, what="from the state alone")


def test_stepper_reproduces_the_rollout_and_switches_goal_smoothly():
    t, q = turn_demo(n=301)
    dmp = DiscreteQuaternionDMP(25.0, 30, substeps=1).fit(t, q)
    ref = dmp.rollout().y
    st = dmp.stepper()
    steps = np.array([st.q] + [st.step(t[1] - t[0]) for _ in range(t.size - 1)])
    assert_close(steps, ref, atol=1e-12, what="stepper vs rollout")
    assert st.done
    st = dmp.stepper()
    g2 = Rotation.from_euler("z", 150, degrees=True).as_quat(scalar_first=True)
    for k in range(600):
        if k == 100:
            q_before, w_before = st.q.copy(), st.velocity.copy()
            st.set_goal(g2)
            assert_close(st.q, q_before, atol=1e-15, what="q at the goal switch")
            assert_close(st.velocity, w_before, atol=1e-12, what="omega at the goal switch")
        st.step(0.01)
        assert abs(np.linalg.norm(st.q) - 1.0) <= 1e-12
    assert math.degrees(float(quat.angle_between(st.q, g2))) <= 0.5


def _fd(fun, x, h=1e-6):
    return (fun(x + h) - fun(x - h)) / (2 * h)


def test_casadi_epsilon_agrees_with_numpy_and_finite_differences():
    t, q = turn_demo(n=61, duration=2.0)  # 30 Hz: substeps
    tr, qr = wrist_demo(n=121, duration=4.0, period=1.3)
    for dmp, tt, qq in (
        (DiscreteQuaternionDMP(10.0, 12).fit(t, q), t, q),
        (RhythmicQuaternionDMP(10.0, 12).fit(tr, qr), tr, qr),
    ):
        numeric = orientation_epsilon(dmp, tt, qq)
        grad = orientation_epsilon_gradient(dmp, tt, qq)
        assert_close(grad.value, numeric, rtol=1e-9, what="CasADi vs NumPy epsilon")
        state = dmp.state()

        def with_alpha(a, dmp=dmp, state=state, tt=tt, qq=qq):
            return orientation_epsilon(type(dmp)(a, 12).set_state(state), tt, qq)

        assert_close(grad.d_alpha_z, _fd(with_alpha, 10.0), rtol=1e-5, what="d eps / d alpha_z")
        assert grad.d_weights.shape == (12, 3)
        w = dmp.weights_.copy()

        def with_w(x, dmp=dmp, w=w, tt=tt, qq=qq):
            dmp.weights_ = w.copy()
            dmp.weights_[4, 1] += x
            return orientation_epsilon(dmp, tt, qq)

        assert_close(grad.d_weights[4, 1], _fd(with_w, 0.0, h=1e-4), rtol=1e-5, what="d eps / d w")


def test_fit_objective_value_and_total_derivative():
    t, q = turn_demo(n=61, duration=2.0)
    tr, qr = wrist_demo(n=121, duration=4.0, period=1.3)
    for pattern, tt, qq in (("discrete", t, q), ("rhythmic", tr, qr)):
        obj = OrientationFitObjective(pattern, tt, qq)
        value, grad = obj.value_and_grad(10.0, 12)
        assert_close(value, obj(10.0, 12), rtol=1e-9, what=f"{pattern}: graph vs numeric")
        assert_close(grad, _fd(lambda a, obj=obj: obj(a, 12), 10.0), rtol=1e-5, what="total")
        dmp = obj.fitted(10.0, 12)
        assert_close(orientation_epsilon(dmp, tt, qq), obj(10.0, 12), rtol=1e-12, what="fitted")


# --- bad input ----------------------------------------------------------------------------------
def test_sign_flips_are_fixed_and_tracking_flips_refused():
    t, q = turn_demo(n=301)
    flipped = q.copy()
    flipped[100:180] *= -1.0
    flipped[0] *= -1.0
    a = DiscreteQuaternionDMP(20.0, 20).fit(t, q).rollout().y
    b = DiscreteQuaternionDMP(20.0, 20).fit(t, flipped).rollout().y
    assert np.max(quat.angle_between(a, b)) <= 1e-9
    bad = q.copy()
    bad[150:] = quat.multiply(np.array([0.0, 1.0, 0.0, 0.0]), q[150:])  # a 180-degree flip
    with pytest.raises(OrientationFlipError, match="between samples 149 and 150") as err:
        DiscreteQuaternionDMP(20.0, 20).fit(t, bad)
    assert err.value.sample == 150 and abs(err.value.angle - math.pi) < 0.05


def test_norms_normalised_when_close_refused_when_far():
    t, q = turn_demo(n=101)
    with pytest.warns(QuaternionNormWarning, match="normalised"):
        DiscreteQuaternionDMP(20.0, 20).fit(t, q * 1.01)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        DiscreteQuaternionDMP(20.0, 20).fit(t, q * (1 + 1e-4))
    far = q.copy()
    far[40] *= 1.5
    with pytest.raises(QuaternionError, match=r"norm 1\.5 \(sample 40\)"):
        DiscreteQuaternionDMP(20.0, 20).fit(t, far)


@pytest.mark.parametrize(
    ("q", "match"),
    [
        (np.ones((101, 3)), r"shape \(T, 4\)"),
        (np.ones((50, 4)) * 0.5, "50 quaternion samples for a time base of 101"),
        ("abc", "array of numbers"),
    ],
)
def test_bad_quaternion_arrays(q, match):
    t, _ = turn_demo(n=101)
    with pytest.raises(QuaternionError, match=match):
        DiscreteQuaternionDMP(20.0, 20).fit(t, q)


def test_nan_component_named():
    t, q = turn_demo(n=101)
    q = q.copy()
    q[7, 2] = np.nan
    with pytest.raises(QuaternionError, match="sample 7 has a missing or non-finite qy"):
        RhythmicQuaternionDMP(20.0, 20).fit(t, q)


def test_constant_orientation_refused():
    t = np.linspace(0, 1, 50)
    with pytest.raises(ConstantSignalError, match="constant"):
        DiscreteQuaternionDMP().fit(t, np.tile([1.0, 0, 0, 0], (50, 1)))


@pytest.mark.parametrize(
    "goal", [(1.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0), (2.0, 0.0, 0.0, 0.0), (np.nan, 0, 0, 1), "q"]
)
def test_goal_that_is_not_a_rotation(goal):
    t, q = turn_demo(n=101)
    dmp = DiscreteQuaternionDMP(20.0, 20).fit(t, q)
    with pytest.raises(NotARotationError, match="goal orientation"):
        dmp.rollout(goal=goal)
