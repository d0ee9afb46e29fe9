"""The bundled video captured with the eraser's orientation: learned, generalised, wiped flat.

One quick run (budget 5, no rendering) is shared by the tests.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import pytest

from toolbox.exceptions import InvalidParameterError
from toolbox.experiments import ExperimentSettings
from toolbox.experiments.capture_to_robot import run_capture_orientation
from toolbox.experiments.shared.orientation_errors import quaternions_of
from toolbox.skill import load_skill


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    out = tmp_path_factory.mktemp("capture_orientation") / "report"
    return run_capture_orientation(out, ExperimentSettings(budget=5, render=False))


def test_the_wipe_keeps_the_eraser_flat(result) -> None:
    assert result.passed, result.criteria
    assert result.mode == 1
    assert result.demonstration.names == ("x", "y", "qw", "qx", "qy", "qz")
    o = result.skill.orientation
    assert o is not None and o.pattern == "rhythmic"  # the hand turns the eraser back and forth
    assert result.reproduction_deg <= 1.0
    assert result.norm_error <= 1e-9
    assert result.ik is not None and result.ik.orientation_error.max() <= 0.01
    assert result.report is not None and result.report.passed, result.report.summary()
    assert math.degrees(result.report.tool_tilt) <= 5.0
    assert result.coverage >= 0.95
    assert result.anchor_error_deg <= 1.0  # the wobble goes on about the turned anchor

    def mean_yaw(path) -> float:  # the mean turn about the board's normal [deg]
        q = quaternions_of(path).mean(axis=0)
        return math.degrees(2.0 * math.atan2(q[3], q[0]))

    turned = mean_yaw(result.generalized) - mean_yaw(result.skill.reproduce())
    assert turned == pytest.approx(20.0, abs=1.0)  # the eraser turned 20 degrees on the board


def test_the_report_folder(result) -> None:
    folder: Path = result.out_dir
    for name in ("report.md", "report.html", "generalized.csv", "skill.json", "orientation.png",
                 "wipe_joints.csv", "success_criteria.csv", "results.json"):  # fmt: skip
        assert (folder / name).is_file(), name
    assert load_skill(folder / "skill.json").orientation is not None
    data = json.loads((folder / "results.json").read_text())
    assert data["tool_tilt_deg"] <= 5.0 and data["passed"]
    assert "within 5 degrees of the board's normal" in (folder / "report.md").read_text()


def test_a_tilted_eraser_fails_the_criterion(result) -> None:
    assert result.report is not None
    tilted = dataclasses.replace(result.report, tool_tilt=math.radians(6.0))
    worse = dataclasses.replace(result, report=tilted)
    flat = {c["criterion"]: c["met"] for c in worse.criteria}
    assert not worse.passed
    assert [k for k, met in flat.items() if not met] == [
        "eraser within 5 degrees of the board's normal in MuJoCo (max tilt)"
    ]


def test_a_bad_turn_is_refused(tmp_path: Path) -> None:
    for turn in (60.0, float("nan"), "20"):
        with pytest.raises(InvalidParameterError, match=r"turn_deg must be .*\[-45, 45\]"):
            run_capture_orientation(tmp_path / "c", turn_deg=turn)  # type: ignore[arg-type]
    assert not (tmp_path / "c").exists()
