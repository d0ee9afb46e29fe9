"""Build hook: the wheel carries the repository's ``robots/`` and ``data/`` as package data.

The repository keeps the robot configurations, MuJoCo scenes and sample recordings at its top level
(``robots/``, ``data/``). Building the wheel copies them to ``toolbox/_data/robots`` and
``toolbox/_data/data``, where :mod:`toolbox._resources` reads them with importlib.resources. The
copy is made from real files at build time, so it needs no symbolic links (a Windows checkout) and
works from an sdist as well (``MANIFEST.in`` puts both folders into it). Everything else is in
``pyproject.toml``.
"""

from __future__ import annotations

import os
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

#: top-level folder of the repository -> where it lands inside the package
SHIPPED = {"robots": ("toolbox", "_data", "robots"), "data": ("toolbox", "_data", "data")}
#: never shipped from those folders
SKIPPED = {"__pycache__", ".DS_Store", ".gitignore"}
ROOT = Path(__file__).resolve().parent


def _shipped_files() -> list[tuple[Path, tuple[str, ...]]]:
    """Each file of the shipped folders, as (source path, destination parts inside build_lib)."""
    found = []
    for folder, dest in SHIPPED.items():
        source = ROOT / folder
        if not source.is_dir():
            raise SystemExit(f"cannot build dmp-toolbox: the folder {source} is missing")
        for path in sorted(source.rglob("*")):
            rel = path.relative_to(source)
            if path.is_file() and not SKIPPED.intersection(rel.parts):
                found.append((path, (*dest, *rel.parts)))
    return found


class BuildPyWithData(build_py):
    """``build_py`` that also copies ``robots/`` and ``data/`` into ``toolbox/_data/``."""

    def run(self) -> None:
        """Build the modules, then copy the shipped folders (not for an editable install)."""
        super().run()
        if self.editable_mode:  # an editable install reads the checkout's own folders
            return
        for source, parts in _shipped_files():
            target = os.path.join(self.build_lib, *parts)
            self.mkpath(os.path.dirname(target))
            self.copy_file(str(source), target, preserve_mode=False)

    def get_outputs(self, include_bytecode: bool = True) -> list[str]:  # type: ignore[override]
        """The built modules and the copied data files."""
        outputs = list(super().get_outputs(include_bytecode))
        if not self.editable_mode:
            outputs += [os.path.join(self.build_lib, *parts) for _, parts in _shipped_files()]
        return outputs


setup(cmdclass={"build_py": BuildPyWithData})
