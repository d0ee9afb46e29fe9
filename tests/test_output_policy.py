"""The one output policy: never destroy or widen a user's file, refuse special files before work."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import numpy as np
import pytest

from toolbox import Demonstration
from toolbox._files import atomic_write, check_writable, loads_json, read_bytes
from toolbox.cli import main
from toolbox.exceptions import FileFormatError


def _demo_csv(path: Path) -> bytes:
    t = np.linspace(0.0, 1.0, 31)
    Demonstration(t, np.column_stack([np.sin(t), t**2]), names=("x", "y")).to_csv(path)
    return path.read_bytes()


def _one_line_error(capsys: pytest.CaptureFixture[str], *words: str) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    for word in words:
        assert word in lines[0]
    return lines[0]


@pytest.mark.parametrize(
    "argv",
    [
        ["learn", "{f}", "-o", "{f}", "--budget", "5"],
        ["generalize", "{f}", "-o", "{f}"],
        ["to-joints", "{f}", "-o", "{f}"],
        ["capture", "{f}", "--camera", "cam.json", "--tag-size", "0.05", "-o", "{f}"],
    ],
)
def test_an_output_that_is_the_input_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str]
) -> None:
    f = tmp_path / "in.csv"
    before = _demo_csv(f)
    assert main([a.format(f=f) for a in argv]) == 2
    _one_line_error(capsys, "is the input file")
    assert f.read_bytes() == before


def test_the_input_through_another_name_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "in.csv"
    before = _demo_csv(f)
    os.link(f, tmp_path / "hard.csv")
    assert main(["learn", str(f), "-o", str(tmp_path / "." / "hard.csv"), "--budget", "5"]) == 2
    _one_line_error(capsys, "is the input file")
    assert f.read_bytes() == before


def test_fifo_device_and_link_outputs_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = tmp_path / "in.csv"
    _demo_csv(src)
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    target = tmp_path / "target.csv"
    target.write_text("mine\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    for out, words in ((fifo, "FIFO"), ("/dev/null", "device"), (link, "symbolic link")):
        assert main(["learn", str(src), "-o", str(out), "--budget", "5"]) == 2
        _one_line_error(capsys, *words.split())
    assert stat.S_ISFIFO(fifo.lstat().st_mode)
    assert link.is_symlink() and target.read_text() == "mine\n"
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_writing_through_a_link_only_when_asked(tmp_path: Path) -> None:
    target = tmp_path / "target.csv"
    target.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    with pytest.raises(FileFormatError, match="symbolic link"), atomic_write(link) as fh:
        fh.write("new\n")
    assert target.read_text() == "old\n"
    with atomic_write(link, follow_symlinks=True) as fh:
        fh.write("new\n")
    assert link.is_symlink() and target.read_text() == "new\n"
    assert check_writable(link, follow_symlinks=True) == target.resolve()


def test_a_replaced_file_keeps_its_mode(tmp_path: Path) -> None:
    f = tmp_path / "private.csv"
    f.write_text("secret\n")
    f.chmod(0o600)
    with atomic_write(f) as fh:
        fh.write("new\n")
    assert stat.S_IMODE(f.stat().st_mode) == 0o600
    assert f.read_text() == "new\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["private.csv"]  # nothing staged left


def test_a_failed_write_leaves_the_old_file_and_nothing_staged(tmp_path: Path) -> None:
    f = tmp_path / "x.csv"
    f.write_text("old\n")
    with pytest.raises(RuntimeError), atomic_write(f) as fh:
        fh.write("half")
        raise RuntimeError("boom")
    assert f.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["x.csv"]


@pytest.mark.parametrize("experiment", ["whiteboard", "capture"])
def test_demo_never_replaces_the_users_folder(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    experiment: str,
) -> None:
    mine = tmp_path / "mydata"
    mine.mkdir()
    (mine / "thesis.tex").write_text("years of work")
    monkeypatch.chdir(tmp_path)
    assert main(["demo", experiment, "-o", "mydata", "--quiet"]) == 2
    _one_line_error(capsys, "not a report of dmp-toolbox")
    assert main(["demo", experiment, "-o", ".", "--quiet"]) == 2
    _one_line_error(capsys, "current folder")
    assert (mine / "thesis.tex").read_text() == "years of work"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mydata"]  # nothing staged, no .old


def test_special_files_are_refused_before_reading(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fifo = tmp_path / "skill.json"
    os.mkfifo(fifo)
    # a FIFO would block the read forever; /dev/zero would be read until memory runs out
    assert main(["generalize", str(fifo), "-o", str(tmp_path / "o.csv")]) == 2
    _one_line_error(capsys, "FIFO")
    assert main(["learn", "/dev/zero", "-o", str(tmp_path / "s.json")]) == 2
    _one_line_error(capsys, "device")
    assert main(["check", str(fifo.with_suffix(".csv")), "--quiet"]) == 2
    _one_line_error(capsys, "no such file")
    with pytest.raises(FileFormatError, match="device"):
        read_bytes("/dev/zero", max_bytes=10)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["skill.json"]


def test_deep_json_is_a_file_error() -> None:
    for text in ("[" * 100_000, "[" * 70 + "]" * 70, '{"a":' * 5000):
        with pytest.raises(FileFormatError, match="nested"):
            loads_json(text, "f.json")
    assert loads_json('["[[[[", {"a": [1]}]', "f.json") == ["[[[[", {"a": [1]}]
