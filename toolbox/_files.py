"""The toolbox's one file policy: what it reads, what it may replace, and how it writes.

Reading: only regular files are read, and never more than a stated number of bytes; a FIFO, a
device, a socket or a folder is refused before it is opened for reading (a FIFO would block, a
device such as ``/dev/zero`` would be read until memory runs out).

Writing: a file is written to a temporary file beside its destination and moved into place only if
the whole write succeeded (a failed command leaves no half-written file). A destination that is a
folder, a device, a FIFO or a socket is refused; so is a symbolic link unless the caller asks to
write through it (``follow_symlinks=True``: its target is replaced, the link is kept). A replaced
file keeps its permission bits (a private 0600 file stays private).
"""

from __future__ import annotations

import contextlib
import json
import os
import stat
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import IO, Any

from .exceptions import FileFormatError, ToolboxError

__all__ = [
    "atomic_write",
    "check_input_file",
    "check_writable",
    "is_same_file",
    "loads_json",
    "read_bytes",
    "read_text",
]

#: Largest JSON nesting accepted (the toolbox's files nest a few levels; Python's parser recurses).
MAX_JSON_DEPTH = 64


def _read_umask() -> int:
    """The process's file mode creation mask (``os.umask`` can only be read by setting it)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


#: read once at import (single-threaded), so no write ever runs while the mask is briefly 0
_UMASK = _read_umask()


def _kind(mode: int) -> str | None:
    """What a non-regular file is, in words (``None`` for a regular file)."""
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def check_input_file(
    path: str | os.PathLike[str],
    what: str = "file",
    *,
    max_bytes: int | None = None,
    error: type[ToolboxError] = FileFormatError,
) -> Path:
    """``path`` if it is an existing regular file of at most ``max_bytes``; nothing is opened.

    Args:
        path: the file to read.
        what: what the file holds, for the message (``"skill file"``).
        max_bytes: largest accepted size [bytes], or ``None`` for any size.
        error: the :class:`~toolbox.exceptions.ToolboxError` subclass to raise.

    Raises:
        ToolboxError: (``error``) no such file, a folder, FIFO, device or socket, or too large.
    """
    p = Path(path)
    try:
        st = p.stat()
    except FileNotFoundError:
        raise error(f"{what} {p}: no such file") from None
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or exc
        raise error(f"{what} {p}: cannot be read ({reason})") from None
    kind = _kind(st.st_mode)
    if kind is not None:
        raise error(f"{what} {p}: it is {kind}; a regular file is needed")
    if max_bytes is not None and st.st_size > max_bytes:
        raise error(f"{what} {p}: {st.st_size} bytes; at most {max_bytes} bytes are read")
    return p


def read_bytes(
    path: str | os.PathLike[str],
    what: str = "file",
    *,
    max_bytes: int,
    error: type[ToolboxError] = FileFormatError,
) -> bytes:
    """The content of a regular file of at most ``max_bytes`` bytes.

    The file is opened without blocking and checked again on its descriptor (a file swapped for a
    FIFO between the check and the open is refused too); at most ``max_bytes + 1`` bytes are read.

    Raises:
        ToolboxError: (``error``) as :func:`check_input_file`, or the file cannot be read.
    """
    p = check_input_file(path, what, max_bytes=max_bytes, error=error)
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise error(f"{what} {p}: cannot be read ({exc.strerror or exc})") from None
    with os.fdopen(fd, "rb") as fh:
        kind = _kind(os.fstat(fh.fileno()).st_mode)
        if kind is not None:
            raise error(f"{what} {p}: it is {kind}; a regular file is needed")
        try:
            data = fh.read(max_bytes + 1)
        except OSError as exc:
            raise error(f"{what} {p}: cannot be read ({exc.strerror or exc})") from None
    if len(data) > max_bytes:
        raise error(f"{what} {p}: larger than {max_bytes} bytes; at most {max_bytes} are read")
    return data


def read_text(
    path: str | os.PathLike[str],
    what: str = "file",
    *,
    max_bytes: int,
    error: type[ToolboxError] = FileFormatError,
    encoding: str = "utf-8",
) -> str:
    """:func:`read_bytes` decoded (UTF-8 by default); a decoding error raises ``error``."""
    data = read_bytes(path, what, max_bytes=max_bytes, error=error)
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as exc:
        raise error(f"{what} {path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None


def _depth_ok(text: str, limit: int) -> bool:
    """Whether the brackets of JSON ``text`` nest at most ``limit`` deep (strings skipped)."""
    depth, in_string, escaped = 0, False, False
    for ch in text:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            if depth > limit:
                return False
        elif ch in "]}":
            depth -= 1
    return True


def loads_json(
    text: str,
    where: str,
    *,
    error: type[ToolboxError] = FileFormatError,
    max_depth: int = MAX_JSON_DEPTH,
    **kwargs: Any,
) -> Any:
    """:func:`json.loads` with its failures as ``error``: malformed text, NaN, deep nesting.

    Args:
        text: the JSON text.
        where: the file, for the message.
        error: the :class:`~toolbox.exceptions.ToolboxError` subclass to raise.
        max_depth: deepest accepted nesting of arrays and objects.
        **kwargs: passed to :func:`json.loads`.

    Raises:
        ToolboxError: (``error``) not valid JSON, nested deeper than ``max_depth``, an integer
            of more digits than Python converts.
    """
    if not _depth_ok(text, max_depth):
        raise error(f"{where}: JSON nested more than {max_depth} levels deep; not a toolbox file")
    try:
        return json.loads(text, **kwargs)
    except RecursionError:
        raise error(f"{where}: JSON nested too deeply to be read") from None
    except ValueError as exc:  # JSONDecodeError, or an integer of too many digits
        raise error(f"{where}: not valid JSON ({exc})") from None


def is_same_file(a: str | os.PathLike[str], b: str | os.PathLike[str]) -> bool:
    """Whether two paths name the same existing file (through links, ``..`` and hard links)."""
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        return False


def check_writable(
    path: str | os.PathLike[str],
    what: str = "",
    *,
    inputs: Iterable[str | os.PathLike[str]] = (),
    follow_symlinks: bool = False,
) -> Path:
    """Check before any work that ``path`` may be written (see the module docstring).

    Args:
        path: the output file.
        what: what is written (``"the skill"``), for the message; may be empty.
        inputs: the command's input files: an output that is one of them is refused.
        follow_symlinks: accept a symbolic link (its target is replaced, the link kept).

    Returns:
        The path to write: ``path`` itself, or the link's target with ``follow_symlinks``.

    Raises:
        FileFormatError: the folder does not exist; ``path`` is a folder, a device, a FIFO, a
            socket, a symbolic link (unless ``follow_symlinks``) or one of ``inputs``.
    """
    out = Path(path)
    name = f"{what} {out}" if what else str(out)
    if out.is_symlink():
        if not follow_symlinks:
            raise FileFormatError(
                f"cannot write {name}: it is a symbolic link; remove it, or ask to write through "
                "links (--follow-symlinks, follow_symlinks=True)"
            )
        out = Path(os.path.realpath(out))
    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():
        raise FileFormatError(f"cannot write {name}: folder {folder} does not exist")
    try:
        st = out.stat()
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise FileFormatError(f"cannot write {name}: {exc.strerror or exc}") from None
    if st is not None:
        kind = _kind(st.st_mode)
        if kind is not None:
            raise FileFormatError(f"cannot write {name}: it is {kind}; give a regular file name")
        for source in inputs:
            if is_same_file(out, source):
                raise FileFormatError(
                    f"cannot write {name}: it is the input file {source}; give another output name"
                )
    return out


@contextlib.contextmanager
def atomic_write(
    path: str | os.PathLike[str], mode: str = "w", *, follow_symlinks: bool = False
) -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path`` and move it into place only if the block succeeds.

    A replaced file keeps its permission bits; a new one gets ``0666`` less the umask.

    Args:
        path: destination file. Its folder must exist.
        mode: ``"w"`` (text, UTF-8) or ``"wb"`` (binary).
        follow_symlinks: ``path`` may be a symbolic link; its target is replaced.

    Raises:
        FileFormatError: the destination folder does not exist or cannot be written, or the
            destination is a folder, a device, a FIFO, a socket or (unless ``follow_symlinks``) a
            symbolic link.
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"mode must be 'w' or 'wb', got {mode!r}")
    dest = check_writable(path, follow_symlinks=follow_symlinks)
    folder = dest.parent if str(dest.parent) else Path(".")
    try:
        keep = stat.S_IMODE(dest.stat().st_mode)
    except OSError:
        keep = 0o666 & ~_UMASK
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise FileFormatError(f"cannot write {dest}: {exc.strerror}") from exc
    try:
        fh: IO[Any]
        if mode == "w":
            fh = os.fdopen(fd, "w", encoding="utf-8", newline="")
        else:
            fh = os.fdopen(fd, "wb")
        with fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, keep)
        os.replace(tmp, dest)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
