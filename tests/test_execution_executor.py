"""Online execution: agreement with the batch rollout, smooth changes, phase stopping, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from utils import assert_close, discrete_demo, rhythmic_demo, wipe_demo

from toolbox.dmp import DiscreteDMP, RhythmicDMP
from toolbox.exceptions import InvalidParameterError, NamesMismatchError, ToolboxError
from toolbox.execution import CouplingError, Executor, InvalidStepError
from toolbox.execution.forcing import BandedForcing


@pytest.fixture(scope="module")
def models() -> tuple[DiscreteDMP, RhythmicDMP, DiscreteDMP]:
    t, y = discrete_demo(n=401)
    tr, yr = rhythmic_demo(n=401, duration=1.0, period=0.25)
    tw, yw = wipe_demo(n=401)
    return (
        DiscreteDMP(25.0, 60).fit(t, y, name="x"),
        RhythmicDMP(12.0, 40).fit(tr, yr, name="y"),
        DiscreteDMP(8.0, 200).fit(tw, yw, name="z"),  # range-scaled (start == goal)
    )


def test_banded_forcing_matches_the_batch_basis(models) -> None:
    bf = BandedForcing(models)
    t = np.linspace(0.0, 1.0, 301)
    u, ref = [], []
    for m in models:
        tau = m.tau_ if m.pattern == "rhythmic" else m.duration_
        u.append(t / tau)
        basis = m.basis(t, tau, m.alpha_z)
        weighted = np.einsum("tw,tw->t", basis.values, m.weights_[basis.cols])
        ref.append(m.xi(t, tau, m.alpha_z) * weighted / basis.values.sum(axis=1))
    assert_close(bf.shape_at(np.stack(u, 1)), np.stack(ref, 1), rtol=1e-12, atol=1e-12, what="f")


@pytest.mark.parametrize(
    "overrides",
    [
        {},
        {"goal": {"x": 0.7, "y": 0.1}, "amplitude": {"y": 1.4, "z": 0.8}, "duration": 1.6},
        {"start": {"x": 0.0, "z": 0.3}},
    ],
)
def test_stepping_reproduces_the_rollout(models, overrides) -> None:
    duration = overrides.get("duration", 1.0)
    dt = 0.002
    t = np.arange(round(duration / dt) + 1) * dt
    refs = [
        m.rollout(
            goal=overrides.get("goal", {}).get(m.name_),
            start=overrides.get("start", {}).get(m.name_),
            amplitude=overrides.get("amplitude", {}).get(m.name_),
            duration=overrides.get("duration"),
            t=t,
        )
        for m in models
    ]
    ex = Executor(models, **overrides)
    Y = np.array([ex.step(dt) for _ in range(t.size - 1)])
    R = np.column_stack([r.y[1:] for r in refs])
    assert_close(Y, R, atol=1e-9, what="positions")
    assert_close(ex.velocity, [r.yd[-1] for r in refs], atol=1e-9, rtol=1e-9, what="velocity")
    acc = [r.ydd[-1] for r in refs]
    assert_close(ex.acceleration, acc, atol=1e-8, rtol=1e-9, what="acceleration")
    assert ex.done and ex.t == pytest.approx(duration)


@pytest.mark.parametrize("duration", [None, 0.7, 2.3])
def test_coarse_steps_are_substepped_as_the_rollout(models, duration) -> None:
    """On its default grid (400 Hz, stretched) the rollout takes 2 substeps per sample."""
    ex = Executor(models, duration=duration)
    refs = [m.rollout(duration=duration) for m in models]
    dt = float(refs[0].t[1] - refs[0].t[0])
    Y = np.array([ex.step(dt) for _ in range(refs[0].t.size - 1)])
    R = np.column_stack([r.y[1:] for r in refs])
    assert_close(Y, R, atol=1e-9, what="positions")


def _moved_goal_run(models, dt=0.001, when=0.4, new_goal=0.75):
    ex = Executor(models[:1])
    Y, V, A = [], [], []
    while not ex.done or ex.t < 2.5:
        if abs(ex.t - when) < dt / 2:
            ex.set_goal({"x": new_goal})
        Y.append(ex.step(dt)[0])
        V.append(ex.velocity[0])
        A.append(ex.acceleration[0])
    return ex, np.array(Y), np.array(V), np.array(A)


def test_a_moved_goal_is_reached_without_a_jump(models) -> None:
    dt = 0.001
    ex, Y, V, A = _moved_goal_run(models, dt=dt)
    acc_limit = np.abs(A).max()
    # velocity change per step bounded by the acceleration (no jump), position likewise
    assert np.abs(np.diff(V)).max() <= 1.01 * acc_limit * dt
    assert np.abs(np.diff(Y)).max() <= 1.01 * np.abs(V).max() * dt
    # the acceleration itself is continuous: its change per step stays far below its range
    assert np.abs(np.diff(A)).max() < 0.05 * np.ptp(A)
    assert abs(Y[-1] - 0.75) < 1e-3
    assert ex.goals == {"x": 0.75}


def test_a_goal_set_to_its_value_changes_nothing(models) -> None:
    a, b = Executor(models), Executor(models)
    for k in range(300):
        if k == 100:
            b.set_goal({"x": a.goals["x"]})
        assert_close(b.step(0.002), a.step(0.002), atol=1e-12, what=f"step {k}")


def test_set_duration_keeps_position_and_velocity(models) -> None:
    ex = Executor(models)
    for _ in range(200):
        ex.step(0.001)
    y, v = ex.position, ex.velocity
    ex.set_duration(2.0)
    assert_close(ex.position, y, atol=0, what="position")
    assert_close(ex.velocity, v, atol=1e-12, what="velocity")
    v_before = ex.velocity
    ex.step(0.001)
    assert np.all(np.abs(ex.velocity - v_before) <= 1.05 * np.abs(ex.acceleration) * 1e-3 + 1e-9)
    phase = ex.phase
    ex.step(0.001)
    assert ex.phase - phase == pytest.approx(0.001 / 2.0, rel=1e-9)


def test_phase_stopping_slows_the_phase(models) -> None:
    ex = Executor(models, phase_stopping_gain=1e4)
    ex.step(0.001, error=0.01)  # 1 cm: half rate
    assert ex.phase == pytest.approx(0.5 * 0.001 / 1.0, rel=1e-12)
    p = ex.phase
    ex.step(0.001, error=[0.0, 0.03, 0.04])  # |e| = 5 cm: rate 1 / 26
    assert ex.phase - p == pytest.approx(0.001 / 26.0, rel=1e-12)
    p = ex.phase
    ex.step(0.001, error=0.0)
    assert ex.phase - p == pytest.approx(0.001, rel=1e-12)


def test_phase_stopping_continues_the_same_motion(models) -> None:
    """Stepping with a tiny error follows the same path as without, only marginally later."""
    a, b = Executor(models), Executor(models)
    for _ in range(200):
        a.step(0.002)
        b.step(0.002, error=1e-6)
    assert_close(b.position, a.position, atol=1e-6, what="positions")


def test_constant_coupling_shifts_the_rest_point(models) -> None:
    m = models[0]
    c = 0.5  # [units/s^2]
    ex = Executor([m], coupling=lambda t, y, yd: np.array([c]))
    while ex.t < 4.0:
        ex.step(0.004)
    # at rest: 0 = alpha beta (g - y) + tau^2 c  ->  y = g + 4 tau^2 c / alpha^2
    assert ex.position[0] == pytest.approx(m.goal_ + 4 * c / m.alpha_z**2, abs=1e-7)
    assert ex.acceleration[0] == pytest.approx(0.0, abs=1e-6)


def test_coupling_errors_are_wrapped(models) -> None:
    def broken(t, y, yd):
        raise RuntimeError("sensor offline")

    ex = Executor(models, coupling=broken)
    with pytest.raises(CouplingError, match="RuntimeError: sensor offline"):
        ex.step(0.001)
    ex.coupling = lambda t, y, yd: np.zeros(2)
    with pytest.raises(CouplingError, match=r"3 finite accelerations .*shape \(2,\)"):
        ex.step(0.001)
    ex.coupling = lambda t, y, yd: np.array([0.0, np.nan, 0.0])
    with pytest.raises(CouplingError, match="non-finite"):
        ex.step(0.001)


@pytest.mark.parametrize("dt", [0.0, -0.001, float("nan"), float("inf"), "0.001", None, True])
def test_bad_steps_are_refused(models, dt) -> None:
    ex = Executor(models)
    with pytest.raises(InvalidStepError, match="dt must be"):
        ex.step(dt)  # type: ignore[arg-type]


def test_bad_goals_and_errors_are_refused(models) -> None:
    ex = Executor(models)
    with pytest.raises(NamesMismatchError, match=r"unknown dimensions \['w'\].*\['x', 'y', 'z'\]"):
        ex.set_goal({"w": 0.2})
    with pytest.raises(InvalidParameterError, match="finite"):
        ex.set_goal({"x": float("nan")})
    with pytest.raises(InvalidParameterError, match="duration"):
        ex.set_duration(-1.0)
    with pytest.raises(InvalidStepError, match="error must be"):
        ex.step(0.001, error=[0.1, 0.2])
    with pytest.raises(InvalidStepError, match=">= 0"):
        ex.step(0.001, error=-0.1)
    with pytest.raises(NamesMismatchError, match="unknown"):
        Executor(models, goal={"q": 1.0})
    with pytest.raises(ToolboxError, match="not fitted"):
        Executor([DiscreteDMP()])


def test_stepping_after_done_holds_the_goal(models) -> None:
    ex = Executor(models[:1], goal={"x": 0.6})
    ex.run(0.001)
    assert ex.done
    Y = ex.run(0.001, duration=3.0)
    assert abs(Y[-1, 0] - 0.6) < 1e-6
    assert np.all(np.isfinite(Y))
    assert np.abs(np.diff(Y[-1000:, 0])).max() < 1e-9


class _TurnAboutZ:
    """A stand-in orientation stepper: turns about z at a constant rate until t = duration."""

    def __init__(self, rate: float = 0.8, duration: float = 1.0) -> None:
        self.rate, self.duration, self.t = rate, duration, 0.0
        self.goals: list = []
        self._update()

    def _update(self) -> None:
        half = 0.5 * self.rate * self.t
        self.q = np.array([np.cos(half), 0.0, 0.0, np.sin(half)])
        self.velocity = np.array([0.0, 0.0, self.rate])
        self.acceleration = np.zeros(3)

    @property
    def done(self) -> bool:
        return self.t >= self.duration - 1e-12

    def step(self, dt: float) -> np.ndarray:
        self.t += dt
        self._update()
        return self.q.copy()

    def set_goal(self, goal) -> None:
        self.goals.append(tuple(goal))

    def set_duration(self, duration: float) -> None:
        self.duration = duration


def test_an_orientation_part_fills_the_quaternion_columns(models) -> None:
    columns = ("x", "qw", "qx", "qy", "qz", "y", "z")
    part = _TurnAboutZ()
    ex = Executor(models, orientation=part, columns=columns)
    plain = Executor(models)
    assert ex.names == columns and ex.scalar_names == ("x", "y", "z")
    dt = 0.002
    for _ in range(100):
        y = ex.step(dt)
        ref = plain.step(dt)
    assert_close(y[[0, 5, 6]], ref, atol=0, what="scalar columns")
    assert_close(y[1:5], part.q, atol=0, what="quaternion columns")
    # dq/dt from the angular velocity agrees with the quaternion's finite difference
    q_before = ex.position[1:5]
    qd = ex.velocity[1:5]
    ex.step(1e-6)
    assert_close((ex.position[1:5] - q_before) / 1e-6, qd, atol=1e-6, what="dq/dt")
    assert_close(ex.acceleration[1:5], -0.25 * 0.8**2 * ex.position[1:5], atol=1e-12, what="q''")
    ex.set_goal({"q": (1.0, 0.0, 0.0, 0.0), "x": 0.5})
    assert part.goals == [(1.0, 0.0, 0.0, 0.0)] and ex.goals["x"] == 0.5
    ex.set_duration(2.0)
    assert part.duration == 2.0
    p_time = part.t
    ex.step(0.001, error=0.01)  # phase stopping halves the rate: the orientation waits too
    assert part.t - p_time == pytest.approx(0.0005, rel=1e-9)
    with pytest.raises(NamesMismatchError, match="permutation"):
        Executor(models, orientation=_TurnAboutZ(), columns=("x", "y", "z"))
    with pytest.raises(InvalidParameterError, match="stepper"):
        Executor(models, orientation=object())  # type: ignore[arg-type]


def test_skill_executor_reproduces_generalize(models) -> None:
    from toolbox.skill import DimensionSkill, Skill, Verification

    dims = [
        DimensionSkill(
            m.name_,
            m,
            cost=0.0,
            verification=Verification((1.0,), (1.0,), 0.01, True, (m.pattern,), True, m.pattern),
        )
        for m in models
    ]
    skill = Skill(tuple(dims), models[0].t_)
    kw = {"goal": {"x": 0.6}, "amplitude": {"y": 1.3}, "duration": 2.0}
    ref = skill.generalize(**kw)
    ex = skill.executor(**kw)
    dt = float(ref.t[1] - ref.t[0])
    assert ex.names == skill.names
    Y = np.array([ex.step(dt) for _ in range(ref.t.size - 1)])
    assert_close(Y, ref.Y[1:], atol=1e-9, what="positions")
    with pytest.raises(InvalidParameterError, match="rhythmic dimensions only"):
        skill.executor(amplitude={"x": 2.0})


def test_a_skill_with_an_orientation_steps_its_quaternion_columns(models) -> None:
    from scipy.spatial.transform import Rotation

    from toolbox.dmp import DiscreteQuaternionDMP
    from toolbox.skill import DimensionSkill, Skill, Verification
    from toolbox.skill.orientation_skill import OrientationSkill

    t = models[0].t_  # 401 samples over 1 s: 2.5 ms, 2 substeps per sample
    angle = np.radians(60.0) * (t / t[-1]) ** 2 * (3 - 2 * t / t[-1])
    q = Rotation.from_rotvec(np.outer(angle, [0.0, 0.3, 1.0]) / np.hypot(0.3, 1.0))
    quat = DiscreteQuaternionDMP(25.0, 30).fit(t, q.as_quat(scalar_first=True))

    def ver(p: str) -> Verification:
        return Verification((1.0,), (1.0,), 0.01, True, (p,), True, p)

    dims = [DimensionSkill(m.name_, m, cost=0.0, verification=ver(m.pattern)) for m in models]
    skill = Skill(tuple(dims), t, orientation=OrientationSkill(quat, 0.0, ver("discrete")))
    assert skill.names == ("x", "y", "z", "qw", "qx", "qy", "qz")
    g = Rotation.from_euler("z", 40, degrees=True).as_quat(scalar_first=True)
    ref = skill.generalize(goal={"x": 0.6, "q": tuple(g)})
    ex = skill.executor(goal={"x": 0.6, "q": tuple(g)})
    assert ex.names == skill.names
    Y = np.array([ex.step(0.0025) for _ in range(t.size - 1)])
    assert_close(Y[:, :3], ref.Y[1:, :3], atol=1e-9, what="positions")
    assert_close(Y[:, 3:], ref.Y[1:, 3:], atol=1e-9, what="quaternion")
    assert_close(np.linalg.norm(Y[:, 3:], axis=1), np.ones(t.size - 1), atol=1e-12, what="|q|")
    with pytest.raises(InvalidParameterError, match="rhythmic orientation only"):
        skill.executor(amplitude={"q": 2.0})


def test_the_lean_quaternion_part_equals_the_models_stepper() -> None:
    from scipy.spatial.transform import Rotation

    from toolbox.dmp import DiscreteQuaternionDMP
    from toolbox.execution.orientation import QuaternionPart

    t = np.linspace(0.0, 1.0, 401)
    angle = np.radians(60.0) * t**2 * (3 - 2 * t)
    q = Rotation.from_rotvec(np.outer(angle, [0.0, 0.3, 1.0]) / np.hypot(0.3, 1.0))
    model = DiscreteQuaternionDMP(25.0, 30).fit(t, q.as_quat(scalar_first=True))
    ref, lean = model.stepper(), QuaternionPart(model)
    g2 = Rotation.from_euler("z", 150, degrees=True).as_quat(scalar_first=True)
    for k in range(500):
        if k == 100:
            ref.set_goal(g2)
            lean.set_goal(g2)
        if k == 300:
            ref.set_duration(1.5)
            lean.set_duration(1.5)
        assert_close(lean.step(0.002), ref.step(0.002), atol=1e-12, what=f"q at step {k}")
    assert_close(lean.velocity, ref.velocity, atol=1e-10, what="omega")
    assert_close(lean.acceleration, ref.acceleration, atol=1e-9, what="omega dot")
    assert lean.done == ref.done
