"""One progress protocol for every long computation of the library.

Every ``progress=`` argument of the library (:func:`toolbox.learn`, :func:`toolbox.optimize`,
:func:`toolbox.learning.learn_many`...) is called as ``progress(done, total)``: work units finished
so far and the total, both integers, ``0 <= done <= total``. ``None`` is silent (the default).
:func:`stderr_progress` is the callback of ``verbose=True``.

One typed extension, :class:`MessageProgress`: ``progress(done, total, message="...")``, the same
call with what is being done now (``"learn mode 2 demonstration 1"``). The paper's experiments
(:mod:`toolbox.experiments`) report through it; every :class:`MessageProgress` is also a
:class:`Progress`, so one callback can drive both (the command line's progress bars do).
"""

from __future__ import annotations

import inspect
import sys
from typing import Protocol, TextIO

from .exceptions import InvalidParameterError

__all__ = [
    "MessageProgress",
    "Progress",
    "check_message_progress",
    "check_progress",
    "stderr_progress",
]


class Progress(Protocol):
    """``progress(done, total)``: units of work finished so far, and their total."""

    def __call__(self, done: int, total: int, /) -> None:
        """Report ``done`` of ``total`` units."""
        ...


class MessageProgress(Protocol):
    """``progress(done, total, message="")``: a :class:`Progress` also told what is being done."""

    def __call__(self, done: int, total: int, /, message: str = "") -> None:
        """Report ``done`` of ``total`` units; ``message`` says what is running now."""
        ...


def check_progress(progress: object, what: str = "progress") -> Progress | None:
    """``None`` or a callable; raises InvalidParameterError otherwise."""
    if progress is not None and not callable(progress):
        raise InvalidParameterError(
            f"{what} must be None or callable as {what}(done, total), got {progress!r:.60}"
        )
    return progress


def check_message_progress(progress: object, what: str = "progress") -> MessageProgress | None:
    """``None`` or a callable taking a ``message`` keyword; raises InvalidParameterError otherwise.

    A callable whose signature cannot be read (some built-ins) is accepted as it is.
    """
    if progress is None:
        return None
    check_progress(progress, what)
    try:
        params = inspect.signature(progress).parameters.values()  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return progress  # type: ignore[return-value]
    takes_message = any(
        p.kind is p.VAR_KEYWORD
        or (p.name == "message" and p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD))
        for p in params
    )
    if not takes_message:
        raise InvalidParameterError(
            f"{what} must accept a message keyword, as {what}(done, total, message=''): the "
            f"experiments say which stage is running; got {progress!r:.60}"
        )
    return progress  # type: ignore[return-value]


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
