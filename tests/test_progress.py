"""toolbox.progress: the one protocol progress(done, total) and its message extension."""

from __future__ import annotations

import time

import pytest

from toolbox.cli._common import progress_bar
from toolbox.exceptions import InvalidParameterError
from toolbox.experiments.shared.progress import UNITS, Stages
from toolbox.progress import check_message_progress


def test_message_progress_needs_a_message_keyword() -> None:
    def plain(done: int, total: int) -> None: ...

    def labelled(done: int, total: int, /, message: str = "") -> None: ...

    def anything(done: int, total: int, **kw: object) -> None: ...

    assert check_message_progress(None) is None
    assert check_message_progress(labelled) is labelled
    assert check_message_progress(anything) is anything
    with pytest.raises(InvalidParameterError, match=r"message keyword.*progress\(done, total"):
        check_message_progress(plain)
    with pytest.raises(InvalidParameterError, match=r"callable as progress\(done, total\)"):
        check_message_progress("bar")


def test_stages_report_thousandths_of_the_whole_run_with_the_stage() -> None:
    seen: list[tuple[int, int, str]] = []

    def record(done: int, total: int, /, message: str = "") -> None:
        seen.append((done, total, message))

    stages = Stages([("a", 1.0), ("b", 3.0)], record)
    stages.update("a", 1, 2)  # half of a quarter
    stages.callback("b", "note")(2, 4)  # a, then half of b: 1/4 + 3/8
    stages.update("unknown", 1, 1)  # reports nothing
    stages.done()
    assert UNITS == 1000
    assert seen == [(125, 1000, "a"), (625, 1000, "b note"), (1000, 1000, "done")]
    with pytest.raises(InvalidParameterError, match="message keyword"):
        Stages([("a", 1.0)], lambda done, total: None)


def test_progress_bar_shows_the_message_and_the_percentage(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with progress_bar(False, desc="whiteboard", unit="%", percent=True) as progress:
        for done, message in ((250, "learn mode 1"), (700, "mode 1 on the robot")):
            time.sleep(0.15)  # past tqdm's 0.1 s redraw interval
            progress(done, 1000, message=message)
    err = capsys.readouterr().err
    assert "whiteboard:  25%" in err and "learn mode 1" in err
    assert " 70%" in err and "mode 1 on the robot" in err
    with progress_bar(True, desc="x", unit="%") as quiet:
        quiet(1, 2, message="nothing")
    assert capsys.readouterr().err == ""
