"""One progress protocol for every long computation of the library.

Every ``progress=`` argument of the library (:func:`toolbox.learn`, :func:`toolbox.optimize`,
:func:`toolbox.learning.learn_many`...) is called as ``progress(done, total)``: work units finished
so far and the total, both integers, ``0 <= done <= total``. ``None`` is silent (the default).
:func:`stderr_progress` is the callback of ``verbose=True``.
"""

from __future__ import annotations

import sys
from typing import Protocol, TextIO

from .exceptions import InvalidParameterError

__all__ = ["Progress", "check_progress", "stderr_progress"]


class Progress(Protocol):
    """``progress(done, total)``: units of work finished so far, and their total."""

    def __call__(self, done: int, total: int, /) -> None:
        """Report ``done`` of ``total`` units."""
        ...


def check_progress(progress: object, what: str = "progress") -> Progress | None:
    """``None`` or a callable; raises InvalidParameterError otherwise."""
    if progress is not None and not callable(progress):
        raise InvalidParameterError(
            f"{what} must be None or callable as {what}(done, total), got {progress!r:.60}"
        )
    return progress


def stderr_progress(label: str, stream: TextIO | None = None, steps: int = 10) -> Progress:
    """A callback that writes ``label: done/total`` to stderr at every tenth of the work.

    Args:
        label: what is progressing (``"learn"``).
        stream: where to write (default ``sys.stderr``).
        steps: how many lines over the whole run, at most (and the last one).
    """
    last = [-1]

    def report(done: int, total: int, /) -> None:
        step = steps * done // max(total, 1)
        if step != last[0] or done == total:
            if done == total and last[0] == steps:
                return
            last[0] = step
            print(f"{label}: {done}/{total}", file=stream or sys.stderr, flush=True)

    return report
