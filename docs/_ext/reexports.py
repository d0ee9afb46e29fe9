"""Resolve references to re-exported names (``toolbox.learn``) to where autodoc documents them.

autodoc documents each object once, under the module that defines it
(``toolbox.learning.learn.learn``); the pages and docstrings often name it by its public path
(``toolbox.learn``, ``toolbox.robot.solve_ik``). When such a reference finds no target, this
imports the public path, reads the object's ``__module__`` and ``__qualname__`` and resolves the
reference to that instead; a short name (``Skill.generalize`` in a docstring of
``toolbox.skill.skill``) is looked up in the module whose docstring mentions it. References that
still find nothing stay unresolved, as before.
"""

from __future__ import annotations

import importlib
from typing import Any

from docutils import nodes
from sphinx.addnodes import pending_xref
from sphinx.application import Sphinx
from sphinx.environment import BuildEnvironment

#: only references below these packages are looked up
PACKAGES = ("toolbox",)


def _defining_path(target: str) -> str | None:
    """``module.qualname`` of the object a dotted public path names, or ``None``."""
    parts = target.split(".")
    for split in range(len(parts) - 1, 0, -1):
        try:
            obj: Any = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        try:
            for name in parts[split:]:
                obj = getattr(obj, name)
        except AttributeError:
            return None
        module, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
        if not isinstance(module, str) or not isinstance(qualname, str):
            return None
        return f"{module}.{qualname}"
    return None


def missing_reference(
    app: Sphinx, env: BuildEnvironment, node: pending_xref, contnode: nodes.Element
) -> nodes.Element | None:
    """The ``missing-reference`` handler: retry a ``py`` reference at the defining path."""
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "").lstrip(".")
    module = node.get("py:module") or ""
    if target.startswith(PACKAGES):
        real = _defining_path(target)
    elif module.startswith(PACKAGES):  # a short name, as the module that mentions it sees it
        real = _defining_path(f"{module}.{target}")
    else:
        return None
    if real is None or real == target:
        return None
    retry = node.deepcopy()
    retry["reftarget"] = real
    domain = env.get_domain("py")
    return domain.resolve_xref(
        env, node["refdoc"], app.builder, node["reftype"], real, retry, contnode
    )


def setup(app: Sphinx) -> dict[str, Any]:
    """Register the handler."""
    app.connect("missing-reference", missing_reference)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
