"""The helpers shared by the sub-commands: output-path check and progress bar."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from toolbox.cli._common import check_output, progress_bar
from toolbox.exceptions import FileFormatError


def test_check_output_accepts_a_file_in_an_existing_folder(tmp_path: Path) -> None:
    assert check_output(str(tmp_path / "skill.json"), "the skill") == tmp_path / "skill.json"
    assert check_output("skill.json") == Path("skill.json")  # no folder: the current one


def test_check_output_names_what_is_wrong(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match=r"cannot write the skill .*: folder .* does not"):
        check_output(str(tmp_path / "nope" / "skill.json"), "the skill")
    with pytest.raises(FileFormatError, match=r"^cannot write /.*: it is a folder; "):
        check_output(str(tmp_path))


def test_progress_bar_counts_to_the_total_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    with progress_bar(False, desc="IK", unit="sample", total=10) as progress:
        for k in (3, 10):
            time.sleep(0.15)  # past tqdm's 0.1 s redraw interval
            progress(k, 10)
    err = capsys.readouterr().err
    assert "IK:" in err and "3/10" in err and "10/10" in err
    assert err.endswith("\r")  # the bar is removed at the end (leave=False)


def test_quiet_progress_bar_prints_nothing(capsys: pytest.CaptureFixture[str]) -> None:
    with progress_bar(True, desc="IK", unit="sample") as progress:
        progress(5, 10)
    assert capsys.readouterr().err == ""


def test_a_sub_command_that_fails_to_import_fails_loudly(monkeypatch: pytest.MonkeyPatch) -> None:
    """A listed sub-command whose module is missing or broken is an error, never skipped."""
    import toolbox.cli as cli

    monkeypatch.setattr(cli, "COMMANDS", (*cli.COMMANDS, "no_such_command"))
    with pytest.raises(ModuleNotFoundError, match="no_such_command"):
        cli.build_parser()
