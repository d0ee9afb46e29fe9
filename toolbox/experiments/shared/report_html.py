"""The report as one self-contained HTML page: readable offline, in any browser, sent as one file.

The page is the report's Markdown converted by Python-Markdown (with its ``tables`` and
``fenced_code`` extensions). Every image of the report folder is embedded as a ``data:`` URI, and a
video of the folder (an image reference to a ``.webm`` file) becomes a ``<video>`` element with the
video embedded too; the page loads nothing from anywhere (no script, no style sheet, no font).
"""

from __future__ import annotations

import base64
import html
import xml.etree.ElementTree as etree
from pathlib import Path

import markdown
from markdown.extensions import Extension
from markdown.treeprocessors import Treeprocessor

__all__ = ["EMBED_LIMIT_BYTES", "html_page"]

#: files larger than this are linked, not embedded [bytes]
EMBED_LIMIT_BYTES = 50_000_000
#: media types of the files embedded, by suffix
_MEDIA = {
    ".png": "image/png",
    ".jpg": "image/jpeg",
    ".jpeg": "image/jpeg",
    ".svg": "image/svg+xml",
    ".webm": "video/webm",
    ".mp4": "video/mp4",
}
_VIDEO = {".webm", ".mp4"}

_STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; line-height: 1.5;
       max-width: 64rem; margin: 2rem auto; padding: 0 1rem; color: #1d1d1f; }
h1 { font-size: 1.7rem; border-bottom: 2px solid #ddd; padding-bottom: .3rem; }
h2 { font-size: 1.3rem; margin-top: 2.2rem; border-bottom: 1px solid #eee; }
table { border-collapse: collapse; margin: .8rem 0; font-size: .9rem; display: block;
        overflow-x: auto; }
th, td { border: 1px solid #ccc; padding: .25rem .55rem; text-align: left; }
th { background: #f3f3f3; }
tr:nth-child(even) td { background: #fafafa; }
img, video { max-width: 100%; height: auto; }
p > img + img { margin-left: .3rem; }
code, pre { font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace;
            font-size: .85rem; }
pre { background: #f6f8fa; padding: .7rem; overflow-x: auto; }
em { color: #555; }
"""


class _EmbedFiles(Treeprocessor):
    """Replace references to the report folder's images and videos by ``data:`` URIs."""

    def __init__(self, md: markdown.Markdown, folder: Path) -> None:
        super().__init__(md)
        self.folder = folder

    def run(self, root: etree.Element) -> None:
        for parent in root.iter():
            for i, el in enumerate(list(parent)):
                if el.tag == "img":
                    parent[i] = self._embedded(el)

    def _embedded(self, img: etree.Element) -> etree.Element:
        src = img.get("src", "")
        path = self.folder / src
        suffix = path.suffix.lower()
        inside = path.resolve().parent == self.folder.resolve() and "/" not in src
        if not (inside and suffix in _MEDIA and path.is_file()):
            return img
        big = path.stat().st_size > EMBED_LIMIT_BYTES
        uri = src if big else _data_uri(path, _MEDIA[suffix])
        if suffix not in _VIDEO:
            img.set("src", uri)
            return img
        video = etree.Element("video", {"controls": "controls", "preload": "metadata"})
        video.set("src", uri)
        video.set("title", img.get("alt", ""))
        fallback = etree.SubElement(video, "a", {"href": src})
        fallback.text = f"{src} (this browser cannot play WebM)"
        video.tail = img.tail
        return video


class _EmbedExtension(Extension):
    def __init__(self, folder: Path) -> None:
        super().__init__()
        self.folder = folder

    def extendMarkdown(self, md: markdown.Markdown) -> None:
        md.treeprocessors.register(_EmbedFiles(md, self.folder), "embed_files", 5)


def _data_uri(path: Path, media_type: str) -> str:
    return f"data:{media_type};base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def html_page(markdown_text: str, folder: Path, title: str) -> str:
    """The HTML page of a report.

    Args:
        markdown_text: the report's Markdown; images (``![caption](file.png)``) and videos
            (``![caption](file.webm)``) name files of ``folder``.
        folder: the report folder, where the images and videos are read.
        title: the page's title (the browser tab).

    Returns:
        A complete HTML5 document; files of ``folder`` up to :data:`EMBED_LIMIT_BYTES` are
        embedded, larger ones and files elsewhere are left as relative links.
    """
    body = markdown.markdown(
        markdown_text,
        extensions=["tables", "fenced_code", _EmbedExtension(folder)],
        output_format="html",
    )
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{html.escape(title)}</title>\n<style>{_STYLE}</style>\n</head>\n"
        f"<body>\n{body}\n</body>\n</html>\n"
    )
