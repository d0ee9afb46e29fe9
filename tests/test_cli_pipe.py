"""``dmp-toolbox ... | head``: a closed standard output ends the command quietly (exit 141)."""

from __future__ import annotations

import argparse
import contextlib
import os
import subprocess
import sys
import textwrap
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

import toolbox.cli as cli

ROOT = Path(__file__).resolve().parents[1]


def _parser_with(run: Callable[[argparse.Namespace], int]) -> argparse.ArgumentParser:
    """The console script's parser with one sub-command, ``check``, that runs ``run``."""
    parser = argparse.ArgumentParser(prog="dmp-toolbox")
    parser.add_argument("--follow-symlinks", action="store_true")
    sub = parser.add_subparsers(dest="command")
    sub.add_parser("check").set_defaults(run=run)
    return parser


@contextlib.contextmanager
def closed_stdout() -> Iterator[None]:
    """Standard output is a pipe whose reader has already gone (``| head`` after its lines).

    Entered in the test's body: pytest puts its own captured stdout back after the fixtures.
    """
    read, write = os.pipe()
    os.close(read)
    stream = open(write, "w", buffering=8192, closefd=True)
    saved, sys.stdout = sys.stdout, stream
    try:
        yield
    finally:
        sys.stdout = saved
        with contextlib.suppress(BrokenPipeError):
            stream.close()


def _lines(_args: argparse.Namespace) -> int:
    for k in range(100_000):  # ~1 MB: the pipe is full long before the end
        print(f"line {k}: a report line that goes on for a while")
    return 0


def _one_line(_args: argparse.Namespace) -> int:
    print("a short report")  # still buffered when the command returns
    return 0


@pytest.mark.parametrize("run", [_lines, _one_line], ids=["while-running", "at-the-end"])
def test_closed_output_stops_quietly(
    run: Callable[[argparse.Namespace], int],
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setattr(cli, "build_parser", lambda: _parser_with(run))
    with closed_stdout():
        code = cli.main(["check"])
    assert code == cli.EXIT_OUTPUT_CLOSED == 141
    assert capsys.readouterr().err == ""


def test_a_broken_pipe_elsewhere_is_still_an_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def run(_args: argparse.Namespace) -> int:
        raise BrokenPipeError(32, "Broken pipe")  # e.g. a worker's socket; stdout is fine

    monkeypatch.setattr(cli, "build_parser", lambda: _parser_with(run))
    assert cli.main(["check"]) == 2
    assert "unexpected BrokenPipeError" in capsys.readouterr().err


def test_console_script_into_a_closed_pipe_prints_nothing() -> None:
    """The whole process, the interpreter's flush at exit included (it used to print
    "unexpected BrokenPipeError" or "Exception ignored ... BrokenPipeError")."""
    code = textwrap.dedent(
        """
        import argparse, sys
        import toolbox.cli as cli

        def run(_args):
            for k in range(100_000):
                print(f"line {k}: a report line that goes on for a while")
            return 0

        def parser():
            p = argparse.ArgumentParser(prog="dmp-toolbox")
            p.add_argument("--follow-symlinks", action="store_true")
            p.add_subparsers(dest="command").add_parser("check").set_defaults(run=run)
            return p

        cli.build_parser = parser
        sys.exit(cli.main(["check"]))
        """
    )
    read, write = os.pipe()
    os.close(read)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    try:
        done = subprocess.run(
            [sys.executable, "-c", code], stdout=write, stderr=subprocess.PIPE, env=env,
            text=True, timeout=120, check=False,
        )  # fmt: skip
    finally:
        os.close(write)
    assert (done.returncode, done.stderr) == (141, "")
