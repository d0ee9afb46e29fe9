"""The robot's URDF for MuJoCo: mesh paths resolved to example-robot-data, SRDF collision pairs."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

__all__ = ["disabled_pairs", "urdf_for_mujoco"]


def urdf_for_mujoco(urdf: Path) -> str:
    """The URDF text with absolute mesh paths, without visuals, with MuJoCo compiler options."""
    share = next((p for p in urdf.parents if p.name == "example-robot-data"), None)
    text = urdf.read_text(encoding="utf-8")
    if share is not None:
        text = text.replace("package://example-robot-data/", f"{share}/")
    text = re.sub(r"<visual>.*?</visual>", "", text, flags=re.S)
    compiler = (
        '<compiler strippath="false" fusestatic="false" discardvisual="true" '
        'balanceinertia="true"/>'
    )
    return text.replace("</robot>", f"<mujoco>{compiler}</mujoco></robot>")


def disabled_pairs(model: str) -> list[tuple[str, str]]:
    """Link pairs the robot's SRDF marks ``disable_collisions`` (empty without an SRDF)."""
    import example_robot_data as erd

    loader = erd.ROBOTS[model]
    if not getattr(loader, "srdf_filename", None):
        return []
    srdf = (
        Path(erd.getModelPath(loader.path))
        / loader.path
        / loader.srdf_subpath
        / loader.srdf_filename
    )
    if not srdf.is_file():
        return []
    root = ET.parse(srdf).getroot()
    return [(e.attrib["link1"], e.attrib["link2"]) for e in root.iter("disable_collisions")]
