"""The shared report writer: tables as CSV, numbers as JSON, figures as PNG, one Markdown page.

An experiment writes everything into a staging folder beside its output folder; only when the whole
experiment succeeded is the staging folder moved into place (an older report there is replaced). A
failed experiment leaves no output behind.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import shutil
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..._files import atomic_write
from ...exceptions import FileFormatError

__all__ = ["Report", "check_destination", "staged_folder", "to_json_value"]


def to_json_value(value: Any) -> Any:
    """Plain JSON values from numpy scalars and arrays, tuples, paths; NaN and inf become None."""
    if isinstance(value, Mapping):
        return {str(k): to_json_value(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_json_value(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_json_value(value.tolist())
    if isinstance(value, np.bool_ | bool):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating | float):
        f = float(value)
        return f if math.isfinite(f) else None
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value


def _cell(value: Any) -> str:
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, float | np.floating):
        f = float(value)
        if not math.isfinite(f):
            return "-"
        return f"{f:.4g}"
    return str(value)


def check_destination(out_dir: str | os.PathLike[str]) -> Path:
    """Check before any work that a report can be written to ``out_dir``; returns it as a path.

    Raises:
        FileFormatError: the parent folder does not exist, or ``out_dir`` is a file.
    """
    dest = Path(out_dir)
    parent = dest.parent if str(dest.parent) else Path(".")
    if not parent.is_dir():
        raise FileFormatError(f"cannot write the report into {dest}: {parent} does not exist")
    if dest.exists() and not dest.is_dir():
        raise FileFormatError(f"cannot write the report into {dest}: it is a file")
    return dest


@contextlib.contextmanager
def staged_folder(out_dir: str | os.PathLike[str]) -> Iterator[Path]:
    """A fresh folder to write a report into; moved to ``out_dir`` only if the block succeeds.

    Args:
        out_dir: the report folder. Its parent must exist; an existing ``out_dir`` is replaced.

    Raises:
        FileFormatError: the parent folder does not exist, or ``out_dir`` is a file.
    """
    dest = check_destination(out_dir)
    parent = dest.parent if str(dest.parent) else Path(".")
    try:
        stage = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", suffix=".tmp", dir=parent))
    except OSError as exc:
        raise FileFormatError(f"cannot write the report into {dest}: {exc.strerror}") from None
    try:
        yield stage
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    old = None
    if dest.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", suffix=".old", dir=parent))
        os.replace(dest, old / dest.name)
    os.replace(stage, dest)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


class Report:
    """Collects the files and the Markdown page of one experiment's report.

    Args:
        folder: where the files go (a :func:`staged_folder`).
        title: the page's title.
    """

    def __init__(self, folder: str | os.PathLike[str], title: str) -> None:
        self.folder = Path(folder)
        self._lines: list[str] = [f"# {title}", ""]

    def text(self, markdown: str) -> None:
        """Add a paragraph (or any Markdown) to the page."""
        self._lines += [markdown.rstrip(), ""]

    def heading(self, title: str) -> None:
        """Add a second-level heading."""
        self._lines += [f"## {title}", ""]

    def table(
        self,
        name: str,
        rows: Sequence[Mapping[str, Any]],
        *,
        caption: str = "",
        show: bool = True,
    ) -> Path:
        """Write ``rows`` to ``<name>.csv`` and (if ``show``) put them on the page as a table.

        Args:
            name: file stem.
            rows: one mapping per row, the same keys in each (the columns, in order).
            caption: a line above the table.
            show: also show the table on the page.

        Returns:
            The CSV file's path.
        """
        columns = list(rows[0]) if rows else []
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(columns)
        for row in rows:
            values = [to_json_value(row.get(c)) for c in columns]
            writer.writerow(["" if v is None else v for v in values])
        path = self.folder / f"{name}.csv"
        with atomic_write(path) as fh:
            fh.write(buf.getvalue())
        if show and rows:
            if caption:
                self._lines += [f"**{caption}** ([{path.name}]({path.name}))", ""]
            self._lines.append("| " + " | ".join(columns) + " |")
            self._lines.append("|" + "---|" * len(columns))
            for row in rows:
                self._lines.append("| " + " | ".join(_cell(row.get(c)) for c in columns) + " |")
            self._lines.append("")
        return path

    def json(self, name: str, data: Mapping[str, Any]) -> Path:
        """Write ``data`` to ``<name>.json`` (numpy values converted, NaN as null)."""
        path = self.folder / f"{name}.json"
        with atomic_write(path) as fh:
            json.dump(to_json_value(data), fh, indent=2, allow_nan=False)
            fh.write("\n")
        return path

    def figure(self, name: str, fig: Any, caption: str) -> Path:
        """Write a matplotlib figure to ``<name>.png`` and show it on the page."""
        from ...plotting import save_figure

        path = self.folder / f"{name}.png"
        save_figure(fig, path)
        self.image(path.name, caption)
        return path

    def image(self, relative: str, caption: str) -> None:
        """Show an image file of the report folder (a path relative to it) on the page."""
        self._lines += [f"![{caption}]({relative})", "", f"*{caption}*", ""]

    def link(self, relative: str, what: str) -> None:
        """A bullet linking a file of the report folder."""
        self._lines.append(f"- [{relative}]({relative}): {what}")

    def write(self, name: str = "report") -> Path:
        """Write the page to ``<name>.md``; returns its path."""
        path = self.folder / f"{name}.md"
        with atomic_write(path) as fh:
            fh.write("\n".join(self._lines).rstrip() + "\n")
        return path
