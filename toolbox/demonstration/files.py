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

from .._files import atomic_write, check_input_file, read_text
from ..exceptions import FileFormatError, NonFiniteError

__all__ = ["MAX_FILE_BYTES", "MAX_FILE_SAMPLES", "read_csv", "read_npz", "write_csv", "write_npz"]

#: Files larger than this are refused [bytes] (a demonstration is minutes at 1 kHz, not gigabytes).
MAX_FILE_BYTES = 64 * 1024**2
#: Most samples (rows) read from a demonstration file: 100 s at 1 kHz, or 55 min of a 30 Hz camera.
MAX_FILE_SAMPLES = 100_000
#: Most columns (dimensions) of a demonstration file.
MAX_FILE_COLUMNS = 64


def _existing(path: str | os.PathLike[str]) -> Path:
    p = check_input_file(path, "demonstration file", max_bytes=MAX_FILE_BYTES)
    if p.stat().st_size == 0:
        raise FileFormatError(f"{p}: the file is empty")
    return p


def _too_many(p: Path, rows: int, cols: int) -> None:
    if rows > MAX_FILE_SAMPLES:
        raise FileFormatError(
            f"{p}: {rows} samples; at most {MAX_FILE_SAMPLES} are read (e.g. 100 s at 1 kHz): "
            "resample or cut the recording first"
        )
    if cols > MAX_FILE_COLUMNS:
        raise FileFormatError(f"{p}: {cols} columns; at most {MAX_FILE_COLUMNS} are read")


def read_csv(
    path: str | os.PathLike[str],
) -> tuple[NDArray[np.float64], NDArray[np.float64], list[str]]:
    """Read ``t,<name>...`` CSV; returns ``(t, Y, names)`` unvalidated beyond parsing.

    Raises:
        FileFormatError: no such file, no header, ragged rows, a field that is not a number.
        NonFiniteError: a NaN or infinite value; the message names its line and column.
    """
    p = _existing(path)
    text = read_text(p, "demonstration file", max_bytes=MAX_FILE_BYTES, encoding="utf-8-sig")
    try:
        rows = []
        for row in csv.reader(io.StringIO(text)):
            if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#"):
                rows.append(row)
                _too_many(p, len(rows) - 1, len(row) - 1)
    except csv.Error as exc:
        raise FileFormatError(f"{p}: not a CSV file of numbers ({exc})") from None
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
    bad = ~np.isfinite(data)
    if bad.any():
        rows_bad, cols_bad = np.nonzero(bad)
        first = f"line {int(rows_bad[0]) + 2}, column {header[int(cols_bad[0])]!r}"
        more = f" ({int(bad.sum())} such values in all)" if bad.sum() > 1 else ""
        raise NonFiniteError(
            f"{p}: {first} is {data[rows_bad[0], cols_bad[0]]:g}{more}; every value must be a "
            "finite number (fill or cut out a gap in the recording before learning it)"
        )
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
        _check_npz_headers(p)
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


def _check_npz_headers(p: Path) -> None:
    """Refuse an NPZ whose arrays declare more than a demonstration file holds, before loading."""
    with zipfile.ZipFile(p) as archive:
        members = archive.infolist()
        if len(members) > 16:
            raise FileFormatError(f"{p}: {len(members)} arrays; a demonstration holds t, Y, names")
        for info in members:
            if info.file_size > 8 * MAX_FILE_BYTES:
                raise FileFormatError(
                    f"{p}: array {info.filename} unpacks to {info.file_size} bytes; too large"
                )
            with archive.open(info) as fh:
                version = np.lib.format.read_magic(fh)
                if version == (1, 0):
                    shape, _, dtype = np.lib.format.read_array_header_1_0(fh)
                else:
                    shape, _, dtype = np.lib.format.read_array_header_2_0(fh)
            count = int(np.prod(shape, dtype=object))
            if count > MAX_FILE_SAMPLES * (MAX_FILE_COLUMNS + 1) or dtype.itemsize > 1024:
                raise FileFormatError(
                    f"{p}: array {info.filename} declares shape {shape} of {dtype}; at most "
                    f"{MAX_FILE_SAMPLES} samples of {MAX_FILE_COLUMNS} columns are read"
                )


def write_npz(
    path: str | os.PathLike[str],
    t: NDArray[np.float64],
    Y: NDArray[np.float64],
    names: Sequence[str],
) -> None:
    """Write a compressed NPZ with arrays ``t``, ``Y``, ``names``."""
    with atomic_write(path, "wb") as fh:
        np.savez_compressed(fh, t=t, Y=Y, names=np.array(list(names), dtype=str))
