"""Build hook: the wheel carries what the package reads at run time from ``robots/`` and ``data/``.

The repository keeps the robot configurations, MuJoCo scenes and recordings at its top level
(``robots/``, ``data/``). Building the wheel copies ``robots/`` and the two folders of ``data/``
that the package reads (``samples/``: the bundled video, its camera and ground truth;
``demonstrations/``: the experiments' demonstration CSVs) to ``toolbox/_data/robots`` and
``toolbox/_data/data``, where :mod:`toolbox._resources` reads them with importlib.resources. Any
other folder of ``data/`` stays out of the wheel, whatever it holds: ``data/real/``, the corpus of
real recordings that only the benchmarks and tests read, from the checkout. The copy is made from
real files at build time, so it needs no symbolic links (a Windows checkout) and works from an
sdist as well (``MANIFEST.in`` puts all of ``robots/`` and ``data/`` into it, the corpus too: the
sdist also carries the tests). Everything else is in ``pyproject.toml``.
"""

from __future__ import annotations

import os
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

#: folder of the repository -> where it lands inside the package (only these folders ship)
SHIPPED = {
    "robots": ("toolbox", "_data", "robots"),
    "data/samples": ("toolbox", "_data", "data", "samples"),
    "data/demonstrations": ("toolbox", "_data", "data", "demonstrations"),
}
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
    """``build_py`` that also copies the ``SHIPPED`` folders into ``toolbox/_data/``."""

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
