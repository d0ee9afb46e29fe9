"""What a MuJoCo check reports: the verdict, its reasons and the recorded run."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

__all__ = ["CheckReport", "Collision", "GraspEvent"]


class GraspEvent(NamedTuple):
    """Weld (``attach=True``) or release a box at a time of the trajectory [s]."""

    time: float
    box: str
    attach: bool


@dataclass(frozen=True)
class Collision:
    """Contacts of one geom pair that should not be there.

    Attributes:
        geom1, geom2: geom names. first_time: first contact [s]. steps: number of steps in contact.
        depth: largest penetration [m].
    """

    geom1: str
    geom2: str
    first_time: float
    steps: int
    depth: float


@dataclass(frozen=True, eq=False)
class CheckReport:
    """Outcome of :func:`check_trajectory` (arrays are per simulation step, N steps).

    Attributes:
        passed: the verdict. reasons: why it failed (empty if it passed).
        t: simulation times (N,) [s]. q: simulated joint positions (N, nq) [rad].
        q_command: commanded positions (N, nq) [rad]. tracking_error: largest ``abs(q - q_command)``
            [rad].
        position_limit_violations: steps where a joint (commanded or simulated) leaves its limits.
        velocity_limit_violations: steps where a commanded or simulated joint speed is above its
            limit.
        collisions: unintended contacts. tcp_positions (N, 3) [m], tcp_rotations (N, 3, 3): TCP pose
            in the base frame (rigid: without the tool's spring).
        tool_positions (N, 3) [m], tool_rotations (N, 3, 3): pose of the tool's face (the eraser,
            on its spring) in the base frame; the TCP's without a tool.
        in_contact (N,): the tool has an allowed contact (the eraser on the board).
        touching (N,): the tool touches: an allowed contact, or the tool face closer than
            ``touch_distance`` to the scene's task surface (the plane z = 0 of its task frame).
        press_depth: deepest allowed tool contact [m].
        path_error: max distance of the TCP from the Cartesian target [m] (NaN without a target).
        orientation_error: max rotation angle of the TCP from the target orientation [rad] (NaN
            without target orientations).
        tool_tilt: max angle between the tool face's axis and the normal of the scene's task
            surface [rad] (0 when the eraser lies flat on the board; NaN without a scene).
        boxes: final box positions in the scene's task frame [m]. real_time_factor: simulated time
            per wall-clock time.
    """

    passed: bool
    reasons: tuple[str, ...]
    t: NDArray[np.float64]
    q: NDArray[np.float64]
    q_command: NDArray[np.float64]
    tracking_error: float
    position_limit_violations: int
    velocity_limit_violations: int
    collisions: tuple[Collision, ...]
    tcp_positions: NDArray[np.float64]
    tcp_rotations: NDArray[np.float64]
    tool_positions: NDArray[np.float64]
    tool_rotations: NDArray[np.float64]
    in_contact: NDArray[np.bool_]
    touching: NDArray[np.bool_]
    press_depth: float
    path_error: float
    orientation_error: float = float("nan")
    tool_tilt: float = float("nan")
    boxes: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    real_time_factor: float = float("nan")
    frames: tuple[NDArray[np.float64], ...] = ()

    def summary(self) -> str:
        """A readable multi-line report."""
        lines = [
            f"verdict: {'PASS' if self.passed else 'FAIL'}",
            f"simulated {self.t[-1] - self.t[0]:.3f} s in {self.t.size} steps "
            f"({self.real_time_factor:.1f}x real time)",
            f"tracking error (max): {self.tracking_error:.2e} rad",
            f"joint position limit violations: {self.position_limit_violations} steps",
            f"joint velocity limit violations: {self.velocity_limit_violations} steps",
            f"collisions: {len(self.collisions)} pair(s)",
        ]
        lines += [
            f"  {c.geom1} <-> {c.geom2}: from t = {c.first_time:.3f} s, {c.steps} steps, "
            f"depth {c.depth * 1e3:.1f} mm"
            for c in self.collisions
        ]
        if np.isfinite(self.path_error):
            lines.append(f"tool path vs target (max): {self.path_error * 1e3:.2f} mm")
        if np.isfinite(self.orientation_error):
            lines.append(
                f"tool orientation vs target (max): {np.degrees(self.orientation_error):.2f} deg"
            )
        if np.isfinite(self.tool_tilt):
            lines.append(
                f"tool tilt from the surface normal (max): {np.degrees(self.tool_tilt):.2f} deg"
            )
        if self.touching.any():
            lines.append(f"tool touching the scene: {100 * self.touching.mean():.1f}% of the steps")
        if self.press_depth > 0:
            lines.append(f"tool pressed into the scene (max): {self.press_depth * 1e3:.2f} mm")
        for name, p in self.boxes.items():
            lines.append(f"{name}: ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m")
        lines += [f"reason: {r}" for r in self.reasons]
        return "\n".join(lines)
