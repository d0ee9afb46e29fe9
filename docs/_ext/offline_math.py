"""Equations that render offline: MathJax 3 from the installed package, copied into the build.

Sphinx's ``sphinx.ext.mathjax`` loads MathJax from a CDN by default, so a page read offline (or on a
machine that blocks the CDN) shows raw TeX. This extension points ``mathjax_path`` at a copy of
MathJax inside the build (``_static/mathjax/``) and copies the files there when the build ends.
The files come from the PyPI package sphinx-mathjax-offline (MathJax 3, Apache-2.0; the ``docs``
extra installs it). The SVG output is used: its glyphs are paths inside the script, so no font file
has to load (browsers refuse web fonts from ``file://`` pages).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import Any

from sphinx.application import Sphinx
from sphinx.config import Config
from sphinx.errors import ExtensionError
from sphinx.util.fileutil import copy_asset

#: the MathJax component loaded by every page with equations (TeX input, SVG output)
COMPONENT = "tex-svg.js"


def mathjax_dir() -> Path:
    """The MathJax folder of the installed sphinx-mathjax-offline package."""
    spec = importlib.util.find_spec("sphinx-mathjax-offline")
    if spec is None or spec.origin is None:
        raise ExtensionError(
            "offline_math: MathJax not found; install the docs extra "
            "(pip install -e '.[docs]', which brings sphinx-mathjax-offline)"
        )
    folder = Path(spec.origin).parent / "static" / "mathjax"
    if not (folder / COMPONENT).is_file():
        raise ExtensionError(f"offline_math: {folder / COMPONENT} is missing")
    return folder


def _configure(app: Sphinx, config: Config) -> None:
    mathjax_dir()  # fail early, before any page is written
    config.mathjax_path = f"mathjax/{COMPONENT}"


def _copy(app: Sphinx, exc: Exception | None) -> None:
    if exc is None and app.builder.format == "html":
        copy_asset(mathjax_dir(), Path(app.outdir) / "_static" / "mathjax")


def setup(app: Sphinx) -> dict[str, Any]:
    app.setup_extension("sphinx.ext.mathjax")
    app.connect("config-inited", _configure)
    app.connect("build-finished", _copy)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
