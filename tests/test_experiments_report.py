"""The report writer: staged folders (nothing left on failure), tables, JSON, the Markdown and
HTML pages."""

from __future__ import annotations

import base64
import csv
import json
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

from toolbox.exceptions import FileFormatError
from toolbox.experiments import Report, staged_folder
from toolbox.experiments.shared.parameter_tables import cell, table_ii_markdown
from toolbox.experiments.shared.report_folder import MARKER, to_json_value


def test_a_failed_block_leaves_no_folder(tmp_path: Path) -> None:
    out = tmp_path / "report"
    with pytest.raises(RuntimeError), staged_folder(out) as folder:
        (folder / "half.csv").write_text("a")
        raise RuntimeError("boom")
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []  # no staging folder left either


def test_a_finished_block_replaces_an_old_report(tmp_path: Path) -> None:
    out = tmp_path / "report"
    with staged_folder(out) as folder:  # an earlier report of the toolbox
        (folder / "old.txt").write_text("old")
    with staged_folder(out) as folder:
        (folder / "new.txt").write_text("new")
        assert not (out / "new.txt").exists()  # nothing visible until the end
    assert sorted(p.name for p in out.iterdir()) == [MARKER, "new.txt"]
    assert [p.name for p in tmp_path.iterdir()] == ["report"]


def test_staged_folder_refuses_bad_destinations(tmp_path: Path) -> None:
    with (
        pytest.raises(FileFormatError, match="does not exist"),
        staged_folder(tmp_path / "missing" / "report"),
    ):
        pass
    (tmp_path / "file").write_text("x")
    with pytest.raises(FileFormatError, match="is a file"), staged_folder(tmp_path / "file"):
        pass


def test_a_folder_of_the_users_files_is_never_replaced(tmp_path: Path) -> None:
    out = tmp_path / "mydata"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(FileFormatError, match="not a report of dmp-toolbox"), staged_folder(out):
        pass
    assert (out / "notes.txt").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mydata"]  # nothing staged left
    empty = tmp_path / "empty"
    empty.mkdir()
    with staged_folder(empty) as folder:  # an empty folder is fine
        (folder / "a.txt").write_text("a")
    assert (empty / "a.txt").is_file()


def test_the_current_folder_and_links_are_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    for name in (".", str(tmp_path), ".."):
        with pytest.raises(FileFormatError, match="current folder"), staged_folder(name):
            pass
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "real")
    with pytest.raises(FileFormatError, match="symbolic link"), staged_folder("link"):
        pass
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "real"]


def test_report_files_and_page(tmp_path: Path) -> None:
    from matplotlib.figure import Figure

    report = Report(tmp_path, "Title")
    rows = [{"name": "x", "value": 1.5, "ok": True}, {"name": "y", "value": float("nan"), "ok": 0}]
    report.table("numbers", rows, caption="some numbers")
    report.json("data", {"a": np.float64(2.0), "b": np.arange(3), "c": float("inf")})
    fig = Figure()
    fig.subplots().plot([0, 1], [0, 1])
    report.figure("plot", fig, "a line")
    page = report.write().read_text()
    with open(tmp_path / "numbers.csv", newline="") as fh:
        assert list(csv.reader(fh)) == [
            ["name", "value", "ok"],
            ["x", "1.5", "True"],
            ["y", "", "0"],
        ]
    assert json.loads((tmp_path / "data.json").read_text()) == {"a": 2.0, "b": [0, 1, 2], "c": None}
    assert (tmp_path / "plot.png").read_bytes()[:4] == b"\x89PNG"
    assert page.startswith("# Title")
    assert "| x | 1.5 | yes |" in page and "| y | - | 0 |" in page
    assert "![a line](plot.png)" in page


def test_json_values() -> None:
    assert to_json_value({"t": (np.int64(1), np.bool_(True)), "p": Path("a")}) == {
        "t": [1, True],
        "p": "a",
    }


def test_table_ii_layout_marks_wrong_patterns() -> None:
    assert cell("discrete", 3.1749, 138) == "Discrete (3.17, 138)"
    rows = [
        {"mode": 1, "demonstration": 1, "dimension": "x", "expected": "discrete",
         "pattern": "discrete", "cell": "Discrete (3.17, 138)"},
        {"mode": 1, "demonstration": 1, "dimension": "y", "expected": "rhythmic",
         "pattern": "discrete", "cell": "Discrete (1.00, 20)"},
    ]  # fmt: skip
    text = table_ii_markdown(rows)
    assert "| 1 | Discrete (3.17, 138) | Discrete (1.00, 20) **(wrong)** | - | - |" in text


class _Media(HTMLParser):
    """The src / href of every element of an HTML page, and the tags used."""

    def __init__(self) -> None:
        super().__init__()
        self.refs: list[tuple[str, str, str]] = []  # (tag, attribute, value)
        self.tags: set[str] = set()

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.add(tag)
        self.refs += [(tag, k, v or "") for k, v in attrs if k in ("src", "href")]


def test_html_page_embeds_images_and_video_and_loads_nothing(tmp_path: Path) -> None:
    from matplotlib.figure import Figure

    report = Report(tmp_path, "Run <1>")
    report.text("The **words area** was wiped; see `results.json`.")
    report.table("numbers", [{"name": "x", "value": 1.5}], caption="some numbers")
    fig = Figure()
    fig.subplots().plot([0, 1], [0, 1])
    report.figure("plot", fig, "a line")
    video = tmp_path / "run.webm"
    video.write_bytes(b"\x1aE\xdf\xa3 not a real video, but bytes to embed")
    report.video("run.webm", "the MuJoCo run")
    markdown = report.write().read_text()
    assert "[the MuJoCo run (video, WebM)](run.webm)" in markdown  # Markdown has no player
    assert "![the MuJoCo run]" not in markdown
    page = (tmp_path / "report.html").read_text()
    parser = _Media()
    parser.feed(page)
    assert {"img", "video", "table", "strong", "code"} <= parser.tags
    assert not {"script", "link", "iframe"} & parser.tags  # nothing loaded, nothing run
    (img,) = [v for tag, k, v in parser.refs if tag == "img"]
    assert (
        base64.b64decode(img.removeprefix("data:image/png;base64,"))
        == (tmp_path / "plot.png").read_bytes()
    )
    (clip,) = [v for tag, k, v in parser.refs if tag == "video"]
    assert base64.b64decode(clip.removeprefix("data:video/webm;base64,")) == video.read_bytes()
    remote = [v for _, _, v in parser.refs if "://" in v]
    assert not remote, remote
    assert "<title>Run &lt;1&gt;</title>" in page
