"""The ``dmp-toolbox`` console script.

Each sub-command lives in its own module of this package with two functions,
``add_parser(subparsers)`` and ``run(args) -> int``. Exit codes: 0 success, 1 a check that ran and
failed (``check``), 2 bad input (one line on stderr saying why), 130 interrupted (Ctrl-C), 141
the reader of the output went away (``dmp-toolbox check ... | head``: the command stops quietly, as
a program ended by SIGPIPE does). No command prints a traceback: an error the toolbox did not
foresee is reported on one line too (set ``DMP_TOOLBOX_DEBUG=1`` to see its traceback).
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import select
import sys
import warnings
from collections.abc import Callable, Sequence

from .. import __version__
from ..exceptions import ToolboxError
from ._common import FOLLOW_SYMLINKS

__all__ = ["main"]

#: Exit code when the reader of standard output closed it: 128 + SIGPIPE, as shells report it.
EXIT_OUTPUT_CLOSED = 141

#: sub-command modules, in the order of the data flow
COMMANDS = ("capture", "learn", "generalize", "to_joints", "check", "demo", "library")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every available sub-command."""
    parser = argparse.ArgumentParser(
        prog="dmp-toolbox",
        description="Teach a robot a skill by showing it once: video or CSV -> skill -> joints.",
    )
    parser.add_argument("--version", action="version", version=f"dmp-toolbox {__version__}")
    parser.add_argument(
        "--follow-symlinks",
        action="store_true",
        help="an output that is a symbolic link is written through (its target replaced); "
        "by default such an output is refused",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        # every listed sub-command must import: a broken one fails here, loudly, instead of
        # disappearing from the help
        module = importlib.import_module(f"{__name__}.{name}")
        module.add_parser(sub)
    return parser


#: ``learn(..., patterns={'y': 'rhythmic'})`` (or ``patterns={'y': ...}``) in a warning: the
#: Python argument, said to a CLI user as the flag ``--pattern y=rhythmic``.
_PATTERNS_ARGUMENT = re.compile(
    r"(?:learn\(\.\.\., )?patterns=\{'([^']+)': (?:'(discrete|rhythmic)'|[^}]*)\}\)?"
)


def _as_flags(text: str) -> str:
    """``text`` with the Python ``patterns=`` argument said as the ``--pattern`` flag."""
    return _PATTERNS_ARGUMENT.sub(
        lambda m: f"--pattern {m.group(1)}={m.group(2) or 'discrete|rhythmic'}", text
    )


def _warning_printer(command: str) -> Callable[..., None]:
    """A ``warnings.showwarning`` that prints one line, ``dmp-toolbox CMD: warning: ...``."""

    def show(message: Warning | str, *_: object, **__: object) -> None:
        text = _as_flags(" ".join(str(message).split()))
        print(f"dmp-toolbox {command}: warning: {text}", file=sys.stderr)

    return show


def main(argv: Sequence[str] | None = None) -> int:
    """Run the console script; returns the exit code.

    When the reader of standard output goes away (``dmp-toolbox check ... | head``) the command
    stops quietly with :data:`EXIT_OUTPUT_CLOSED`, whether its output filled the pipe while it
    ran or was still buffered at the end.
    """
    try:
        try:
            return _run(argv)
        finally:
            if sys.stdout is not None:
                sys.stdout.flush()  # buffered output meets a closed pipe here, not at exit
    except BrokenPipeError:
        _discard_stdout()
        return EXIT_OUTPUT_CLOSED


def _stdout_closed() -> bool:
    """Whether standard output is a pipe (or socket) whose reader has gone.

    ``poll`` reports POLLERR on the write end of a pipe without readers; a stream without a
    file descriptor, or a platform without ``poll``, counts as not closed.
    """
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):
        return False
    if not hasattr(select, "poll"):  # pragma: no cover - Windows
        return False
    poller = select.poll()
    poller.register(fd, select.POLLOUT)
    return any(event & (select.POLLERR | select.POLLHUP) for _, event in poller.poll(0))


def _discard_stdout() -> None:
    """Point standard output at the null device: what is still buffered goes nowhere, quietly.

    Without it the interpreter's own flush at exit meets the closed pipe again and prints
    "Exception ignored ... BrokenPipeError".
    """
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(null, sys.stdout.fileno())
        finally:
            os.close(null)
    except (AttributeError, OSError, ValueError):
        pass


def _run(argv: Sequence[str] | None) -> int:
    """:func:`main` without the closed-output handling."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "run", None) is None:
        parser.print_help()
        return 0
    token = FOLLOW_SYMLINKS.set(bool(args.follow_symlinks))
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _warning_printer(args.command)
            return int(args.run(args))
    except ToolboxError as exc:
        # an error that says it in the command's own flags (cli_message) prints that
        _error(args.command, str(getattr(exc, "cli_message", None) or exc))
        return 2
    except KeyboardInterrupt:
        print("dmp-toolbox: interrupted", file=sys.stderr)
        return 130
    except MemoryError:
        _error(args.command, "out of memory; the input is too large for this machine")
        return 2
    except Exception as exc:  # one line, never a traceback (DMP_TOOLBOX_DEBUG=1 shows it)
        if isinstance(exc, BrokenPipeError) and _stdout_closed():
            raise  # the reader of the output went away: main stops quietly
        if os.environ.get("DMP_TOOLBOX_DEBUG") == "1":
            raise
        _error(
            args.command,
            f"unexpected {type(exc).__name__}: {exc} (the input could not be used; "
            "DMP_TOOLBOX_DEBUG=1 shows the details)",
        )
        return 2
    finally:
        FOLLOW_SYMLINKS.reset(token)


def _error(command: str, text: str) -> None:
    """Print ``dmp-toolbox COMMAND: error: TEXT`` on one line of stderr, in any locale."""
    message = " ".join(text.split())[:2000]
    line = f"dmp-toolbox {command}: error: {message}"
    encoding = getattr(sys.stderr, "encoding", None) or "utf-8"
    print(line.encode(encoding, "backslashreplace").decode(encoding), file=sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
