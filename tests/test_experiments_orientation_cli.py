"""``dmp-toolbox demo stack-rotated|capture-orientation``: registered, checked, summarised."""

from __future__ import annotations

from pathlib import Path

import pytest

from toolbox import experiments
from toolbox.cli import main
from toolbox.cli.demo import EXPERIMENTS, criteria_lines, quick_settings


@pytest.mark.parametrize("name", ["stack-rotated", "capture-orientation"])
def test_the_orientation_experiments_are_demos(name: str) -> None:
    function = getattr(experiments, EXPERIMENTS[name][0])
    assert function.__name__ in ("run_stacking_rotated", "run_capture_orientation")
    settings = quick_settings(name, 40, 0)
    assert settings.budget == 8 and not settings.render
    assert settings.demonstrations == (2 if name == "stack-rotated" else None)


@pytest.mark.parametrize("name", ["stack-rotated", "capture-orientation"])
def test_bad_budget_exits_2_before_running(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str
) -> None:
    out = tmp_path / "report"
    assert main(["demo", name, "-o", str(out), "--budget", "2", "--quiet"]) == 2
    assert "--budget" in capsys.readouterr().err
    assert not out.exists()


def test_criteria_lines_say_what_was_measured_and_required() -> None:
    rows = [
        {"criterion": "a", "measured": "0.2 deg", "required": "<= 1 deg", "met": True},
        {"criterion": "b", "measured": "6.0 deg", "required": "<= 5 deg", "met": False},
    ]
    assert criteria_lines(rows).splitlines() == [
        "a: 0.2 deg (required <= 1 deg) met",
        "b: 6.0 deg (required <= 5 deg) NOT met",
    ]
