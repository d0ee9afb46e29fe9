import numpy as np
import pytest
from test_robot_helpers import board_path, robot

from toolbox.robot import GraspEvent, JointTrajectory, Scene, SceneError, check_trajectory, solve_ik


@pytest.fixture(scope="module")
def whiteboard():
    return Scene(robot(), "whiteboard")


@pytest.fixture(scope="module")
def table():
    return Scene(robot("ur5", "table"), "table")


def test_feasible_wipe_passes_and_touches(whiteboard):
    r = robot()
    t, P = board_path(duration=2.0, rate=500.0, depth=0.002)
    res = solve_ik(r, t, P, task_frame="whiteboard")
    rep = check_trajectory(whiteboard, res.trajectory, target_positions=res.target_positions)
    assert rep.passed, rep.summary()
    assert rep.tracking_error < 0.01
    assert rep.path_error < 0.005
    assert rep.touching.mean() > 0.99  # the eraser stays on the board
    assert not rep.collisions
    assert rep.tool_positions.shape == (rep.t.size, 3)
    assert "PASS" in rep.summary()


def test_planted_collision_is_detected(table):
    """Drive the gripper 3 cm into the table top: a collision, and the verdict fails."""
    r = robot("ur5", "table")
    t = np.linspace(0.0, 1.0, 501)
    P = np.column_stack([np.zeros_like(t), np.full_like(t, 0.05), 0.10 - 0.13 * t])
    res = solve_ik(r, t, P, task_frame="table")
    rep = check_trajectory(table, res.trajectory)
    assert not rep.passed
    pairs = {(c.geom1, c.geom2) for c in rep.collisions}
    assert any("table_top" in a + b and "tool" in (a, b) for a, b in pairs), pairs
    assert any("collision" in reason for reason in rep.reasons)


def test_planted_limit_violations_are_detected(whiteboard):
    r = robot()
    q0 = r.start_configuration("whiteboard")
    t = np.linspace(0.0, 0.5, 251)
    q = np.tile(q0, (t.size, 1))
    q[125:, 0] += 0.5  # a 0.5 rad jump in 2 ms: far above 3.15 rad/s
    rep = check_trajectory(Scene(r, None), JointTrajectory(t, q, r.joint_names))
    assert rep.velocity_limit_violations > 0
    assert any("velocity" in reason for reason in rep.reasons)
    q = np.tile(q0, (t.size, 1))
    q[:, 2] = np.linspace(q0[2], np.pi + 0.2, t.size)  # elbow beyond +pi
    rep = check_trajectory(Scene(r, None), JointTrajectory(t, q, r.joint_names))
    assert rep.position_limit_violations > 0 and not rep.passed


def test_weld_grasp_carries_a_box(table):
    """Attach box_0 under the gripper, lift 10 cm, release: the box moved up with the tool."""
    r = robot("ur5", "table")
    table.reset(r.start_configuration("table"))
    t = np.linspace(0.0, 1.5, 751)
    z = 0.05 + np.clip(t - 0.25, 0.0, 1.0) * 0.10  # above the box top, then up 10 cm
    P = np.column_stack([np.full_like(t, -0.15), np.full_like(t, -0.15), z])
    res = solve_ik(r, t, P, task_frame="table")
    rep = check_trajectory(table, res.trajectory, grasps=[GraspEvent(0.2, "box_0", True)])
    assert rep.boxes["box_0"][2] == pytest.approx(0.025 + 0.10, abs=0.005)
    np.testing.assert_allclose(rep.boxes["box_1"], [0.15, -0.15, 0.025], atol=1e-3)
    # a placed box keeps its place through the reset of the next check
    table.place_box("box_3", [0.1, 0.0, 0.025])
    rep = check_trajectory(table, res.trajectory)
    np.testing.assert_allclose(rep.boxes["box_3"], [0.1, 0.0, 0.025], atol=1e-3)
    np.testing.assert_allclose(rep.boxes["box_0"], [-0.15, -0.15, 0.025], atol=1e-3)  # not grasped
    with pytest.raises(SceneError, match="outside the trajectory"):
        check_trajectory(table, res.trajectory, grasps=[GraspEvent(5.0, "box_0", True)])


def test_wiped_fraction_of_a_stroke(whiteboard):
    """Up-and-down strokes 4 cm apart with a 12 x 6 cm eraser wipe the square between them."""
    from toolbox.robot import wiped_fraction

    r = robot()
    t = np.linspace(0.0, 4.0, 2001)
    x = 0.15 + 0.2 * t / 4.0
    y = 0.2 + 0.12 * np.sin(np.pi * t / 0.8) ** 2 - 0.06  # up and down every 0.8 s
    P = np.column_stack([x, y + 0.06, np.full_like(t, -0.002)])
    res = solve_ik(r, t, P, task_frame="whiteboard")
    rep = check_trajectory(whiteboard, res.trajectory)
    assert rep.passed, rep.summary()
    assert wiped_fraction(rep, r, (0.15, 0.18, 0.35, 0.34)) > 0.99  # y swept: [0.17, 0.35]
    assert wiped_fraction(rep, r, (0.15, 0.18, 0.35, 0.40)) < 0.9  # above the strokes
    assert wiped_fraction(rep, r, (0.45, 0.0, 0.55, 0.1)) == 0.0  # never went there


def test_planted_self_collision_is_detected():
    """Fold the elbow to 2.9 rad: the wrist runs into the upper arm and the shoulder."""
    r = robot("ur5", None)
    t = np.linspace(0.0, 1.0, 501)
    q = np.tile([0.0, -1.57, 1.5, 0.0, 0.0, 0.0], (t.size, 1))
    q[:, 2] = np.linspace(1.5, 2.9, t.size)
    rep = check_trajectory(Scene(r, None), JointTrajectory(t, q, r.joint_names))
    assert not rep.passed
    links = {"shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link"}
    assert any({c.geom1, c.geom2} <= links | {"wrist_3_link", "ee_link"} for c in rep.collisions)
    assert all(c.first_time > 0.3 for c in rep.collisions)  # not at the start, where it is free


def _min_jerk(t, times, way):
    P = np.empty((t.size, 3))
    for i in range(len(times) - 1):
        m = (t >= times[i]) & (t <= times[i + 1])
        s = (t[m] - times[i]) / (times[i + 1] - times[i])
        P[m] = way[i] + (10 * s**3 - 15 * s**4 + 6 * s**5)[:, None] * (way[i + 1] - way[i])
    return P


def test_stack_one_box_on_another(table):
    """Grasp box_0 (weld), carry it over box_1, lower, release: it rests on box_1, no collision."""
    r = robot("ur5", "table")
    way = np.array(
        [
            [-0.15, -0.15, 0.05],  # on box_0's top face
            [-0.15, -0.15, 0.05],  # grasp (t = 0.2 s)
            [-0.15, -0.15, 0.17],
            [0.15, -0.15, 0.17],
            [0.15, -0.15, 0.1005],  # box_0 on box_1's top
            [0.15, -0.15, 0.1005],  # release (t = 4.2 s)
            [0.15, -0.15, 0.2],
        ]
    )
    t = np.linspace(0.0, 5.0, 1251)
    P = _min_jerk(t, [0, 0.3, 1.3, 3.0, 4.0, 4.3, 5.0], way)
    res = solve_ik(r, t, P, task_frame="table")
    grasps = [GraspEvent(0.2, "box_0", True), GraspEvent(4.2, "box_0", False)]
    rep = check_trajectory(table, res.trajectory, grasps=grasps)
    assert rep.passed, rep.summary()
    np.testing.assert_allclose(rep.boxes["box_0"], [0.15, -0.15, 0.075], atol=3e-3)
    np.testing.assert_allclose(rep.boxes["box_1"], [0.15, -0.15, 0.025], atol=1e-3)
