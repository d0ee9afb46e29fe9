"""The third bundled arm, the xArm7 (its config names an example-robot-data URDF): reach, check."""

from __future__ import annotations

import numpy as np
import pytest
from test_robot_helpers import robot

from toolbox.robot import Scene, check_trajectory, solve_ik


def _stroke(start: np.ndarray, end: np.ndarray, n: int = 101) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, 2.0, n)
    return t, start + (t / 2.0)[:, None] * (end - start)


def test_xarm7_whiteboard_area_reachable_away_from_joint_limits() -> None:
    r = robot("xarm7", "whiteboard")
    assert r.nq == 7 and r.tcp_frame == "eraser_tcp"
    start = np.array([0.3, 0.225, 0.0])
    for x in (0.05, 0.3, 0.55):
        for y in (0.05, 0.225, 0.40):
            t, P = _stroke(start, np.array([x, y, 0.0]))
            res = solve_ik(r, t, P, task_frame="whiteboard")
            assert res.position_error.max() < 1e-4
            q = res.trajectory.q
            assert np.minimum(q - r.lower, r.upper - q).min() > 0.2  # [rad]


def test_xarm7_wipe_passes_the_mujoco_check() -> None:
    r = robot("xarm7", "whiteboard")
    t = np.arange(1001) / 250.0
    P = np.column_stack(
        [
            0.3 + 0.2 * np.sin(2 * np.pi * t / 4.0),
            0.2 + 0.1 * np.sin(2 * np.pi * t / 2.0),
            np.full_like(t, -0.002),  # a 2 mm press
        ]
    )
    res = solve_ik(r, t, P, task_frame="whiteboard")
    report = check_trajectory(
        Scene(r, "whiteboard"), res.trajectory, target_positions=res.target_positions
    )
    assert report.passed, report.summary()
    assert np.mean(report.touching) > 0.95


@pytest.mark.parametrize("x,y", [(-0.2, -0.2), (0.2, 0.2)])
def test_xarm7_table_reachable_pointing_down(x: float, y: float) -> None:
    r = robot("xarm7", "table")
    t, P = _stroke(np.array([0.0, 0.0, 0.15]), np.array([x, y, 0.05]))
    res = solve_ik(r, t, P, task_frame="table")
    assert res.position_error.max() < 1e-4
    _, rot = r.tcp_path(res.trajectory.q[-1:])
    assert rot[0, :, 2] @ np.array([0, 0, -1.0]) > 0.9999


def _readme_wipe(mode: int, duration: float = 4.0, rate: float = 250.0):
    """A wipe like the README's generalised path, at its speed: strokes of +-11.6 cm every 1.21 s
    while the other dimension sweeps 0.3 m (mode 1: strokes up and down; mode 2: across)."""
    t = np.arange(round(duration * rate) + 1) / rate
    sweep = 0.3 * (0.5 - 0.5 * np.cos(np.pi * t / duration))
    stroke = 0.116 * np.sin(2 * np.pi * t / 1.21)
    x, y = (0.1 + sweep, 0.23 + stroke) if mode == 1 else (0.3 + stroke, 0.4 - sweep)
    return t, np.column_stack([x, y, np.zeros_like(t)])


@pytest.mark.parametrize("mode", [1, 2])
def test_xarm7_wipes_at_full_speed_away_from_its_limits(mode: int) -> None:
    # the board 0.6 m in front and the IK's null-space posture keep the wrist and shoulder away
    # from their singular configurations: at full speed every joint stays under 80 % of its
    # velocity limit (0.48 / 0.62 measured) and 0.5 rad from its position limits (1.0 / 0.95);
    # before, mode 1 ran a joint at its velocity limit and mode 2 was out of reach at this speed
    r = robot("xarm7", "whiteboard")
    t, P = _readme_wipe(mode)
    q = solve_ik(r, t, P, task_frame="whiteboard").trajectory.q
    speed = (np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None] / r.velocity_limit).max()
    margin = np.minimum(q - r.lower, r.upper - q).min()
    assert speed <= 0.8, speed
    assert margin >= 0.5, margin
