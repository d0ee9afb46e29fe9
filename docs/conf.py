"""Sphinx configuration of the dmp-toolbox documentation.

Build (warnings are errors, as scripts/test.sh does)::

    .venv/bin/python -m sphinx -W --keep-going -b html docs docs/_build/html

No extension reaches the network and the built pages load nothing from it: intersphinx is off,
MathJax ships inside the build (``_ext/offline_math.py``) and the theme (furo) bundles its assets.
``scripts/check_docs_offline.py`` fails on any remote script or stylesheet in the output.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "docs" / "_ext"))
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("MUJOCO_GL", "egl")

import toolbox  # noqa: E402

project = "dmp-toolbox"
author = "dmp-toolbox developers"
copyright = "2026, dmp-toolbox developers"
release = toolbox.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "offline_math",
    "sphinx.ext.viewcode",
    "clihelp",
    "reexports",
]

templates_path: list[str] = []
exclude_patterns = ["_build", "_ext", "Thumbs.db", ".DS_Store"]
source_suffix = {".rst": "restructuredtext"}
root_doc = "index"
nitpicky = False
default_role = "py:obj"

# --- autodoc: every module documents only what it defines itself ---------------------------------
# ``ignore-module-all`` keeps re-exports (a subpackage's ``__all__``) from being documented twice;
# the package pages show the package docstring and the modules' pages show the members.
autodoc_default_options = {
    "members": True,
    "show-inheritance": True,
    "ignore-module-all": True,
}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_typehints_description_target = "documented_params"
autodoc_preserve_defaults = True
autoclass_content = "class"

# --- napoleon: Google style docstrings ----------------------------------------------------------
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_ivar = True  # "Attributes:" as fields, not as duplicate attribute entries
napoleon_use_rtype = False
napoleon_attr_annotations = False  # types of fields are in the signatures

# --- HTML ---------------------------------------------------------------------------------------
html_theme = "furo"
html_title = f"dmp-toolbox {release}"
html_static_path = ["_static"]
html_css_files = ["wrap.css"]
html_theme_options = {"navigation_with_keys": True}

# Keep numpy's aliases as written: expanded, ArrayLike is a union of numpy's private types.
autodoc_type_aliases = {
    "ArrayLike": "numpy.typing.ArrayLike",
    "NDArray": "numpy.typing.NDArray",
}

# Sphinx 9 prints an alias inside a union (``ArrayLike | None``) by its repr,
# "TypeAliasForwardRef('numpy.typing.ArrayLike') | None"; print its name instead.
from sphinx.util.inspect import TypeAliasForwardRef  # noqa: E402

TypeAliasForwardRef.__repr__ = lambda self: str(self.name)  # type: ignore[method-assign]
