"""Checks of a robot configuration beyond its format: names, physical values and file confinement.

- A robot *name* (``--robot ur5``) is a plain folder name: no path separators, no ``..``; a robot
  outside the robots folder is given as a path to its ``config.json``.
- Physical parameters are finite and positive where physics needs it (a negative or NaN spring
  stiffness makes MuJoCo's simulation diverge); magnitudes are bounded so that no computation on
  them overflows.
- A scene file, and every file that scene names (``<include file=...>``, meshes, textures), lies in
  the robot's folder or in the shared ``scenes`` folder beside it: a configuration cannot make the
  toolbox read files elsewhere on the machine.
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET
from pathlib import Path

from .._files import read_text
from .exceptions import RobotConfigError

__all__ = [
    "MAX_MAGNITUDE",
    "ROBOT_NAME",
    "allowed_roots",
    "check_physical",
    "check_robot_name",
    "check_scene_file",
]

#: Accepted robot names: a letter or digit, then letters, digits, ``_``, ``-`` or ``.``.
ROBOT_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}$")
#: Largest magnitude of any number in a configuration (SI units: metres, kilograms, N/m, rad/s).
MAX_MAGNITUDE = 1e6
#: Largest scene file read to check its file references [bytes].
MAX_SCENE_BYTES = 16 * 1024**2


def check_robot_name(name: str, available: list[str]) -> str:
    """``name`` if it is a plain robot name (no folders, no ``..``).

    Raises:
        RobotConfigError: the name holds a path separator or ``..``, or other characters.
    """
    if not ROBOT_NAME.match(name) or ".." in name:
        listed = ", ".join(available) or "none found"
        raise RobotConfigError(
            f"robot name {name[:100]!r} is not a plain name (letters, digits, '_', '-', '.'; no "
            f"folders or '..'); available: {listed}; give a robot outside the robots folder as "
            "the path of its config.json"
        )
    return name


def _number(value: object, where: str, *, positive: bool = False, unit: str = "") -> None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise RobotConfigError(f"{where}: expected a number, got {value!r:.60}")
    try:
        f = float(value)
    except OverflowError:
        f = math.inf
    if not math.isfinite(f) or abs(f) > MAX_MAGNITUDE:
        raise RobotConfigError(
            f"{where}: must be a finite number of magnitude at most {MAX_MAGNITUDE:g}{unit}, "
            f"got {value!r:.60}"
        )
    if positive and not f > 0:
        raise RobotConfigError(f"{where}: must be positive{unit}, got {value!r:.60}")


def check_physical(config: object, where: str) -> None:
    """Check the physical values of a parsed :class:`~toolbox.robot.config.RobotConfig`.

    Raises:
        RobotConfigError: a value is not finite, too large, or not positive where it must be:
            tool sizes, masses, spring stiffness and travel, velocity limits; rgba outside [0, 1].
    """
    c = config
    for i, v in enumerate(getattr(c, "home", ())):
        _number(v, f"{where}: home[{i}]", unit=" rad")
    for k, v in getattr(c, "locked_joints", {}).items():
        _number(v, f"{where}: locked_joints.{k}")
    for i, v in enumerate(getattr(c, "velocity_limits", None) or ()):
        _number(v, f"{where}: velocity_limits[{i}]", positive=True, unit=" rad/s")
    for k, tool in getattr(c, "tools", {}).items():
        at = f"{where}: tools.{k}"
        for i, v in enumerate(tool.size):
            _number(v, f"{at}.size[{i}]", positive=True, unit=" m")
        for i, v in enumerate(tool.tcp_xyz):
            _number(v, f"{at}.tcp_xyz[{i}]", unit=" m")
        _number(tool.mass, f"{at}.mass", positive=True, unit=" kg")
        if tool.stiffness is not None:
            _number(tool.stiffness, f"{at}.stiffness", positive=True, unit=" N/m")
        _number(tool.travel, f"{at}.travel", positive=True, unit=" m")
        for i, v in enumerate(tool.rgba):
            if not 0.0 <= v <= 1.0:
                raise RobotConfigError(f"{at}.rgba[{i}]: must lie in [0, 1], got {v!r}")
    for k, frame in getattr(c, "task_frames", {}).items():
        for key in ("xyz", "rpy", "tool_rpy"):
            for i, v in enumerate(getattr(frame, key)):
                _number(v, f"{where}: task_frames.{k}.{key}[{i}]")
        for i, v in enumerate(frame.home or ()):
            _number(v, f"{where}: task_frames.{k}.home[{i}]", unit=" rad")


def allowed_roots(folder: Path) -> tuple[Path, Path]:
    """Where a robot's files may lie: its folder and the shared ``scenes`` folder beside it."""
    own = Path(os.path.realpath(folder))
    return own, own.parent / "scenes"


def _inside(path: Path, roots: tuple[Path, ...]) -> bool:
    real = Path(os.path.realpath(path))
    return any(real == r or r in real.parents for r in roots)


def check_scene_file(path: Path, folder: Path, where: str) -> Path:
    """The scene file ``path`` if it, and every file it names, lies in :func:`allowed_roots`.

    Args:
        path: the scene's MJCF file (already joined to ``folder``).
        folder: the robot's folder (where its ``config.json`` is).
        where: the configuration file, for the message.

    Raises:
        RobotConfigError: the file, an ``<include>`` or an asset file lies outside the allowed
            folders, the file is not readable MJCF XML, or it is not a regular file. A missing
            scene file is left to the scene loader (the configuration's other scenes stay
            usable).
    """
    roots = allowed_roots(folder)
    shown = " or ".join(str(r) for r in roots)
    if not _inside(path, roots):
        raise RobotConfigError(
            f"{where}: scene file {path} lies outside the robot's folder; allowed: {shown}"
        )
    seen: set[Path] = set()
    pending = [Path(os.path.realpath(path))] if path.exists() else []  # missing: told at use
    while pending:
        current = pending.pop()
        if current in seen:
            continue
        seen.add(current)
        text = read_text(current, "scene file", max_bytes=MAX_SCENE_BYTES, error=RobotConfigError)
        if "<!DOCTYPE" in text or "<!ENTITY" in text:
            raise RobotConfigError(f"{where}: scene file {current} declares XML entities")
        try:
            root = ET.fromstring(text)
        except ET.ParseError as exc:
            raise RobotConfigError(f"{where}: scene file {current} is not XML ({exc})") from None
        base = current.parent
        for element in root.iter():
            for key in ("file", "meshdir", "texturedir", "assetdir"):
                name = element.get(key)
                if name is None:
                    continue
                target = base / name
                if not _inside(target, roots):
                    raise RobotConfigError(
                        f"{where}: scene file {current} names {key}={name!r} outside the "
                        f"robot's folder; allowed: {shown}"
                    )
                if element.tag == "include":
                    pending.append(Path(os.path.realpath(target)))
    return path
