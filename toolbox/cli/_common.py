"""Helpers shared by the sub-commands: the output-path check and the progress bar."""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from ..exceptions import FileFormatError

__all__ = ["check_output", "progress_bar"]


def check_output(path: str, what: str = "") -> Path:
    """The output file ``path`` if it can be written: its folder exists and it is not a folder.

    Args:
        path: the output file.
        what: what is written (e.g. ``"the skill"``), for the message; may be empty.

    Returns:
        ``path`` as a :class:`~pathlib.Path`.

    Raises:
        FileFormatError: the folder does not exist or ``path`` is a folder.
    """
    out = Path(path)
    name = f"{what} {out}" if what else str(out)
    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():
        raise FileFormatError(f"cannot write {name}: folder {folder} does not exist")
    if out.is_dir():
        raise FileFormatError(f"cannot write {name}: it is a folder")
    return out


@contextmanager
def progress_bar(
    quiet: bool, *, desc: str, unit: str, total: int | None = None
) -> Iterator[Callable[[int, int], None]]:
    """A tqdm bar on stderr, removed at the end, and the ``progress(done, total)`` that moves it.

    Args:
        quiet: no bar; the callback does nothing.
        desc: the bar's label.
        unit: what is counted (``"frame"``, ``"step"``, ...).
        total: the count at the start, until the first call gives it (``None``: unknown).

    Yields:
        ``progress(done, total)``: ``done`` of ``total`` units are finished.
    """
    if quiet:
        yield lambda done, total: None
        return
    from tqdm import tqdm

    bar = tqdm(total=total, unit=unit, desc=desc, file=sys.stderr, leave=False)

    def progress(done: int, total: int) -> None:
        bar.total = total
        bar.update(done - bar.n)

    try:
        yield progress
    finally:
        bar.close()
