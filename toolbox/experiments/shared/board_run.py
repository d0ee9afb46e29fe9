"""Run a wiping path on the UR5 in MuJoCo and measure how much of the words area the eraser wiped.

The path (x, y on the board, from a generalised skill) is pressed ``depth`` into the board
(z = -depth in the whiteboard frame; the eraser's spring takes it up), mapped through inverse
kinematics (:func:`toolbox.robot.solve_ik`) and simulated (:func:`toolbox.robot.check_trajectory`).
The wiped fraction is measured on MuJoCo's tool face path, back in the board frame, counting only
the steps where the eraser touches the board (:func:`toolbox.robot.coverage_mask`).

If the path is out of the robot's reach (IK fails), nothing is simulated and the robot wipes
nothing (coverage 0); the result says why. For comparison, every run also gives the coverage the
eraser would reach had it followed the planned path exactly (``path_coverage``, counting the samples
on the board) and the fraction of the planned path that wipes outside the words area
(``off_area``: the eraser centre farther from the area than half the eraser).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ...demonstration import Demonstration
from ...exceptions import UnreachableError
from ...robot import CheckReport, IKResult, Robot, Scene, check_trajectory, coverage_mask, solve_ik
from .board_geometry import BOARD_AREA, WordsArea, board_rotation
from .mujoco_verdict import mujoco_verdict

__all__ = ["BoardRun", "run_on_board"]


@dataclass(frozen=True, eq=False)
class BoardRun:
    """One wiping path executed (or not) on the robot.

    Attributes:
        path: the Cartesian path sent to IK, on the IK time base: names ``x, y, z`` [m].
        ik: the IK result, ``None`` if the path was out of reach.
        report: MuJoCo's report, ``None`` if not simulated.
        failure: why the path was not simulated (the IK error), else ``""``.
        coverage: fraction of the words area the robot wiped in MuJoCo, in [0, 1] (0 if the path
            could not be run).
        path_coverage: fraction the planned path would wipe if followed exactly, in [0, 1].
        off_area: fraction of the planned path's samples wiping outside the words area.
        mask: the cells of the area the robot wiped in MuJoCo (ny, nx), rows along y (none if
            the path could not run).
        path_mask: the cells the planned path would wipe if followed exactly (ny, nx).
        tool_xy: the eraser centre on the board (N, 2) [m] (MuJoCo's, or the path's if not
            simulated). touching: (N,) whether the eraser touched the board there.
        simulated: whether the coverage comes from MuJoCo.
    """

    path: Demonstration
    ik: IKResult | None
    report: CheckReport | None
    failure: str
    coverage: float
    path_coverage: float
    off_area: float
    mask: NDArray[np.bool_]
    path_mask: NDArray[np.bool_]
    tool_xy: NDArray[np.float64]
    touching: NDArray[np.bool_]

    @property
    def simulated(self) -> bool:
        """Whether the path ran in MuJoCo."""
        return self.report is not None

    @property
    def passed(self) -> bool:
        """MuJoCo's verdict (``False`` if not simulated)."""
        return self.report is not None and self.report.passed

    def verdict(self) -> str:
        """``PASS``, ``FAIL: <reasons>`` or ``not simulated: <why>`` (:func:`mujoco_verdict`)."""
        return mujoco_verdict(self.report, self.failure)


def run_on_board(
    path: Demonstration,
    area: WordsArea,
    *,
    robot: Robot,
    scene: Scene,
    yaw: float = 0.0,
    depth: float = 0.002,
    rate_hz: float = 250.0,
    n_frames: int = 6,
    progress: Callable[[int, int], None] | None = None,
) -> BoardRun:
    """Press ``path`` onto the board, solve IK, simulate, measure coverage of ``area``.

    Args:
        path: the planned eraser path with dimensions ``x`` and ``y`` in the whiteboard frame [m].
        area: the words area to wipe.
        robot: the UR5 with the eraser (``Robot.for_task("ur5", "whiteboard")``).
        scene: its whiteboard scene (``Scene(robot, "whiteboard")``).
        yaw: the eraser's long side from the board's x axis [rad].
        depth: how far the path is pressed into the board [m].
        rate_hz: sampling rate of the path given to IK [Hz] (MuJoCo interpolates to its step).
        n_frames: number of simulation states kept for rendering.
        progress: ``progress(done, total)`` of the simulation steps.

    Returns:
        The :class:`BoardRun`.
    """
    plan = path.select(("x", "y")).resample(rate_hz) if rate_hz else path.select(("x", "y"))
    P = np.column_stack([plan.Y, np.full(plan.t.size, -depth)])
    cart = Demonstration(plan.t, P, ("x", "y", "z"))
    footprint = robot.tool.size[:2] if robot.tool is not None else (0.12, 0.06)
    on_board = _inside(plan.Y, BOARD_AREA)
    path_mask = coverage_mask(
        area.rectangle, plan.Y, np.full(plan.t.size, yaw), footprint, touching=on_board
    )
    c, s = abs(np.cos(yaw)), abs(np.sin(yaw))
    hx = 0.5 * (footprint[0] * c + footprint[1] * s)
    hy = 0.5 * (footprint[0] * s + footprint[1] * c)
    grown = (area.x_min - hx, area.y_min - hy, area.x_max + hx, area.y_max + hy)
    off = float(np.mean(on_board & ~_inside(plan.Y, grown)) + np.mean(~on_board))
    try:
        ik = solve_ik(robot, plan.t, P, board_rotation(yaw), task_frame="whiteboard")
    except UnreachableError as exc:
        why = " ".join(str(exc).split())
        pc = float(path_mask.mean())
        none = np.zeros_like(path_mask)
        return BoardRun(cart, None, None, why, 0.0, pc, off, none, path_mask, plan.Y, on_board)
    report = check_trajectory(
        scene,
        ik.trajectory,
        target_positions=ik.target_positions,
        n_frames=n_frames,
        progress=progress,
    )
    frame = robot.task_frame("whiteboard")
    on_board = (report.tool_positions - frame.translation) @ frame.rotation
    axis = report.tool_rotations[:, :, 0] @ frame.rotation  # the eraser's long side, board frame
    angles = np.arctan2(axis[:, 1], axis[:, 0])
    mask = coverage_mask(area.rectangle, on_board, angles, footprint, touching=report.touching)
    return BoardRun(
        cart,
        ik,
        report,
        "",
        float(mask.mean()),
        float(path_mask.mean()),
        off,
        mask,
        path_mask,
        on_board[:, :2],
        report.touching.copy(),
    )


def _inside(xy: NDArray[np.float64], rect: tuple[float, float, float, float]) -> NDArray[np.bool_]:
    x0, y0, x1, y1 = rect
    return (xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)
