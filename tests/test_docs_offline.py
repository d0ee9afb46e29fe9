"""scripts/check_docs_offline.py: the built docs load no script or stylesheet from the network."""

from __future__ import annotations

import runpy
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CHECK = runpy.run_path(str(ROOT / "scripts" / "check_docs_offline.py"))


def _page(folder: Path, name: str, head: str) -> None:
    (folder / name).parent.mkdir(parents=True, exist_ok=True)
    (folder / name).write_text(f"<html><head>{head}</head><body><p>x</p></body></html>")


def test_local_assets_pass(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _page(tmp_path, "index.html", '<script defer src="_static/mathjax/tex-svg.js"></script>')
    _page(tmp_path, "api/a.html", '<link rel="stylesheet" href="../_static/furo.css">')
    _page(tmp_path, "b.html", '<a href="https://example.org">a link is fine</a>')
    assert CHECK["main"]([str(tmp_path)]) == 0
    assert "3 pages, no remote script" in capsys.readouterr().out


@pytest.mark.parametrize(
    "head",
    [
        '<script src="https://cdn.jsdelivr.net/npm/mathjax@4/tex-mml-chtml.js"></script>',
        '<script src="//cdn.example.org/x.js"></script>',
        '<link rel="preload stylesheet" href="HTTP://fonts.example.org/f.css">',
    ],
)
def test_a_remote_script_or_stylesheet_fails(tmp_path: Path, head: str, capsys) -> None:
    _page(tmp_path, "ok.html", "")
    _page(tmp_path, "sub/page.html", head)
    assert CHECK["main"]([str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert "sub/page.html" in out and "ok.html" not in out and "1 remote" in out


def test_no_pages_is_a_usage_error(tmp_path: Path) -> None:
    assert CHECK["main"]([str(tmp_path)]) == 2
    assert CHECK["main"]([str(tmp_path / "missing")]) == 2
