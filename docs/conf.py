"""Sphinx configuration of the dmp-toolbox documentation.

Build (warnings are errors, as scripts/test.sh does)::

    .venv/bin/python -m sphinx -W --keep-going -b html docs docs/_build/html

The build executes the tutorials (``docs/tutorials/*.py``, sphinx-gallery) with
``DMP_TOOLBOX_SMOKE=1`` unless the environment says otherwise, writing their files into a
temporary folder; ``-D plot_gallery=0`` builds the pages without running them (no outputs shown).

No extension reaches the network and the built pages load nothing from it: intersphinx is off,
MathJax ships inside the build (``_ext/offline_math.py``) and the theme (furo) bundles its assets.
``scripts/check_docs_offline.py`` fails on any remote script or stylesheet in the output.
"""

from __future__ import annotations

import atexit
import os
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "docs" / "_ext"))
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("DMP_TOOLBOX_SMOKE", "1")  # the tutorials run with small budgets
if "DMP_TOOLBOX_OUT" not in os.environ:  # the tutorials' files, removed when the build ends
    os.environ["DMP_TOOLBOX_OUT"] = tempfile.mkdtemp(prefix="dmp-toolbox-tutorials-")
    atexit.register(shutil.rmtree, os.environ["DMP_TOOLBOX_OUT"], ignore_errors=True)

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
    "sphinx_gallery.gen_gallery",
    "sphinx.ext.viewcode",
    "clihelp",
    "reexports",
]

templates_path: list[str] = []
# tutorials/ holds the gallery's sources; sphinx-gallery writes their pages into gallery/
exclude_patterns = ["_build", "_ext", "tutorials", "Thumbs.db", ".DS_Store"]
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

# --- sphinx-gallery: the tutorials, executed ----------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": "tutorials",
    "gallery_dirs": "gallery",
    "filename_pattern": r".*\.py$",  # execute every tutorial, not only plot_*.py
    "within_subsection_order": "tutorial_order.TutorialOrder",
    "abort_on_example_error": True,  # a failing tutorial (its assertions) fails the build
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_memory": False,
    "show_signature": False,
    "min_reported_time": 1e9,  # no "Total running time" line: it varies 3x between runs
    "write_computation_times": False,  # that page loads jQuery and DataTables from a CDN
}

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
