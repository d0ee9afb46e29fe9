"""Per-robot configuration: ``robots/<name>/config.json`` (data, not code).

A configuration names the model to load (an example-robot-data name, or a URDF file of the user's
own), the tool frame, a home
configuration, joints to lock (the Panda's fingers), velocity limits when the model lacks them,
tools mounted on the flange (the eraser) and the task frames and scenes placed in the robot's base
frame. See
``robots/README.md`` for the file format.

Robots are looked up by name in the user's folders (``DMP_TOOLBOX_ROBOTS``) and then among the
robots that ship with the package (:mod:`toolbox._resources`).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._files import loads_json, read_text
from .._resources import bundled_robots_dir, robot_dirs, scenes_dir
from .config_checks import check_physical, check_robot_name, check_scene_file
from .exceptions import RobotConfigError, UnknownNameError

__all__ = [
    "ROBOTS_DIR",
    "RobotConfig",
    "SceneConfig",
    "TaskFrameConfig",
    "ToolConfig",
    "available_robots",
    "load_config",
]

#: The robots that ship with the package (``robots/`` of the repository); the user's folders named
#: by ``DMP_TOOLBOX_ROBOTS`` are searched before it (:func:`toolbox._resources.robot_dirs`).
ROBOTS_DIR = bundled_robots_dir()

SCHEMA_VERSION = 1
#: Largest configuration file read [bytes].
MAX_CONFIG_BYTES = 1024**2


@dataclass(frozen=True)
class ToolConfig:
    """A rigid tool on the flange: its geometry (for MuJoCo) and its tool centre point (for IK).

    Attributes:
        name: tool name, e.g. ``"eraser"``.
        size: box edge lengths (3,) in the tool frame [m]; the box spans z in [0, size[2]].
        tcp_xyz: tool centre point in the robot's tool frame (3,) [m], e.g. the eraser's face.
        mass: tool mass [kg].
        rgba: colour for rendering (4,).
        stiffness: spring stiffness along the tool axis [N/m] for a compliant tool (the eraser), or
            ``None`` for a rigid one.
        travel: spring travel either way [m].
    """

    name: str
    size: tuple[float, float, float]
    tcp_xyz: tuple[float, float, float]
    mass: float = 0.1
    rgba: tuple[float, float, float, float] = (0.2, 0.3, 0.8, 1.0)
    stiffness: float | None = None
    travel: float = 0.01


@dataclass(frozen=True)
class TaskFrameConfig:
    """A named task frame placed in the robot base frame, with the tool orientation used in it.

    Attributes:
        name: frame name (``"whiteboard"``, ``"table"``).
        xyz: origin in the base frame (3,) [m].
        rpy: orientation in the base frame, URDF roll-pitch-yaw (3,) [rad].
        tool_rpy: default tool orientation in this frame (3,) [rad] (the tool axis into the board).
        tool: name of the tool used in this frame, or ``None`` for the bare tool frame.
        home: joint configuration to start from in this frame, or ``None`` for the robot's home.
    """

    name: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    tool_rpy: tuple[float, float, float]
    tool: str | None = None
    home: tuple[float, ...] | None = None


@dataclass(frozen=True)
class SceneConfig:
    """A MuJoCo scene: an MJCF file placed at a task frame.

    Attributes:
        name: scene name (``"whiteboard"``, ``"table"``).
        file: path of the MJCF file.
        task_frame: the task frame the scene file's origin is placed at.
        allowed_contacts: pairs of geom name patterns (:mod:`fnmatch`) whose contacts are intended;
            ``"tool"`` stands for the tool's geom.
    """

    name: str
    file: Path
    task_frame: str
    allowed_contacts: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class RobotConfig:
    """Everything the toolbox needs to know about one robot (see the module docstring).

    ``model`` is an example-robot-data name (``"ur5"``) or the path of a URDF file (it ends in
    ``.urdf``; relative to ``folder``, the configuration's folder): the config's ``urdf`` or
    ``model`` entry as written. ``srdf`` is the SRDF file of a URDF given by path (its
    ``disable_collisions`` pairs), or ``None``.
    """

    name: str
    model: str
    tool_frame: str
    home: tuple[float, ...]
    folder: Path
    locked_joints: dict[str, float] = field(default_factory=dict)
    velocity_limits: tuple[float, ...] | None = None
    tools: dict[str, ToolConfig] = field(default_factory=dict)
    task_frames: dict[str, TaskFrameConfig] = field(default_factory=dict)
    scenes: dict[str, SceneConfig] = field(default_factory=dict)
    srdf: Path | None = None

    def task_frame(self, name: str) -> TaskFrameConfig:
        """The task frame ``name``; raises :class:`UnknownNameError` listing the valid names."""
        return _pick(self.task_frames, name, f"task frame of robot {self.name!r}")

    def scene(self, name: str) -> SceneConfig:
        """The scene ``name``; raises :class:`UnknownNameError` listing the valid names."""
        return _pick(self.scenes, name, f"scene of robot {self.name!r}")

    def tool(self, name: str) -> ToolConfig:
        """The tool ``name``; raises :class:`UnknownNameError` listing the valid names."""
        return _pick(self.tools, name, f"tool of robot {self.name!r}")


def _pick(table: dict[str, Any], name: str, what: str) -> Any:
    if name not in table:
        valid = ", ".join(sorted(table)) or "none"
        raise UnknownNameError(f"unknown {what}: {name!r}; valid: {valid}")
    return table[name]


def available_robots() -> list[str]:
    """Names of the robots with a ``config.json`` in the user's folders or the bundled ones."""
    return sorted({p.parent.name for d in robot_dirs() for p in d.glob("*/config.json")})


def _find_robot(name: str) -> Path | None:
    """``<folder>/<name>/config.json`` of the first robot folder that has it, or ``None``."""
    return next((p for d in robot_dirs() if (p := d / name / "config.json").is_file()), None)


def _model_entry(raw: dict[str, Any], folder: Path, where: str) -> tuple[str, Path | None]:
    """The ``urdf`` (or older ``model``) entry, checked, and the SRDF file if one is named."""
    if "urdf" in raw and "model" in raw:
        raise RobotConfigError(f"{where}: give either 'urdf' or 'model', not both")
    model = raw.get("urdf", raw.get("model"))
    if not isinstance(model, str) or not model:
        raise RobotConfigError(
            f"{where}: missing key 'urdf': a URDF file (relative to the config's folder) "
            "or an example-robot-data name such as 'ur5'"
        )
    if model.endswith(".urdf"):
        _own_file(folder / model, folder, "URDF", where)
    srdf = raw.get("srdf")
    if srdf is None:
        return model, None
    return model, _own_file(folder / str(srdf), folder, "SRDF", where)


def _own_file(path: Path, folder: Path, what: str, where: str) -> Path:
    """``path`` resolved, if it is a file inside the robot's folder (as scene files must be)."""
    real, own = Path(os.path.realpath(path)), Path(os.path.realpath(folder))
    if own not in real.parents:
        raise RobotConfigError(
            f"{where}: the {what} file {path} lies outside the robot's folder {own}; copy the "
            "robot description into that folder"
        )
    if not real.is_file():
        raise RobotConfigError(f"{where}: the {what} file {path} does not exist")
    return real


def _scene_file(value: Any, folder: Path, where: str) -> Path:
    """A scene's MJCF file: a path relative to the config's folder, or a bundled scene's name.

    A bundled scene is package data (trusted); a file of the user's must lie in the robot's folder
    or the ``scenes`` folder beside it (:func:`~toolbox.robot.config_checks.check_scene_file`); a
    missing one is reported when the scene is built.
    """
    name = str(value)
    if "/" not in name and not name.endswith(".xml"):
        bundled = scenes_dir() / f"{name}.xml"
        try:
            found = bundled.is_file()
        except (OSError, ValueError):  # a name too long for the file system, a NUL
            found = False
        if found:
            return bundled.resolve()
        valid = ", ".join(sorted(p.stem for p in scenes_dir().glob("*.xml")))
        raise RobotConfigError(
            f"{where}: no bundled scene {name!r}; bundled: {valid}, or give an .xml file "
            "relative to the config's folder"
        )
    return check_scene_file(folder / name, folder, where).resolve()


def _floats(value: Any, n: int | None, where: str) -> tuple[float, ...]:
    if not isinstance(value, list) or (n is not None and len(value) != n):
        size = f"{n} numbers" if n is not None else "a list of numbers"
        raise RobotConfigError(f"{where}: expected {size}, got {value!r}")
    try:
        out = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise RobotConfigError(f"{where}: expected numbers, got {value!r}") from None
    if not all(math.isfinite(v) for v in out):
        raise RobotConfigError(f"{where}: values must be finite, got {value!r}")
    return out


def _section(raw: dict[str, Any], key: str, where: str) -> dict[str, Any]:
    value = raw.get(key, {})
    if not isinstance(value, dict):
        raise RobotConfigError(f"{where}: {key!r} must be an object, got {type(value).__name__}")
    return value


def _parse(raw: dict[str, Any], folder: Path, where: str) -> RobotConfig:
    if raw.get("schema_version") != SCHEMA_VERSION:
        raise RobotConfigError(f"{where}: schema_version must be {SCHEMA_VERSION}")
    try:
        name, tool_frame = str(raw["name"]), str(raw["tool_frame"])
        home = _floats(raw["home"], None, f"{where}: home")
    except KeyError as exc:
        raise RobotConfigError(f"{where}: missing key {exc.args[0]!r}") from None
    model, srdf = _model_entry(raw, folder, where)
    tools = {
        k: ToolConfig(
            name=k,
            size=_floats(v.get("size"), 3, f"{where}: tools.{k}.size"),  # type: ignore[arg-type]
            tcp_xyz=_floats(v.get("tcp_xyz"), 3, f"{where}: tools.{k}.tcp_xyz"),  # type: ignore[arg-type]
            mass=float(v.get("mass", 0.1)),
            rgba=_floats(v.get("rgba", [0.2, 0.3, 0.8, 1.0]), 4, f"{where}: tools.{k}.rgba"),  # type: ignore[arg-type]
            stiffness=None if v.get("stiffness") is None else float(v["stiffness"]),
            travel=float(v.get("travel", 0.01)),
        )
        for k, v in _section(raw, "tools", where).items()
    }
    frames = {}
    for k, v in _section(raw, "task_frames", where).items():
        tool = v.get("tool")
        if tool is not None and tool not in tools:
            raise RobotConfigError(f"{where}: task frame {k!r} uses unknown tool {tool!r}")
        frames[k] = TaskFrameConfig(
            name=k,
            xyz=_floats(v.get("xyz"), 3, f"{where}: task_frames.{k}.xyz"),  # type: ignore[arg-type]
            rpy=_floats(v.get("rpy"), 3, f"{where}: task_frames.{k}.rpy"),  # type: ignore[arg-type]
            tool_rpy=_floats(v.get("tool_rpy"), 3, f"{where}: task_frames.{k}.tool_rpy"),  # type: ignore[arg-type]
            tool=tool,
            home=None
            if v.get("home") is None
            else _floats(v["home"], len(home), f"{where}: {k}.home"),
        )
    scenes = {}
    for k, v in _section(raw, "scenes", where).items():
        if v.get("task_frame") not in frames:
            raise RobotConfigError(
                f"{where}: scene {k!r} names unknown task frame {v.get('task_frame')!r}"
            )
        pairs = tuple((str(a), str(b)) for a, b in v.get("allowed_contacts", []))
        file = _scene_file(v["file"], folder, f"{where}: scenes.{k}.file")
        scenes[k] = SceneConfig(k, file, v["task_frame"], pairs)
    vlim = raw.get("velocity_limits")
    return RobotConfig(
        name=name,
        model=model,
        tool_frame=tool_frame,
        home=home,
        folder=folder,
        locked_joints={str(k): float(v) for k, v in _section(raw, "locked_joints", where).items()},
        velocity_limits=None
        if vlim is None
        else _floats(vlim, len(home), f"{where}: velocity_limits"),
        tools=tools,
        task_frames=frames,
        scenes=scenes,
        srdf=srdf,
    )


def load_config(robot: str | os.PathLike[str]) -> RobotConfig:
    """Load a robot's configuration by name (``"ur5"``, ``"panda"``) or from a ``config.json`` path.

    A name is looked up in the folders of ``DMP_TOOLBOX_ROBOTS`` first, then among the bundled
    robots.

    Raises:
        UnknownNameError: no such robot (the message lists the available ones).
        RobotConfigError: the file is not valid JSON or misses a required entry.
    """
    path = Path(robot)
    if path.suffix != ".json":
        check_robot_name(str(robot), available_robots())
        found = _find_robot(str(robot))
        if found is None:
            valid = ", ".join(available_robots()) or "none found"
            raise UnknownNameError(
                f"unknown robot {str(robot)!r}; available: {valid} (add your own in a folder "
                "named by DMP_TOOLBOX_ROBOTS, or give the path of its config.json)"
            )
        path = found
    text = read_text(
        path, "robot configuration", max_bytes=MAX_CONFIG_BYTES, error=RobotConfigError
    )
    raw = loads_json(text, str(path), error=RobotConfigError)
    if not isinstance(raw, dict):
        raise RobotConfigError(f"{path}: the configuration must be a JSON object")
    try:
        config = _parse(raw, path.parent, str(path))
    except (AttributeError, TypeError, ValueError, OverflowError, KeyError) as exc:
        if isinstance(exc, RobotConfigError):
            raise
        raise RobotConfigError(f"{path}: malformed configuration ({exc!r:.200})") from None
    check_physical(config, str(path))
    return config
