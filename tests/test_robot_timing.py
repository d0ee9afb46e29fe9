"""Limit-aware timing: a path too fast for the joints is slowed to the shortest timing allowed."""

from __future__ import annotations

import numpy as np
import pytest
from test_robot_helpers import board_path, robot

from toolbox.cli import main
from toolbox.exceptions import InvalidParameterError, UnreachableError
from toolbox.robot import Scene, check_trajectory, read_joint_csv, solve_ik
from toolbox.robot.timing import TimingError, fit_limits


@pytest.fixture(scope="module")
def fast_path() -> tuple[np.ndarray, np.ndarray]:
    return board_path(duration=0.25, rate=500.0, depth=0.002)  # a 2 s stroke in 0.25 s


def test_a_refused_path_is_slowed_until_it_passes_in_mujoco(fast_path) -> None:
    r = robot()
    t, P = fast_path
    with pytest.raises(UnreachableError, match="velocity limits"):
        solve_ik(r, t, P, task_frame="whiteboard")
    timed = fit_limits(r, t, P, task_frame="whiteboard", acceleration_limit=20.0)
    traj = timed.ik.trajectory
    assert timed.stretch > 1.0 and timed.duration == pytest.approx(0.25 * timed.stretch)
    assert traj.duration == pytest.approx(timed.duration, rel=1e-12)
    qd = np.abs(traj.qd)
    qdd = np.abs(np.gradient(traj.qd, traj.t, axis=0, edge_order=2))
    # within 95 % of each limit, and the binding one is at it (the shortest such timing)
    assert (qd / r.velocity_limit).max() <= 0.95 + 1e-3 and qdd.max() <= 0.95 * 20.0 * 1.02
    j = r.joint_names.index(timed.limiting_joint)
    binding = (
        qd[:, j].max() / (0.95 * r.velocity_limit[j])
        if timed.limiting_kind == "velocity"
        else np.sqrt(qdd[:, j].max() / (0.95 * 20.0))
    )
    assert binding == pytest.approx(1.0, abs=0.02)
    rep = check_trajectory(Scene(r, "whiteboard"), traj, target_positions=timed.ik.target_positions)
    assert rep.passed, rep.summary()


def test_a_feasible_path_keeps_its_timing_unless_faster_is_allowed() -> None:
    r = robot()
    t, P = board_path(duration=4.0, rate=100.0, depth=0.002)
    timed = fit_limits(r, t, P, task_frame="whiteboard")
    assert timed.stretch == 1.0 and timed.limiting_joint is None
    faster = fit_limits(r, t, P, task_frame="whiteboard", allow_faster=True)
    assert faster.stretch < 1.0 and faster.limiting_kind == "velocity"


def test_reach_position_limit_and_duration_are_told_apart(fast_path, monkeypatch) -> None:
    r = robot()
    t = np.linspace(0.0, 1.0, 51)
    far = np.column_stack([np.full_like(t, 2.0), np.zeros_like(t), np.full_like(t, 0.3)])
    with pytest.raises(TimingError, match="out of the robot's reach") as info:
        fit_limits(r, t, far)
    assert info.value.kind == "reach" and info.value.samples[0] == 0
    t, P = fast_path
    with pytest.raises(TimingError, match=r"velocity limit .* more than the accepted 0.5 s"):
        fit_limits(r, t, P, task_frame="whiteboard", max_duration=0.5)
    with pytest.raises(InvalidParameterError, match="acceleration_limit"):
        fit_limits(r, t, P, task_frame="whiteboard", acceleration_limit=[1.0, 2.0])
    q0 = r.start_configuration("whiteboard")
    lower, upper = r.lower.copy(), r.upper.copy()
    lower[0], upper[0] = q0[0] - 0.02, q0[0] + 0.02  # the base barely turns
    monkeypatch.setattr(r, "lower", lower)  # the robot is shared: restored after the test
    monkeypatch.setattr(r, "upper", upper)
    tb, Pb = board_path(duration=2.0, rate=50.0, depth=0.002)
    with pytest.raises(TimingError, match="shoulder_pan_joint beyond its position limit") as info:
        fit_limits(r, tb, Pb, task_frame="whiteboard")
    assert info.value.kind == "position limit" and info.value.joint == "shoulder_pan_joint"


def test_to_joints_fit_limits_on_the_command_line(tmp_path, capsys, fast_path) -> None:
    t, P = fast_path
    path = tmp_path / "fast.csv"
    np.savetxt(path, np.column_stack([t, P]), delimiter=",", header="t,x,y,z", comments="")
    out = tmp_path / "joints.csv"
    argv = ["to-joints", str(path), "--task-frame", "whiteboard", "-o", str(out), "--quiet"]
    assert main(argv) == 2 and not out.exists()
    assert main([*argv, "--fit-limits"]) == 0
    text = capsys.readouterr().out
    assert "set by the velocity limit of" in text
    assert read_joint_csv(out).duration > 0.25
    check = ["check", str(out), "--robot", "ur5", "--scene", "whiteboard", "--quiet"]
    assert main(check) == 0


def test_a_path_just_too_fast_is_timed_from_its_unclipped_speeds() -> None:
    # at its own timing the UR5 follows this stroke within tolerance only because the velocity
    # limits clip its steps (the joints need 1.02 x their limits); speeds read off that clipped
    # path sit at the limit, so a stretch of 1 / 0.95 from them would leave 0.97 of a limit
    r = robot()
    t, P = board_path(duration=0.9236, rate=500.0, depth=0.002)
    assert solve_ik(r, t, P, task_frame="whiteboard").velocity_limited.any()
    timed = fit_limits(r, t, P, task_frame="whiteboard")
    traj = timed.ik.trajectory
    assert not timed.ik.velocity_limited.any()
    need = (np.abs(np.diff(traj.q, axis=0)) / np.diff(traj.t)[:, None] / r.velocity_limit).max()
    assert need == pytest.approx(0.95, abs=2e-3), need
    assert timed.stretch == pytest.approx(1.02 / 0.95, rel=5e-3)
