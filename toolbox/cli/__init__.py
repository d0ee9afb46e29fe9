"""The ``dmp-toolbox`` console script.

Each sub-command lives in its own module of this package with two functions,
``add_parser(subparsers)`` and ``run(args) -> int``. Exit codes: 0 success, 1 a check that ran and
failed (``check``), 2 bad input (one line on stderr saying why).
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings
from collections.abc import Callable, Sequence

from .. import __version__
from ..exceptions import ToolboxError

__all__ = ["main"]

#: sub-command modules, in the order of the data flow
COMMANDS = ("capture", "learn", "generalize", "to_joints", "check", "demo")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every available sub-command."""
    parser = argparse.ArgumentParser(
        prog="dmp-toolbox",
        description="Teach a robot a skill by showing it once: video or CSV -> skill -> joints.",
    )
    parser.add_argument("--version", action="version", version=f"dmp-toolbox {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"{__name__}.{name}":
                continue
            raise
        module.add_parser(sub)
    return parser


def _warning_printer(command: str) -> Callable[..., None]:
    """A ``warnings.showwarning`` that prints one line, ``dmp-toolbox CMD: warning: ...``."""

    def show(message: Warning | str, *_: object, **__: object) -> None:
        text = " ".join(str(message).split())
        print(f"dmp-toolbox {command}: warning: {text}", file=sys.stderr)

    return show


def main(argv: Sequence[str] | None = None) -> int:
    """Run the console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "run", None) is None:
        parser.print_help()
        return 0
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _warning_printer(args.command)
            return int(args.run(args))
    except ToolboxError as exc:
        # an error that says it in the command's own flags (cli_message) prints that
        message = " ".join(str(getattr(exc, "cli_message", None) or exc).split())
        print(f"dmp-toolbox {args.command}: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("dmp-toolbox: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
