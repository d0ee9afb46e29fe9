"""The experiments end to end in their quick setting, and the ``demo`` command.

One demonstration each and tiny budgets keep this fast; the full runs and their numbers are in the
report folders that ``dmp-toolbox demo ...`` writes (see docs/benchmarks/experiments.rst).
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import pytest

import toolbox as tb
from toolbox.cli import main
from toolbox.datasets import whiteboard_demo
from toolbox.experiments import ExperimentSettings, run_whiteboard, run_wrong_patterns
from toolbox.robot.export import read_joint_setup

#: the quick setting of these tests: budget 5, no rendering
QUICK = ExperimentSettings(budget=5, render=False)


@functools.cache
def mode1() -> tb.Demonstration:
    return whiteboard_demo(1, 0)


def test_whiteboard_report_for_one_demonstration(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "wb"
    demos = {(1, 1): mode1(), (1, 2): whiteboard_demo(1, 1)}
    result = run_whiteboard(out, QUICK, demonstrations=demos)
    assert result.patterns_right == result.n_dimensions == 4
    outcome = result.outcomes[1]
    assert outcome.run.passed, outcome.run.verdict()
    assert outcome.coverage >= 0.95
    names = {p.name for p in out.iterdir()}
    for name in ("report.md", "report.html", "table_ii.csv", "table_ii.md", "results.json",
                 "success_criteria.csv", "mode1_joints.csv", "mode1_joints.json", "mode1_board.png",
                 "mode1_learning.png", "convergence.png", "skill_mode1_demo1.json"):  # fmt: skip
        assert name in names, name
    data = json.loads((out / "results.json").read_text())
    assert data["patterns_right"] == 4 and data["outcomes"]["1"]["coverage"] >= 0.95
    assert "Discrete (" in (out / "table_ii.md").read_text()
    assert [r["demonstration"] for r in result.all_runs] == [1, 2]  # every skill run once
    assert result.all_runs[0]["coverage [%]"] == pytest.approx(100 * outcome.coverage)
    assert result.all_runs[1]["coverage [%]"] >= 95.0, result.all_runs[1]
    tb.load_skill(out / "skill_mode1_demo1.json")  # the saved skill loads
    # one skill from the two mode-1 demonstrations, beside Table II
    joint = result.several[1]
    assert joint.numbers == (1, 2) and joint.closer, joint.rows
    assert result.several_passed and data["several_passed"] is True
    assert result.passed == data["passed"]  # the paper's criteria, unchanged by the extra table
    assert [r["pattern"] for r in data["several"]["1"]["rows"]] == ["discrete", "rhythmic"]
    assert "Discrete (2/2)" in (out / "report.md").read_text()
    for name in ("several.csv", "mode1_several.png", "skill_mode1_several.json"):
        assert name in names, name
    back = tb.load_skill(out / "skill_mode1_several.json")
    assert all(len(d.members) == 2 for d in back.dimensions)  # the spread is stored
    # the joint CSV carries its set-up side file, and `check` runs it in the recorded scene
    setup = read_joint_setup(out / "mode1_joints.csv")
    assert setup == {"robot": "ur5", "tool_frame": setup["tool_frame"], "task_frame": "whiteboard",
                     "scene": "whiteboard"} and setup["tool_frame"], setup  # fmt: skip
    assert read_joint_setup(out / "mode1_joints.json") == setup
    capsys.readouterr()
    main(["check", str(out / "mode1_joints.csv"), "--quiet"])
    printed = capsys.readouterr()
    assert "scene: whiteboard (recorded in mode1_joints.setup.json" in printed.out, printed
    assert "no --scene" not in printed.err


def test_wrong_patterns_reproduce_but_fail_the_task(tmp_path: Path) -> None:
    result = run_wrong_patterns(tmp_path / "wp", QUICK, demonstrations={1: mode1()})
    case = result.cases[1]
    assert [d.pattern for d in case.wrong_skill.dimensions] == ["rhythmic", "discrete"]
    assert max(case.reproduction_wrong.values()) < 0.005  # the demonstration is still repeated
    assert case.right.coverage >= 0.95
    assert case.wrong.coverage <= case.right.coverage - 0.10  # the task fails
    assert max(case.deviation.values()) > 0.02  # far from the desired path
    assert result.passed


def test_demo_command_rejects_bad_input_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "report"
    assert main(["demo", "stack", "-o", str(out), "--budget", "1", "--quiet"]) == 2
    assert "budget" in capsys.readouterr().err
    assert main(["demo", "whiteboard", "-o", str(tmp_path / "no" / "dir"), "--quiet"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert not out.exists() and not (tmp_path / "no").exists()
    with pytest.raises(SystemExit):
        main(["demo", "dance", "-o", str(out)])


def test_demo_capture_runs_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The bundled video in the quick setting: video -> skill -> UR5 in MuJoCo -> report folder."""
    out = tmp_path / "report"
    assert main(["demo", "capture", "-o", str(out), "--quick", "--quiet"]) == 0
    assert "success criteria met" in capsys.readouterr().out
    data = json.loads((out / "results.json").read_text())
    assert data["mode"] == 1 and data["outcome"]["mujoco_passed"]
    assert data["outcome"]["coverage"] >= 0.95
    assert max(data["capture_rmse_m"].values()) < 0.005  # the capture is within 5 mm RMS
    html = (out / "report.html").read_text()
    assert "data:image/png;base64," in html and "Success criteria" in html
    for name in ("report.md", "demonstration.csv", "skill.json", "wipe_joints.csv",
                 "wipe_joints.json", "wipe_board.png", "parameters.csv"):  # fmt: skip
        assert (out / name).is_file(), name


def test_a_capture_of_neither_mode_is_refused() -> None:
    from types import SimpleNamespace

    from toolbox.experiments import ExperimentError
    from toolbox.experiments.capture_to_robot.experiment import _mode_of

    def skill(x: str, y: str) -> SimpleNamespace:
        dims = (SimpleNamespace(name="x", pattern=x), SimpleNamespace(name="y", pattern=y))
        return SimpleNamespace(dimensions=dims)

    assert _mode_of(skill("discrete", "rhythmic")) == 1  # type: ignore[arg-type]
    assert _mode_of(skill("rhythmic", "discrete")) == 2  # type: ignore[arg-type]
    with pytest.raises(ExperimentError, match="neither wiping mode"):
        _mode_of(skill("discrete", "discrete"))  # type: ignore[arg-type]
