"""Fail when the built HTML docs load a script or stylesheet from the network.

Usage: python scripts/check_docs_offline.py docs/_build/html

The docs must read offline: every <script src> and <link rel="stylesheet" href> must be a file of
the build. Prints each remote reference with its page and exits 1 if there is any.
"""

from __future__ import annotations

import sys
from html.parser import HTMLParser
from pathlib import Path

REMOTE = ("http://", "https://", "//")


class _Remote(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.found: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        url = None
        if tag == "script":
            url = a.get("src")
        elif tag == "link" and "stylesheet" in (a.get("rel") or "").split():
            url = a.get("href")
        if url and url.strip().lower().startswith(REMOTE):
            self.found.append(f"<{tag}> {url}")


def remote_assets(root: Path) -> list[str]:
    """``page: <tag> url`` for every remote script or stylesheet below ``root``."""
    out = []
    for page in sorted(root.rglob("*.html")):
        parser = _Remote()
        parser.feed(page.read_text(encoding="utf-8", errors="replace"))
        out += [f"{page.relative_to(root)}: {item}" for item in parser.found]
    return out


def main(argv: list[str]) -> int:
    if len(argv) != 1 or not Path(argv[0]).is_dir():
        print("usage: check_docs_offline.py HTML_FOLDER (the built docs)", file=sys.stderr)
        return 2
    root = Path(argv[0])
    pages = list(root.rglob("*.html"))
    if not pages:
        print(f"{root}: no HTML pages; build the docs first", file=sys.stderr)
        return 2
    found = remote_assets(root)
    for line in found:
        print(line)
    if found:
        print(f"{len(found)} remote script/stylesheet reference(s): the docs need the network")
        return 1
    print(f"{root}: {len(pages)} pages, no remote script or stylesheet")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
