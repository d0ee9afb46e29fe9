import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from test_robot_helpers import board_path, robot

from toolbox.exceptions import InvalidParameterError, UnreachableError
from toolbox.robot import Scene, solve_ik
from toolbox.robot.ik import PoseSolver

#: solve_ik's outputs at b167275, before its update was factored into PoseSolver
REFERENCE = Path(__file__).parent / "data" / "ik_reference.npz"


def test_fk_of_solution_matches_target_under_1mm():
    r = robot()
    t, P = board_path()
    res = solve_ik(r, t, P, task_frame="whiteboard")
    pos, rot = r.tcp_path(res.trajectory.q)
    assert np.linalg.norm(pos - res.target_positions, axis=1).max() < 1e-3
    assert res.position_error.max() < 1e-3
    # orientation held: tool axis into the board
    cos = np.einsum("ti,i->t", rot[:, :, 2], r.tool_rotation("whiteboard")[:, 2])
    assert np.arccos(np.clip(cos, -1, 1)).max() < 1e-2
    # one or two updates per sample after the first (warm start)
    assert res.iterations[1:].mean() <= 2.0


def test_pinocchio_matches_mujoco_kinematics():
    """Same URDF in both: TCP positions agree to 1e-6 m on random configurations."""
    r = robot()
    scene = Scene(r, "whiteboard")
    rng = np.random.default_rng(0)
    import mujoco

    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, r.nq)
        scene.data.qpos[scene.qpos_index] = q
        mujoco.mj_kinematics(scene.model, scene.data)
        pos, rot = r.tcp_path(q[None])
        assert np.abs(scene.data.site_xpos[scene.tcp_site] - pos[0]).max() < 1e-6
        assert np.abs(scene.data.site_xmat[scene.tcp_site].reshape(3, 3) - rot[0]).max() < 1e-6


def test_jacobian_matches_finite_differences():
    r = robot()
    q = r.start_configuration("whiteboard")
    J = pin.computeFrameJacobian(r.model, r.data, q, r.tcp_id, pin.LOCAL_WORLD_ALIGNED)
    h = 1e-6
    p0 = r.tcp_pose(q).translation
    for j in range(r.nq):
        dq = np.zeros(r.nq)
        dq[j] = h
        np.testing.assert_allclose((r.tcp_pose(q + dq).translation - p0) / h, J[:3, j], atol=1e-5)


def test_velocity_and_position_limits_respected():
    r = robot()
    t, P = board_path(duration=2.0, rate=200.0)
    res = solve_ik(r, t, P, task_frame="whiteboard")
    q = res.trajectory.q
    assert np.all(q >= r.lower) and np.all(q <= r.upper)
    step = np.abs(np.diff(q, axis=0))
    assert np.all(step <= r.velocity_limit * np.diff(t)[:, None] + 1e-12)  # no branch flip either
    assert step.max() < 0.05


def test_too_fast_path_is_unreachable_at_its_timing():
    """The same stroke in 0.05 s needs more than the joint velocity limits allow."""
    r = robot()
    t, P = board_path(duration=2.0, rate=500.0)
    with pytest.raises(UnreachableError, match="velocity limits") as info:
        solve_ik(r, t / 40.0, P, task_frame="whiteboard")
    assert info.value.samples and len(info.value.samples) == len(info.value.distances)
    # the message names the joints that hit their limit and the limit's value
    named = re.findall(r"(\w+) at its velocity limit ([\d.]+) rad/s", str(info.value))
    assert named, str(info.value)
    for joint, limit in named:
        j = r.joint_names.index(joint)
        assert float(limit) == pytest.approx(r.velocity_limit[j], rel=1e-2)


def test_unreachable_samples_listed_with_distances():
    r = robot()
    t = np.linspace(0.0, 4.0, 401)
    P = np.column_stack(
        [np.full_like(t, 0.3), np.full_like(t, 0.2), np.linspace(0.0, -2.0, t.size)]
    )
    with pytest.raises(UnreachableError) as info:
        solve_ik(r, t, P, task_frame="whiteboard")  # 2 m behind the board: out of reach
    err = info.value
    assert err.samples[0] > 0 and err.samples[-1] == t.size - 1
    assert max(err.distances) > 0.5  # the last samples are far away
    assert "samples" in str(err) and "out of reach" in str(err)


def test_per_sample_rotations_and_bad_inputs():
    r = robot()
    t, P = board_path(duration=1.0, rate=100.0)
    angle = 0.2 * np.sin(2 * np.pi * t)
    Rz = np.stack([pin.rpy.rpyToMatrix(np.pi, 0.0, a) for a in angle])
    res = solve_ik(r, t, P, Rz, task_frame="whiteboard")
    assert res.orientation_error.max() < 1e-2
    with pytest.raises(InvalidParameterError, match="shape"):
        solve_ik(r, t, P[:, :2], task_frame="whiteboard")
    with pytest.raises(InvalidParameterError, match="orthonormal"):
        solve_ik(r, t, P, 2 * np.eye(3), task_frame="whiteboard")
    with pytest.raises(InvalidParameterError, match="rows"):
        solve_ik(r, t[:-1], P, task_frame="whiteboard")


def _repeated_stroke(cycles: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """``cycles`` times the same closed board stroke of 2 s, slowed 10x (no velocity clipping)."""
    t, P = board_path(duration=2.0, rate=250.0)
    T = np.concatenate([t] + [t[1:] + 2.0 * k for k in range(1, cycles)])
    return 10.0 * T, np.vstack([P] + [P[1:]] * (cycles - 1))


def test_redundant_arm_comes_back_to_the_same_configuration_each_cycle():
    # the xArm7 has one joint more than the pose needs: damped least squares alone lets it drift
    # along its self-motion, cycle after cycle; the null-space posture term holds it
    r = robot("xarm7")
    t, P = _repeated_stroke()
    ends = {}
    for gain in (0.0, 0.05):
        res = solve_ik(r, t, P, task_frame="whiteboard", posture_gain=gain)
        assert res.position_error.max() < 1e-3 and res.orientation_error.max() < 1e-2
        q = res.trajectory.q[::500]  # the end of each cycle (the tool at the same point)
        ends[gain] = np.abs(q[2:] - q[1]).max()  # [rad]
    assert ends[0.05] < 1e-3, ends
    assert ends[0.0] > 0.1, ends  # the drift the term removes (0.7 rad per cycle)


def test_six_joint_arm_is_solved_without_the_posture_term():
    r = robot()  # the UR5: no null space
    t, P = board_path(duration=1.0, rate=200.0)
    plain = solve_ik(r, t, P, task_frame="whiteboard", posture_gain=0.0).trajectory.q
    for kwargs in ({}, {"posture": np.zeros(6), "posture_gain": 0.5}):
        q = solve_ik(r, t, P, task_frame="whiteboard", **kwargs).trajectory.q
        assert np.array_equal(q, plain)


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"posture_gain": 1.0}, r"posture_gain must lie in \[0, 1\), got 1.0"),
        ({"posture_gain": -0.1}, "posture_gain must lie in"),
        ({"posture_gain": float("nan")}, "posture_gain must lie in"),
        ({"posture": np.zeros(6)}, r"posture must be 7 finite joint angles, got \(6,\)"),
        ({"posture": np.full(7, np.inf)}, "posture must be 7 finite joint angles"),
    ],
)
def test_bad_posture_is_refused(kwargs, message):
    t, P = board_path(duration=0.2, rate=50.0)
    with pytest.raises(InvalidParameterError, match=message):
        solve_ik(robot("xarm7"), t, P, task_frame="whiteboard", **kwargs)


@pytest.mark.parametrize("case", ["ur5_fast", "panda"])
def test_solutions_are_bit_identical_to_the_code_before_the_factoring(case):
    # ur5_fast: a 0.9 s stroke on which 12 samples are velocity-limited; panda: the posture term
    ref = np.load(REFERENCE)
    name, duration = {"ur5_fast": ("ur5", 0.9), "panda": ("panda", 2.0)}[case]
    t, P = board_path(duration=duration, rate=100.0)
    res = solve_ik(robot(name), t, P, task_frame="whiteboard")
    assert np.array_equal(res.trajectory.q, ref[f"{case}_q"])
    for field in ("position_error", "orientation_error", "iterations", "velocity_limited"):
        assert np.array_equal(getattr(res, field), ref[f"{case}_{field}"]), field
    assert res.velocity_limited.any() == (case == "ur5_fast")  # the window's flag is exercised


def test_unreachable_report_is_bit_identical_to_the_code_before_the_factoring():
    ref = np.load(REFERENCE)
    t, P = board_path(duration=1.5, rate=100.0)  # too fast for the Panda at 15 samples
    with pytest.raises(UnreachableError) as info:
        solve_ik(robot("panda"), t, P, task_frame="whiteboard")
    assert str(info.value) == str(ref["panda_unreachable_message"])
    assert np.array_equal(info.value.samples, ref["panda_unreachable_samples"])
    assert np.array_equal(info.value.configurations, ref["panda_unreachable_configurations"])
    assert np.array_equal(info.value.velocity_limited, ref["panda_unreachable_velocity_limited"])


def test_pose_solver_stays_in_its_velocity_window_and_reports_the_clip():
    r = robot("panda")
    home = r.start_configuration("whiteboard")
    solver = PoseSolver(r, home)
    target = r.tcp_pose(home + 0.3)  # 0.3 rad away in every joint: reachable, far
    step = np.full(r.nq, 0.01)  # [rad]
    res = solver.solve(
        home, target.translation, target.rotation, max_iterations=20,
        position_tolerance=1e-6, orientation_tolerance=1e-5, previous=home, max_step=step,
    )  # fmt: skip
    assert res.velocity_limited and res.iterations == 20
    assert np.abs(res.q - home).max() <= 0.01 + 1e-15
    free = solver.solve(
        home, target.translation, target.rotation, max_iterations=100,
        position_tolerance=1e-6, orientation_tolerance=1e-5,
    )  # fmt: skip
    assert not free.velocity_limited
    assert free.position_error < 1e-6 and free.orientation_error < 1e-5
    pose = r.tcp_pose(free.q)  # the residual reported is the one at the returned configuration
    assert np.linalg.norm(pose.translation - target.translation) == pytest.approx(
        free.position_error, abs=1e-12
    )
    assert np.all(free.q >= r.lower) and np.all(free.q <= r.upper)


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"damping": 0.0}, "damping must be > 0, got 0.0"),
        ({"posture_gain": 1.0}, r"posture_gain must lie in \[0, 1\), got 1.0"),
    ],
)
def test_pose_solver_refuses_bad_parameters(kwargs, message):
    r = robot("panda")
    with pytest.raises(InvalidParameterError, match=message):
        PoseSolver(r, r.start_configuration("whiteboard"), **kwargs)
    with pytest.raises(InvalidParameterError, match=r"posture must be 7 finite joint angles"):
        PoseSolver(r, np.zeros(6))
