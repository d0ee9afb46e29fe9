import json

import numpy as np
import pytest
from test_robot_helpers import robot

from toolbox.robot import (
    Robot,
    RobotConfigError,
    UnknownNameError,
    available_robots,
    load_config,
    solve_ik,
)


def test_available_robots():
    assert {"ur5", "panda"} <= set(available_robots())


@pytest.mark.parametrize("name,nq,tcp", [("ur5", 6, "tool0"), ("panda", 7, "panda_hand_tcp")])
def test_models_load(name, nq, tcp):
    r = Robot.load(name)
    assert r.nq == nq and r.tcp_frame == tcp
    assert r.home.shape == (nq,)
    assert np.all(r.home >= r.lower) and np.all(r.home <= r.upper)
    assert np.all(r.velocity_limit > 0)


def test_unknown_names_list_valid_ones():
    with pytest.raises(UnknownNameError, match=r"available: .*ur5"):
        load_config("no_such_robot")
    with pytest.raises(UnknownNameError, match="valid: table, whiteboard"):
        load_config("ur5").task_frame("ceiling")


def test_malformed_config(tmp_path):
    bad = tmp_path / "config.json"
    bad.write_text("{not json")
    with pytest.raises(RobotConfigError, match="not valid JSON"):
        load_config(bad)
    raw = json.loads(
        load_config.__globals__["ROBOTS_DIR"].joinpath("ur5", "config.json").read_text()
    )
    raw["home"] = [0.0, 1.0]
    bad.write_text(json.dumps(raw))
    with pytest.raises(RobotConfigError, match="home"):
        Robot.load(bad)
    del raw["tool_frame"]
    bad.write_text(json.dumps(raw))
    with pytest.raises(RobotConfigError, match="missing key 'tool_frame'"):
        load_config(bad)


def test_whiteboard_frame_axes():
    """x right (seen from the robot: -y_base), y up (z_base), z towards the robot (-x_base)."""
    frame = robot().task_frame("whiteboard")
    np.testing.assert_allclose(frame.rotation, [[0, 0, -1], [-1, 0, 0], [0, 1, 0]], atol=1e-12)
    # the default tool axis points into the board
    np.testing.assert_allclose(robot().tool_rotation("whiteboard")[:, 2], [1, 0, 0], atol=1e-12)


def test_whiteboard_working_area_reachable():
    """Every corner and the centre of x in [0.05, 0.55], y in [0.05, 0.40] with the tool normal."""
    r = robot()
    for x in (0.05, 0.3, 0.55):
        for y in (0.05, 0.225, 0.40):
            t = np.linspace(0.0, 2.0, 201)
            start = np.array([0.3, 0.225, 0.0])
            P = start + (t / 2.0)[:, None] * (np.array([x, y, 0.0]) - start)
            res = solve_ik(r, t, P, task_frame="whiteboard")
            assert res.position_error.max() < 1e-4


def test_table_reachable_pointing_down():
    r = robot("ur5", "table")
    for x in (-0.2, 0.2):
        for y in (-0.2, 0.2):
            for z in (0.05, 0.30):
                t = np.linspace(0.0, 2.0, 201)
                start = np.array([0.0, 0.0, 0.15])
                P = start + (t / 2.0)[:, None] * (np.array([x, y, z]) - start)
                res = solve_ik(r, t, P, task_frame="table")
                assert res.position_error.max() < 1e-4
                _, rot = r.tcp_path(res.trajectory.q[-1:])
                assert rot[0, :, 2] @ np.array([0, 0, -1.0]) > 0.9999  # tool axis down


def test_panda_whiteboard_corners_and_mujoco_agree():
    import mujoco

    from toolbox.robot import Scene

    r = robot("panda", "whiteboard")
    assert r.nq == 7 and r.tcp_frame == "eraser_tcp"
    start = np.array([0.3, 0.225, 0.0])
    for x, y in ((0.05, 0.05), (0.55, 0.05), (0.05, 0.40), (0.55, 0.40)):
        t = np.linspace(0.0, 2.0, 101)
        P = start + (t / 2.0)[:, None] * (np.array([x, y, 0.0]) - start)
        res = solve_ik(r, t, P, task_frame="whiteboard")
        assert res.position_error.max() < 1e-3  # a corner is near joint limits
    scene = Scene(r, "whiteboard")
    scene.data.qpos[scene.qpos_index] = res.trajectory.q[-1]
    mujoco.mj_kinematics(scene.model, scene.data)
    pos, _ = r.tcp_path(res.trajectory.q[-1:])
    assert np.abs(scene.data.site_xpos[scene.tcp_site] - pos[0]).max() < 1e-6


def _wipe(mode: int, duration: float = 3.6, rate: float = 250.0):
    """A wiping path like the demonstrations' at their speed: strokes of 1.2 s, +-8 cm, 0.42 m/s."""
    t = np.arange(round(duration * rate) + 1) / rate
    sweep = 0.22 + 0.3 * (t / duration)  # across the area, as the discrete dimension does
    stroke = 0.08 * np.sin(2 * np.pi * t / 1.2)
    x, y = (sweep, 0.32 + stroke) if mode == 1 else (0.22 + stroke, 0.38 - 0.3 * (t / duration))
    return t, np.column_stack([x, y, np.full_like(t, -0.002)])


@pytest.mark.parametrize("mode", [1, 2])
def test_panda_wipes_the_board_inside_its_limits_with_margin(mode):
    # the board lies flat in front of the Panda: the wiping strokes keep every joint at least
    # 0.3 rad from its position limits and below 95 % of its velocity limit
    r = robot("panda", "whiteboard")
    t, P = _wipe(mode)
    q = solve_ik(r, t, P, task_frame="whiteboard").trajectory.q
    margin = np.minimum(q - r.lower, r.upper - q).min()
    speed = (np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None] / r.velocity_limit).max()
    assert margin >= 0.3, margin
    assert speed <= 0.95, speed
