"""The wiping task: words areas, generalisation requests, and a path run on the UR5 in MuJoCo."""

from __future__ import annotations

import functools
from types import SimpleNamespace

import numpy as np
import pytest

import toolbox as tb
from toolbox.exceptions import InvalidParameterError
from toolbox.experiments import WordsArea, generalize_request, run_on_board, wipe_request
from toolbox.experiments.shared.board_geometry import board_rotation
from toolbox.experiments.wrong_patterns import opposite_patterns
from toolbox.robot import Robot, Scene


def mode1_demo(rate: float = 250.0) -> tb.Demonstration:
    """x across 0.10 -> 0.45 (minimum jerk), y wipes 0.22 +- 0.09 with a 1.2 s period."""
    t = np.arange(0.0, 7.2, 1.0 / rate)
    u = t / t[-1]
    x = 0.10 + 0.35 * (10 * u**3 - 15 * u**4 + 6 * u**5)
    y = 0.22 + 0.09 * np.sin(2 * np.pi * t / 1.2)
    return tb.Demonstration(t, np.column_stack([x, y]), ("x", "y"))


@functools.cache
def whiteboard() -> tuple[Robot, Scene]:
    robot = Robot.for_task("ur5", "whiteboard")
    return robot, Scene(robot, "whiteboard")


def test_words_area_validates() -> None:
    area = WordsArea(0.1, 0.2, 0.3, 0.4)
    assert area.rectangle == (0.1, 0.2, 0.3, 0.4)
    assert area.span("y") == (0.2, 0.4)
    with pytest.raises(InvalidParameterError, match="max > min"):
        WordsArea(0.3, 0.2, 0.1, 0.4)
    with pytest.raises(InvalidParameterError, match="max > min"):
        WordsArea(0.1, float("nan"), 0.3, 0.4)


def test_request_maps_the_area_to_starts_goals_and_amplitudes() -> None:
    demo = mode1_demo()
    area = WordsArea(0.20, 0.25, 0.50, 0.39)
    req = wipe_request(1, area, demo)
    assert req.start == {"x": 0.20} and req.goal["x"] == 0.50  # the demo moves to +x
    assert req.goal["y"] == pytest.approx(0.32)  # the centre line is the new anchor
    # the widest stroke (0.09 m) must reach the area's edges (0.07 m from the centre line)
    assert req.amplitude["y"] == pytest.approx(0.07 / 0.09, rel=1e-3)
    mirrored = tb.Demonstration(demo.t, demo.Y[::-1], ("x", "y"))  # moving to -x
    assert wipe_request(1, area, mirrored).start == {"x": 0.50}
    mode2 = tb.Demonstration(demo.t, demo.Y[:, ::-1], ("x", "y"))  # x wipes, y moves
    req2 = wipe_request(2, area, mode2)
    assert set(req2.amplitude) == {"x"} and set(req2.start) == {"y"}
    with pytest.raises(InvalidParameterError, match="mode must be 1 or 2"):
        wipe_request(3, area, demo)
    with pytest.raises(InvalidParameterError, match="'x' and 'y'"):
        wipe_request(1, area, demo.select(("x",)))


def test_a_discrete_skill_drops_the_amplitude_and_says_so() -> None:
    seen: dict[str, object] = {}

    def generalize(**kwargs: object) -> str:
        seen.update(kwargs)
        return "path"

    dims = {"x": SimpleNamespace(pattern="rhythmic"), "y": SimpleNamespace(pattern="discrete")}

    class FakeSkill:
        def __getitem__(self, name: str) -> SimpleNamespace:
            return dims[name]

        def generalize(self, **kwargs: object) -> str:
            return generalize(**kwargs)

    skill = FakeSkill()
    req = wipe_request(1, WordsArea(0.2, 0.25, 0.5, 0.39), mode1_demo())
    path, used = generalize_request(skill, req)  # type: ignore[arg-type]
    assert path == "path"
    assert seen["amplitude"] == {} and used.amplitude == {}
    assert len(used.dropped) == 1 and "'y'" in used.dropped[0]
    assert seen["goal"] == req.goal and seen["start"] == req.start


def test_opposite_patterns() -> None:
    assert opposite_patterns(1) == {"x": "rhythmic", "y": "discrete"}
    assert opposite_patterns(2) == {"x": "discrete", "y": "rhythmic"}
    with pytest.raises(InvalidParameterError):
        opposite_patterns(0)


def test_board_rotation_turns_the_eraser_about_the_normal() -> None:
    R = board_rotation(np.pi / 2)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(R[:, 0], [0.0, 1.0, 0.0], atol=1e-12)  # long side along y
    np.testing.assert_allclose(R[:, 2], [0.0, 0.0, -1.0], atol=1e-12)  # facing into the board


def test_a_zigzag_wipes_its_area_in_mujoco() -> None:
    """The demonstrated path moved to a words area inside its sweep: >= 95 % wiped, PASS."""
    robot, scene = whiteboard()
    demo = mode1_demo()
    area = WordsArea(0.12, 0.14, 0.43, 0.30)
    run = run_on_board(demo, area, robot=robot, scene=scene, n_frames=2)
    assert run.simulated and run.passed, run.verdict()
    assert run.coverage >= 0.95, run.coverage
    assert run.path_coverage >= 0.95
    assert run.off_area < 0.05  # the eraser stays on the area (grown by half the eraser)
    assert run.touching.mean() > 0.99
    assert len(run.report.frames) == 2  # type: ignore[union-attr]
    # a words area twice as tall as the strokes is not wiped: coverage measures, it cannot pass
    tall = WordsArea(0.12, 0.04, 0.43, 0.40)
    assert run_on_board(demo, tall, robot=robot, scene=scene, n_frames=0).coverage < 0.8


def test_an_unreachable_path_is_not_run_and_wipes_nothing() -> None:
    robot, scene = whiteboard()
    demo = mode1_demo(rate=100.0)
    far = tb.Demonstration(
        demo.t, demo.Y + np.array([0.0, 1.5]), ("x", "y")
    )  # 1.5 m above the board
    run = run_on_board(far, WordsArea(0.1, 1.6, 0.4, 1.8), robot=robot, scene=scene)
    assert not run.simulated and not run.passed
    assert run.coverage == 0.0 and "out of reach" in run.failure
    assert not run.mask.any() and run.path_mask.shape == run.mask.shape
    assert run.verdict().startswith("not simulated")
    assert run.off_area == pytest.approx(1.0)  # every sample is off the board
