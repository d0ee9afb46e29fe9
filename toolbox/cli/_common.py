"""Helpers shared by the sub-commands: the input and output checks and the progress bar.

Every command checks its files with these before any work (the policy is
:mod:`toolbox._files`): inputs must be regular files; an output must not be a folder, a device, a
FIFO, a socket, one of the command's inputs, or a symbolic link unless the user gave
``dmp-toolbox --follow-symlinks``.
"""

from __future__ import annotations

import contextvars
import os
import sys
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from .._files import check_input_file, check_writable
from ..exceptions import FileFormatError
from ..progress import MessageProgress

__all__ = ["FOLLOW_SYMLINKS", "check_input", "check_output", "progress_bar"]

#: set by ``dmp-toolbox --follow-symlinks``: outputs may be symbolic links (the target is replaced)
FOLLOW_SYMLINKS: contextvars.ContextVar[bool] = contextvars.ContextVar(
    "FOLLOW_SYMLINKS", default=False
)


def check_output(
    path: str | os.PathLike[str],
    what: str = "",
    *,
    inputs: Iterable[str | os.PathLike[str] | None] = (),
) -> Path:
    """The output file ``path`` if it can be written (see the module docstring).

    Args:
        path: the output file.
        what: what is written (e.g. ``"the skill"``), for the message; may be empty.
        inputs: the command's input files (``None`` entries are skipped).

    Returns:
        The path to write (a link's target with ``--follow-symlinks``).

    Raises:
        FileFormatError: the folder does not exist; ``path`` is a folder, a device, a FIFO, a
            socket, a symbolic link (without ``--follow-symlinks``) or one of ``inputs``.
    """
    return check_writable(
        path,
        what,
        inputs=[p for p in inputs if p is not None],
        follow_symlinks=FOLLOW_SYMLINKS.get(),
    )


def check_input(path: str | os.PathLike[str], what: str = "input file") -> Path:
    """``path`` if it is an existing regular file (a FIFO or device would block or never end).

    Raises:
        FileFormatError: no such file, or a folder, FIFO, device or socket.
    """
    return check_input_file(path, what, error=FileFormatError)


@contextmanager
def progress_bar(
    quiet: bool, *, desc: str, unit: str, total: int | None = None, percent: bool = False
) -> Iterator[MessageProgress]:
    """A tqdm bar on stderr, removed at the end, and the ``progress(done, total)`` that moves it.

    The callback is a :class:`~toolbox.progress.MessageProgress`: it moves the bar to ``done`` of
    ``total`` and shows ``message``, if one is given, after it (the experiments' stage).

    Args:
        quiet: no bar; the callback does nothing.
        desc: the bar's label.
        unit: what is counted (``"frame"``, ``"step"``, ...).
        total: the count at the start, until the first call gives it (``None``: unknown).
        percent: show the percentage done instead of ``done/total`` (for work in abstract units).

    Yields:
        ``progress(done, total, message="")``: ``done`` of ``total`` units are finished.
    """
    if quiet:

        def silent(done: int, total: int, /, message: str = "") -> None:
            return None

        yield silent
        return
    from tqdm import tqdm

    fmt = "{desc}: {percentage:3.0f}%|{bar}| {elapsed}{postfix}" if percent else None
    bar = tqdm(total=total, unit=unit, desc=desc, file=sys.stderr, leave=False, bar_format=fmt)
    shown = [""]

    def progress(done: int, total: int, /, message: str = "") -> None:
        bar.total = total
        if message[:50] != shown[0]:
            shown[0] = message[:50]
            bar.set_postfix_str(shown[0], refresh=False)
            if done == bar.n:
                bar.refresh()
        bar.update(done - bar.n)

    try:
        yield progress
    finally:
        bar.close()
