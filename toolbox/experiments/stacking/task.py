"""The stacking task: the boxes, where they start, the order of the stack, the tolerances.

The table scene (``robots/scenes/table.xml``) has four cubic boxes ``box_0`` .. ``box_3``.
"""

from __future__ import annotations

__all__ = [
    "BOX",
    "DEFAULT_ORDER",
    "DEFAULT_POSITIONS",
    "DEFAULT_YAWS_DEG",
    "TOLERANCE_XY",
    "TOLERANCE_YAW_DEG",
    "TOLERANCE_Z",
]

#: edge of the cubic boxes [m] (robots/scenes/table.xml)
BOX = 0.05
#: the four boxes' new positions on the table (x, y of their centres, table frame) [m]
DEFAULT_POSITIONS: dict[str, tuple[float, float]] = {
    "box_0": (-0.15, -0.12),
    "box_1": (0.16, -0.14),
    "box_2": (0.05, 0.02),
    "box_3": (-0.12, 0.16),
}
#: the stack from the bottom up
DEFAULT_ORDER = ("box_2", "box_0", "box_3", "box_1")
#: success criterion: a box is in place if its centre is this close to its target,
#: horizontally / vertically [m]
TOLERANCE_XY, TOLERANCE_Z = 0.01, 0.005
#: the rotated stack: the yaw each moved box is placed with [deg] (+: counter-clockwise seen from
#: above; the boxes lie upright at yaw 0 and the bottom box stays as it lies): a twisted tower
DEFAULT_YAWS_DEG: dict[str, float] = {"box_0": 30.0, "box_3": -20.0, "box_1": 40.0}
#: success criterion of the rotated stack: a placed box's yaw within this of its plan [deg]
#: (modulo a cube's quarter turn)
TOLERANCE_YAW_DEG = 3.0
