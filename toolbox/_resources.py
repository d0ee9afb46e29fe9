"""Files that ship inside the package: robot configurations, MuJoCo scenes and sample recordings.

The repository keeps them at its top level, ``robots/`` and ``data/``. Building the wheel copies
``robots/`` and the folders of ``data/`` read at run time, ``data/samples`` and
``data/demonstrations``, to ``toolbox/_data/robots`` and ``toolbox/_data/data`` (``setup.py``; the
sdist carries both top-level folders whole, ``MANIFEST.in``), so an installed wheel reads them
inside the package, with :mod:`importlib.resources`. The corpus of real recordings,
``data/real``, is not in the wheel: only the benchmarks and tests read it, from a checkout. A
source checkout or an editable install has no ``toolbox/_data``: it reads the checkout's own
``robots/`` and ``data/``, beside the ``toolbox`` folder.

A user's own robot configurations live in folders named by the environment variable
``DMP_TOOLBOX_ROBOTS`` (several separated by ``os.pathsep``, ``:`` on Linux); they are searched
before the bundled robots, so a folder there may also replace one of them.
"""

from __future__ import annotations

import os
from importlib.resources import files
from pathlib import Path

from .exceptions import ToolboxError

__all__ = [
    "ROBOTS_ENV",
    "PackageDataError",
    "bundled_robots_dir",
    "data_dir",
    "data_file",
    "robot_dirs",
    "scenes_dir",
]

#: environment variable naming the user's robot folders (searched before the bundled ones)
ROBOTS_ENV = "DMP_TOOLBOX_ROBOTS"


class PackageDataError(ToolboxError, FileNotFoundError):
    """A file that should ship with the package is missing (a broken or partial install)."""


def _shipped_folder(name: str) -> Path:
    """The shipped folder ``name`` (``"robots"`` or ``"data"``) on disk.

    The wheel's copy ``toolbox/_data/<name>``, else, in a source checkout, ``<name>/`` beside the
    ``toolbox`` folder (the checkout is recognised by its ``pyproject.toml``).
    """
    installed = files("toolbox").joinpath("_data", name)
    if not isinstance(installed, Path):  # a zipped install: the robot models need real files
        raise PackageDataError(
            f"the package data folder _data/{name} is not on disk ({installed!r}); "
            "install dmp-toolbox unzipped (pip install does)"
        )
    if installed.is_dir():
        return installed
    checkout = Path(__file__).resolve().parent.parent
    if (checkout / "pyproject.toml").is_file() and (checkout / name).is_dir():
        return checkout / name
    raise PackageDataError(
        f"the package data folder {installed} is missing; reinstall dmp-toolbox "
        f"(pip install dmp-toolbox) or, in a checkout, restore its top-level {name}/ folder"
    )


def bundled_robots_dir() -> Path:
    """The bundled robots: one ``<name>/config.json`` per robot, MJCF scenes in ``scenes/``."""
    return _shipped_folder("robots")


def scenes_dir() -> Path:
    """The bundled MJCF scenes (``whiteboard.xml``, ``table.xml``)."""
    return bundled_robots_dir() / "scenes"


def robot_dirs() -> list[Path]:
    """Folders searched for ``<name>/config.json``, first match wins.

    The folders named by ``DMP_TOOLBOX_ROBOTS`` (read at each call, empty entries skipped), then
    the bundled robots.
    """
    user = [Path(p).expanduser() for p in os.environ.get(ROBOTS_ENV, "").split(os.pathsep) if p]
    return [*user, bundled_robots_dir()]


def data_dir(*parts: str) -> Path:
    """Where the bundled folder ``data/<parts>`` of the repository is installed.

    An installed wheel holds ``data/samples`` and ``data/demonstrations`` only. Only the shipped
    ``data`` folder itself is checked (:class:`PackageDataError` if it is
    missing), not ``parts``.
    """
    return _shipped_folder("data").joinpath(*parts)


def data_file(*parts: str) -> Path:
    """A bundled data file, ``data/<parts>`` of the repository (e.g. ``"samples", "wipe.mp4"``).

    Raises:
        PackageDataError: the file is not there.
    """
    path = data_dir(*parts)
    if not path.is_file():
        raise PackageDataError(f"the bundled data file data/{'/'.join(parts)} is missing ({path})")
    return path
