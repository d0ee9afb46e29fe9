"""The robot's URDF for MuJoCo: mesh paths made absolute, SRDF collision pairs."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

from .exceptions import RobotConfigError

__all__ = ["disabled_pairs", "mesh_path", "urdf_for_mujoco"]

_MESH = re.compile(r'(<mesh\b[^>]*?\bfilename=")([^"]*)"')


def _erd_share() -> Path:
    """The installed example-robot-data share folder (its ``robots/`` holds the descriptions)."""
    import example_robot_data as erd

    return Path(erd.getModelPath("ur_description/urdf")).resolve().parent


def mesh_path(uri: str, urdf: Path) -> Path:
    """The file a URDF mesh ``filename`` names, as an absolute path.

    ``package://NAME/rest`` is ``rest`` below the nearest folder named ``NAME`` that holds the URDF
    (the ROS layout ``NAME/urdf/robot.urdf`` + ``NAME/meshes/``), and for
    ``package://example-robot-data/`` the installed example-robot-data; ``file://`` and absolute
    paths are kept; a relative path starts at the URDF's folder.

    Args:
        uri: the ``filename`` attribute as written in the URDF.
        urdf: the URDF file.

    Raises:
        RobotConfigError: a ``package://`` name matches no folder above the URDF.
    """
    if uri.startswith("package://"):
        package, _, rest = uri[len("package://") :].partition("/")
        root = next((p for p in urdf.parents if p.name == package), None)
        if root is None and package == "example-robot-data":
            root = _erd_share()
        if root is None:
            raise RobotConfigError(
                f"{urdf}: mesh {uri!r}: no folder named {package!r} holds the URDF; put the "
                f"meshes below a folder {package}/ that contains the URDF, or write the mesh "
                "paths relative to the URDF's folder"
            )
        return root / rest
    if uri.startswith("file://"):
        return Path(uri[len("file://") :])
    path = Path(uri)
    return path if path.is_absolute() else urdf.parent / path


def urdf_for_mujoco(urdf: Path) -> str:
    """The URDF text with absolute mesh paths, without visuals, with MuJoCo compiler options.

    Raises:
        RobotConfigError: a mesh path cannot be resolved (see :func:`mesh_path`).
    """
    text = urdf.read_text(encoding="utf-8")
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    text = re.sub(r"<visual>.*?</visual>", "", text, flags=re.S)
    text = re.sub(r"<visual\s[^>]*>.*?</visual>", "", text, flags=re.S)
    text = _MESH.sub(lambda m: f'{m.group(1)}{mesh_path(m.group(2), urdf)}"', text)
    compiler = (
        '<compiler strippath="false" fusestatic="false" discardvisual="true" '
        'balanceinertia="true"/>'
    )
    return text.replace("</robot>", f"<mujoco>{compiler}</mujoco></robot>")


def disabled_pairs(model: str, srdf: Path | None = None) -> list[tuple[str, str]]:
    """Link pairs an SRDF marks ``disable_collisions`` (empty without an SRDF).

    Args:
        model: the configuration's model: an example-robot-data name (its SRDF, if it has one, is
            read) or a URDF file's path (then only ``srdf`` counts).
        srdf: an SRDF file named by the configuration, read instead of example-robot-data's.
    """
    if srdf is None:
        srdf = _erd_srdf(model)
    if srdf is None or not srdf.is_file():
        return []
    root = ET.parse(srdf).getroot()
    return [(e.attrib["link1"], e.attrib["link2"]) for e in root.iter("disable_collisions")]


def _erd_srdf(model: str) -> Path | None:
    import example_robot_data as erd

    loader = erd.ROBOTS.get(model)
    if loader is None or not getattr(loader, "srdf_filename", None):
        return None
    return (
        Path(erd.getModelPath(loader.path))
        / loader.path
        / loader.srdf_subpath
        / loader.srdf_filename
    )
