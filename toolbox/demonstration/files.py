"""CSV and NPZ files of demonstrations: ``t,<name>,<name>...`` rows, no pickle."""

from __future__ import annotations

import csv
import io
import os
import zipfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .._files import atomic_write
from ..exceptions import FileFormatError

__all__ = ["read_csv", "read_npz", "write_csv", "write_npz"]

#: Files larger than this are refused [bytes] (a demonstration is minutes at 1 kHz, not gigabytes).
MAX_FILE_BYTES = 2 * 1024**3


def _existing(path: str | os.PathLike[str]) -> Path:
    p = Path(path)
    if not p.is_file():
        raise FileFormatError(f"{p}: no such file")
    if p.stat().st_size == 0:
        raise FileFormatError(f"{p}: the file is empty")
    if p.stat().st_size > MAX_FILE_BYTES:
        raise FileFormatError(f"{p}: larger than {MAX_FILE_BYTES} bytes")
    return p


def read_csv(
    path: str | os.PathLike[str],
) -> tuple[NDArray[np.float64], NDArray[np.float64], list[str]]:
    """Read ``t,<name>...`` CSV; returns ``(t, Y, names)`` unvalidated beyond parsing."""
    p = _existing(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise FileFormatError(f"{p}: cannot read as UTF-8 text ({exc})") from exc
    rows = [
        row
        for row in csv.reader(io.StringIO(text))
        if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#")
    ]
    if not rows:
        raise FileFormatError(f"{p}: no header row; expected 't,<name>,<name>...'")
    header = [c.strip() for c in rows[0]]
    if len(header) < 2 or header[0] != "t":
        raise FileFormatError(
            f"{p}: the header must be 't,<name>,<name>...' (first column 't'), "
            f"got {','.join(header)!r}"
        )
    body = rows[1:]
    if not body:
        raise FileFormatError(f"{p}: a header but no data rows")
    data = np.empty((len(body), len(header)))
    for i, row in enumerate(body):
        if len(row) != len(header):
            raise FileFormatError(
                f"{p}: line {i + 2} has {len(row)} field(s), the header has {len(header)}"
            )
        try:
            data[i] = [float(c) for c in row]
        except ValueError:
            raise FileFormatError(f"{p}: line {i + 2} holds a non-numeric field: {row}") from None
    return data[:, 0], data[:, 1:], header[1:]


def write_csv(
    path: str | os.PathLike[str],
    t: NDArray[np.float64],
    Y: NDArray[np.float64],
    names: Sequence[str],
) -> None:
    """Write ``t,<names>`` rows with ``repr`` precision (round trip is exact)."""
    with atomic_write(path) as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(["t", *names])
        for tk, row in zip(t, Y, strict=True):
            writer.writerow([repr(float(tk)), *(repr(float(v)) for v in row)])


def read_npz(
    path: str | os.PathLike[str],
) -> tuple[NDArray[np.float64], NDArray[np.float64], list[str]]:
    """Read arrays ``t``, ``Y``, ``names`` from an NPZ file, refusing pickled objects."""
    p = _existing(path)
    try:
        with np.load(p, allow_pickle=False) as data:
            missing = {"t", "Y", "names"} - set(data.files)
            if missing:
                raise FileFormatError(f"{p}: missing array(s) {sorted(missing)}; need t, Y, names")
            t, Y, names = data["t"], data["Y"], data["names"]
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise FileFormatError(f"{p}: not a readable NPZ file ({exc})") from exc
    if names.dtype.kind != "U":
        raise FileFormatError(f"{p}: 'names' must be an array of strings")
    return t, Y, [str(n) for n in names.reshape(-1)]


def write_npz(
    path: str | os.PathLike[str],
    t: NDArray[np.float64],
    Y: NDArray[np.float64],
    names: Sequence[str],
) -> None:
    """Write a compressed NPZ with arrays ``t``, ``Y``, ``names``."""
    with atomic_write(path, "wb") as fh:
        np.savez_compressed(fh, t=t, Y=Y, names=np.array(list(names), dtype=str))
