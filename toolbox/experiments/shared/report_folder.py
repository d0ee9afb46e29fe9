"""The report folder: tables as CSV, numbers as JSON, figures as PNG, videos, one page in two forms.

The page is written as Markdown (``report.md``) and as a self-contained HTML page
(``report.html``, :mod:`.report_html`).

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

__all__ = ["MARKER", "Report", "check_destination", "staged_folder", "to_json_value"]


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


#: The file that marks a folder as a report this toolbox wrote (only such folders are replaced).
MARKER = ".dmp-toolbox-report"


def check_destination(out_dir: str | os.PathLike[str]) -> Path:
    """Check before any work that a report can be written to ``out_dir``; returns it as a path.

    The report folder may be new, empty, or a report folder this toolbox wrote earlier (it holds
    the marker file :data:`MARKER`): a folder holding anything else is never replaced.

    Raises:
        FileFormatError: the parent folder does not exist; ``out_dir`` is a file, a symbolic link,
            the current folder (or holds it), or a non-empty folder this toolbox did not write.
    """
    dest = Path(out_dir)
    if dest.is_symlink():
        raise FileFormatError(
            f"cannot write the report into {dest}: it is a symbolic link; give a folder name"
        )
    resolved = Path(os.path.abspath(dest))
    cwd = Path.cwd()
    if resolved == cwd or resolved in cwd.parents or resolved.parent == resolved:
        raise FileFormatError(
            f"cannot write the report into {dest}: it is the current folder (or holds it); "
            "give a new folder name, e.g. -o report"
        )
    parent = resolved.parent
    if not parent.is_dir():
        raise FileFormatError(f"cannot write the report into {dest}: {parent} does not exist")
    if dest.exists() and not dest.is_dir():
        raise FileFormatError(f"cannot write the report into {dest}: it is a file")
    if dest.is_dir() and not (dest / MARKER).is_file():
        try:
            empty = next(dest.iterdir(), None) is None
        except OSError as exc:
            raise FileFormatError(f"cannot write the report into {dest}: {exc.strerror}") from None
        if not empty:
            raise FileFormatError(
                f"cannot write the report into {dest}: the folder holds files that are not a "
                "report of dmp-toolbox (they would be replaced); give a new or empty folder"
            )
    return resolved


@contextlib.contextmanager
def staged_folder(out_dir: str | os.PathLike[str]) -> Iterator[Path]:
    """A fresh folder to write a report into; moved to ``out_dir`` only if the block succeeds.

    The folder gets the marker file :data:`MARKER`. Whatever the block or the final move leaves
    staged is removed if anything fails; an earlier report is put back if the move fails.

    Args:
        out_dir: the report folder (see :func:`check_destination`); an earlier report there is
            replaced.

    Raises:
        FileFormatError: as :func:`check_destination`, or the folder cannot be written.
    """
    dest = check_destination(out_dir)
    parent = dest.parent
    try:
        stage = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", suffix=".tmp", dir=parent))
    except OSError as exc:
        raise FileFormatError(f"cannot write the report into {dest}: {exc.strerror}") from None
    old: Path | None = None
    try:
        (stage / MARKER).write_text("written by dmp-toolbox; this folder is replaced on re-runs\n")
        yield stage
        check_destination(dest)  # the folder may have changed during the run
        try:
            if dest.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", suffix=".old", dir=parent))
                os.replace(dest, old / dest.name)
            try:
                os.replace(stage, dest)
            except OSError:
                if old is not None:  # put the earlier report back
                    os.replace(old / dest.name, dest)
                raise
        except OSError as exc:
            raise FileFormatError(
                f"cannot write the report into {dest}: {exc.strerror or exc}"
            ) from None
    finally:
        shutil.rmtree(stage, ignore_errors=True)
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
        self.title = title
        self._lines: list[str] = [f"# {title}", ""]
        self._videos: dict[str, str] = {}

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

    def criteria(self, rows: Sequence[Mapping[str, Any]]) -> Path:
        """The experiment's success criteria: a heading, a table and ``success_criteria.csv``.

        Args:
            rows: one per criterion, keys ``criterion`` (what is measured), ``measured``,
                ``required`` and ``met`` (bool).

        Returns:
            The CSV file's path.
        """
        met = all(bool(r["met"]) for r in rows)
        self.heading("Success criteria")
        path = self.table(
            "success_criteria",
            [{k: r[k] for k in ("criterion", "measured", "required", "met")} for r in rows],
            caption="each criterion, measured in this run",
        )
        self.text(f"**{'All success criteria met.' if met else 'Success criteria NOT met.'}**")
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

    def video(self, relative: str, caption: str) -> None:
        """Show a video file of the report folder: a player on the HTML page, a link in Markdown."""
        self._videos[relative] = caption
        self._lines += [f"![{caption}]({relative})", "", f"*{caption}*", ""]

    def link(self, relative: str, what: str) -> None:
        """A bullet linking a file of the report folder."""
        self._lines.append(f"- [{relative}]({relative}): {what}")

    def markdown(self) -> str:
        """The page as Markdown (videos as links: Markdown has no video player)."""
        text = "\n".join(self._lines).rstrip() + "\n"
        for relative, caption in self._videos.items():
            text = text.replace(
                f"![{caption}]({relative})", f"[{caption} (video, WebM)]({relative})"
            )
        return text

    def write(self, name: str = "report") -> Path:
        """Write the page to ``<name>.md`` and ``<name>.html``; returns the Markdown's path.

        The HTML page embeds the folder's images and videos (:mod:`.report_html`): it can be
        sent and read on its own, offline.
        """
        from .report_html import html_page

        path = self.folder / f"{name}.md"
        with atomic_write(path) as fh:
            fh.write(self.markdown())
        page = html_page("\n".join(self._lines), self.folder, self.title)
        with atomic_write(self.folder / f"{name}.html") as fh:
            fh.write(page)
        return path
