"""Experiment 1 from the bundled video with the eraser's orientation learned from it.

The bundled video is captured with its orientation (``capture --orientation``: x, y and the tool
tag's qw, qx, qy, qz in the board frame), learned as a position + orientation skill (one quaternion
DMP for the orientation), generalised to the words area of the captured mode with the eraser's
anchor orientation turned about the board's normal (:data:`DEFAULT_TURN_DEG`), mapped onto the UR5
with full-pose IK (position and orientation) and wiped in MuJoCo.

The quaternion columns are the eraser's rotation from its rest orientation on the board (the task
frame's ``tool_rpy``), as ``dmp-toolbox to-joints`` reads them: ``R_tool = R(q) R_rest``.

Success: the patterns of the captured mode, the orientation reproduced within 1 degree RMS, unit
quaternions (within 1e-9), the full-pose IK within 0.01 rad, MuJoCo passes with the words area
wiped (at least 95 %, the eraser's footprint turned as MuJoCo turned it) and the eraser kept
within 5 degrees of the board's normal throughout (MuJoCo's tool tilt).
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from ..._resources import data_file
from ...demonstration import Demonstration
from ...exceptions import UnreachableError
from ...learning import learn
from ...progress import MessageProgress
from ...robot import (
    CheckReport,
    IKResult,
    Robot,
    Scene,
    check_trajectory,
    coverage_mask,
    solve_ik,
    write_joint_csv,
    write_joint_json,
)
from ...robot.transforms import matrix_from_rpy, quaternion_matrices
from ...robot.video import video_frame_count
from ...skill import Skill
from ..exceptions import ExperimentError
from ..settings import ExperimentSettings
from ..shared.board_figure import plot_board
from ..shared.board_geometry import MODES, WordsArea
from ..shared.mujoco_verdict import mujoco_verdict
from ..shared.orientation_errors import (
    angle_deg,
    norm_error,
    quaternions_of,
    raw_reproduction_rms_deg,
    reproduction_rms_deg,
)
from ..shared.parameter_tables import pattern_rows
from ..shared.progress import Stages
from ..shared.report_folder import Report, check_destination, staged_folder
from ..shared.run_media import write_run_media
from ..shared.skill_figures import new_figure
from ..shared.wipe_request import generalize_request, wipe_request
from ..whiteboard.task import DEFAULT_AREAS, MIN_COVERAGE
from .experiment import _mode_of
from .sample import SAMPLE_SETTINGS, capture_error

__all__ = [
    "DEFAULT_TURN_DEG",
    "MAX_TILT_DEG",
    "OrientedCaptureResult",
    "run_capture_orientation",
]

#: the generalised wipe's anchor orientation: the learned one turned about the board's normal [deg]
DEFAULT_TURN_DEG = 20.0
#: success criterion: the eraser's axis within this of the board's normal in MuJoCo [deg]
MAX_TILT_DEG = 5.0
MAX_REPRODUCTION_DEG, MAX_NORM_ERROR, MAX_IK_ORIENTATION_RAD = 1.0, 1e-9, 0.01
PRESS_M, RATE_HZ = 0.002, 250.0  # how far the path is pressed into the board; IK's rate


@dataclass(frozen=True, eq=False)
class OrientedCaptureResult:
    """What :func:`run_capture_orientation` measured.

    Attributes:
        out_dir: the report folder.
        demonstration: the captured path: x, y [m] and qw..qz in the board frame.
        capture_rmse: RMS error of the captured x, y against the rendered path [m].
        skill: the learned skill (x, y and an orientation).
        mode: the wiping mode the learned patterns show (1 or 2).
        rows: the learned parameters, one row per dimension and one for the orientation (``q``).
        reproduction_deg: orientation reproduction RMS from the (smoothed) demonstration [deg].
        turn_deg: the anchor's turn about the board's normal asked of the generalisation [deg].
        anchor_error_deg: angle of the generalised wipe's mean orientation from the asked one
            (the reproduction's mean orientation turned by ``turn_deg``) [deg].
        generalized: the generalised path (x, y, qw..qz).
        norm_error: largest ``| |q| - 1 |`` of the generalised path.
        ik: the full-pose IK result, ``None`` if out of reach (``failure`` says why).
        report: MuJoCo's report, ``None`` if not simulated.
        failure: why it was not simulated, else ``""``.
        area: the words area. coverage: the fraction of it wiped in MuJoCo.
    """

    out_dir: Path
    demonstration: Demonstration
    capture_rmse: dict[str, float]
    skill: Skill
    mode: int
    rows: tuple[dict[str, Any], ...]
    reproduction_deg: float
    turn_deg: float
    anchor_error_deg: float
    generalized: Demonstration
    norm_error: float
    ik: IKResult | None
    report: CheckReport | None
    failure: str
    area: WordsArea
    coverage: float

    @property
    def tilt_deg(self) -> float:
        """Largest angle of the eraser's axis from the board's normal in MuJoCo [deg] (NaN)."""
        return math.degrees(self.report.tool_tilt) if self.report is not None else math.nan

    @property
    def verdict(self) -> str:
        """MuJoCo's verdict in words (PASS, FAIL with the reasons, or why it was not run)."""
        return mujoco_verdict(self.report, self.failure)

    @property
    def criteria(self) -> list[dict[str, Any]]:
        """The success criteria: what was measured, what is required, whether it is met."""
        right = sum(1 for r in self.rows if r["pattern"] == r["expected"])
        ik = float(self.ik.orientation_error.max()) if self.ik is not None else math.nan
        tilt = self.tilt_deg
        return [
            {
                "criterion": "dimensions learned with the demonstrated pattern",
                "measured": f"{right}/{len(self.rows)}",
                "required": f"{len(self.rows)}/{len(self.rows)}",
                "met": right == len(self.rows),
            },
            {
                "criterion": "orientation reproduced (RMS angle)",
                "measured": f"{self.reproduction_deg:.3f} deg",
                "required": f"<= {MAX_REPRODUCTION_DEG:g} deg",
                "met": self.reproduction_deg <= MAX_REPRODUCTION_DEG,
            },
            {
                "criterion": "unit quaternions along the generalised wipe (largest | |q| - 1 |)",
                "measured": f"{self.norm_error:.1e}",
                "required": f"<= {MAX_NORM_ERROR:g}",
                "met": self.norm_error <= MAX_NORM_ERROR,
            },
            {
                "criterion": "full-pose IK on the UR5, orientation residual (max)",
                "measured": f"{ik:.2e} rad" if np.isfinite(ik) else "out of reach",
                "required": f"<= {MAX_IK_ORIENTATION_RAD:g} rad",
                "met": bool(ik <= MAX_IK_ORIENTATION_RAD),
            },
            {
                "criterion": "eraser within 5 degrees of the board's normal in MuJoCo (max tilt)",
                "measured": f"{tilt:.2f} deg" if np.isfinite(tilt) else "not simulated",
                "required": f"<= {MAX_TILT_DEG:g} deg",
                "met": bool(tilt <= MAX_TILT_DEG),
            },
            {
                "criterion": "words area wiped in MuJoCo, run passes",
                "measured": f"{100 * self.coverage:.1f}% ({self.verdict[:40]})",
                "required": f">= {100 * MIN_COVERAGE:.0f}%, PASS",
                "met": self.verdict == "PASS" and self.coverage >= MIN_COVERAGE,
            },
        ]

    @property
    def passed(self) -> bool:
        """Every success criterion met."""
        return all(c["met"] for c in self.criteria)


def run_capture_orientation(
    out_dir: str | os.PathLike[str],
    settings: ExperimentSettings | None = None,
    *,
    area: WordsArea | None = None,
    turn_deg: float = DEFAULT_TURN_DEG,
    progress: MessageProgress | None = None,
) -> OrientedCaptureResult:
    """Capture the bundled video with orientation, learn, generalise, wipe on the UR5, report.

    Args:
        out_dir: the report folder (replaced if it exists; written only if the run succeeds).
        settings: budget, seed, rendering; default :class:`ExperimentSettings` () (the full run).
        area: the new words area; default the whiteboard experiment's area of the captured mode.
        turn_deg: the generalised anchor orientation's turn about the board's normal [deg], in
            [-45, 45].
        progress: ``progress(done, total, message=...)``.

    Returns:
        The :class:`OrientedCaptureResult`; the report is ``out_dir/report.md``.

    Raises:
        ExperimentError: the captured motion shows neither wiping mode's patterns, or its
            orientation was not learned.
        InvalidParameterError: ``turn_deg`` is not a number in [-45, 45].
        CaptureError: the video cannot be captured (see :mod:`toolbox.capture`).
    """
    from ...capture import capture_video
    from ...exceptions import InvalidParameterError

    if not isinstance(turn_deg, int | float) or not abs(float(turn_deg)) <= 45.0:
        raise InvalidParameterError(
            f"turn_deg must be a number of degrees in [-45, 45], got {turn_deg!r}"
        )
    settings = ExperimentSettings() if settings is None else settings
    check_destination(out_dir)
    stages = Stages([("capture", 12.0), ("learn", 16.0), ("ik", 3.0), ("mujoco", 6.0)], progress)
    captured = capture_video(
        data_file("samples", "wipe_mode1.mp4"),
        data_file("samples", "wipe_camera.json"),
        orientation=True,
        progress=stages.callback("capture"),
        **SAMPLE_SETTINGS,  # type: ignore[arg-type]
    )
    demo = captured.demonstration.select(("x", "y", "qw", "qx", "qy", "qz"))
    rmse = capture_error(demo)
    stages.update("learn", 0, 1)
    skill = learn(
        demo, budget=settings.budget, seed=settings.seed, n_jobs=1,
        progress=stages.callback("learn"),
    )  # fmt: skip
    if skill.orientation is None:
        raise ExperimentError("the orientation was not learned from the qw..qz columns")
    mode = _mode_of(skill)
    target = area if area is not None else DEFAULT_AREAS[mode]
    rows = _rows(skill, mode)
    reproduction = reproduction_rms_deg(skill, demo)
    turn = Rotation.from_euler("z", float(turn_deg), degrees=True)
    _, used = generalize_request(skill, wipe_request(mode, target, demo))
    anchor = (turn * Rotation.from_quat(skill.orientation.goal, scalar_first=True)).as_quat(
        scalar_first=True
    )
    generalized = skill.generalize(**{**used.kwargs(), "goal": {**used.goal, "q": tuple(anchor)}})
    mean_rep = Rotation.from_quat(quaternions_of(skill.reproduce()), scalar_first=True).mean()
    mean_new = Rotation.from_quat(quaternions_of(generalized), scalar_first=True).mean()
    asked = (turn * mean_rep).as_quat(scalar_first=True)
    anchor_error = float(angle_deg(mean_new.as_quat(scalar_first=True), asked))
    robot = Robot.for_task("ur5", "whiteboard")
    scene = Scene(robot, "whiteboard")
    plan = _resampled(generalized)
    duration = float(plan.t[-1] - plan.t[0])
    ik, report, failure, coverage, mask, tool_xy = _wipe(
        plan, target, robot, scene, settings.frames(video_frame_count(duration)), stages
    )
    result = OrientedCaptureResult(
        Path(out_dir), demo, rmse, skill, mode, tuple(rows), reproduction, float(turn_deg),
        anchor_error, generalized, norm_error(generalized), ik, report, failure, target, coverage,
    )  # fmt: skip
    with staged_folder(out_dir) as folder:
        _write(folder, result, captured, plan, mask, tool_xy, scene, settings)
    stages.done()
    return result


def _rows(skill: Skill, mode: int) -> list[dict[str, Any]]:
    assert skill.orientation is not None
    # the hand turns the eraser back and forth while wiping: the orientation is rhythmic
    expected = {mode: {**MODES[mode], "q": "rhythmic"}}
    return pattern_rows({(mode, 1): skill}, expected)


def _resampled(path: Demonstration) -> Demonstration:
    """``path`` at :data:`RATE_HZ`, the quaternion renormalised after the interpolation."""
    out = path.resample(RATE_HZ)
    q = quaternions_of(out)
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    return Demonstration(out.t, np.column_stack([out.Y[:, :2], q]), names=out.names)


def _wipe(
    plan: Demonstration,
    area: WordsArea,
    robot: Robot,
    scene: Scene,
    n_frames: int,
    stages: Stages,
) -> tuple[IKResult | None, CheckReport | None, str, float, Any, Any]:
    """Full-pose IK of ``plan`` pressed into the board, MuJoCo, and the words area's coverage."""
    rest = matrix_from_rpy(robot.config.task_frame("whiteboard").tool_rpy)
    rotations = quaternion_matrices(quaternions_of(plan)) @ rest
    P = np.column_stack([plan.Y[:, :2], np.full(plan.t.size, -PRESS_M)])
    try:
        ik = solve_ik(
            robot, plan.t, P, rotations, task_frame="whiteboard",
            orientation_tolerance=MAX_IK_ORIENTATION_RAD, progress=stages.callback("ik"),
        )  # fmt: skip
    except UnreachableError as exc:
        return None, None, " ".join(str(exc).split()), 0.0, None, None
    report = check_trajectory(
        scene,
        ik.trajectory,
        target_positions=ik.target_positions,
        target_rotations=ik.target_rotations,
        n_frames=n_frames,
        progress=stages.callback("mujoco"),
    )
    frame = robot.task_frame("whiteboard")
    on_board = (report.tool_positions - frame.translation) @ frame.rotation
    axis = report.tool_rotations[:, :, 0] @ frame.rotation  # the eraser's long side, board frame
    angles = np.arctan2(axis[:, 1], axis[:, 0])
    footprint = robot.tool.size[:2] if robot.tool is not None else (0.12, 0.06)
    mask = coverage_mask(area.rectangle, on_board, angles, footprint, touching=report.touching)
    return ik, report, "", float(mask.mean()), mask, on_board[:, :2]


def _plot_orientation(result: OrientedCaptureResult) -> Any:
    """The eraser's turn about the board's normal and its tilt: demonstration, reproduction, new."""
    fig = new_figure(7.0, 4.2)
    top, low = fig.subplots(2, 1, sharex=True)
    for label, path, style in (
        ("demonstration (captured)", result.demonstration, {"color": "0.6", "lw": 0.8}),
        ("reproduction", result.skill.reproduce(), {"lw": 1.2}),
        (f"generalised (anchor turned {result.turn_deg:+g} deg)", result.generalized, {"lw": 1.2}),
    ):
        r = Rotation.from_quat(quaternions_of(path), scalar_first=True)
        zyx = np.degrees(r.as_euler("ZYX"))
        top.plot(path.t, zyx[:, 0], label=label, **style)
        tilt = np.degrees(np.arccos(np.clip(r.apply([0.0, 0.0, 1.0])[:, 2], -1.0, 1.0)))
        low.plot(path.t, tilt, **style)
    top.set_ylabel("turn about the normal [deg]")
    low.set_ylabel("tilt [deg]")
    low.set_xlabel("t [s]")
    top.legend(fontsize=8)
    top.set_title("the eraser's orientation (board frame, from its rest orientation)")
    return fig


def _write(
    folder: Path,
    result: OrientedCaptureResult,
    captured: Any,
    plan: Demonstration,
    mask: Any,
    tool_xy: Any,
    scene: Scene,
    settings: ExperimentSettings,
) -> None:
    report = Report(folder, "Experiment 1 from the bundled video, with the eraser's orientation")
    report.text(
        f"The bundled video `wipe_mode1.mp4` captured with its orientation: {captured.n_frames} "
        f"frames, tool tag missing in {len(captured.missing_frames)}. The captured path (x, y in "
        "the board frame) and the tag's orientation (qw, qx, qy, qz: the eraser's rotation from "
        f"its rest orientation, board frame) are learned with budget {settings.budget}, seed "
        f"{settings.seed}; the position patterns are mode {result.mode}'s, the orientation is one "
        "quaternion DMP."
    )
    result.demonstration.to_csv(folder / "demonstration.csv")
    report.link("demonstration.csv", "the captured demonstration (t, x, y, qw, qx, qy, qz)")
    result.skill.save(folder / "skill.json")
    report.link("skill.json", "the learned skill")
    result.generalized.to_csv(folder / "generalized.csv")
    report.link("generalized.csv", "the generalised wipe (what `dmp-toolbox to-joints` reads)")
    report.text("")
    if result.capture_rmse:
        report.text(
            "Capture error against the path the video was rendered from (RMS): "
            + ", ".join(f"{k} {1e3 * v:.2f} mm" for k, v in result.capture_rmse.items())
            + "."
        )
    report.heading("Pattern and optimal parameters")
    report.table(
        "parameters",
        [{k: v for k, v in r.items() if k not in ("mode", "cell")} for r in result.rows],
        caption="x, y and the orientation q (one quaternion DMP)",
    )
    o = result.skill.orientation
    assert o is not None
    report.text(
        f"Orientation: {o.analysis.rstrip('.')}. Reproduced within "
        f"**{result.reproduction_deg:.3f} deg RMS** "
        "of the demonstration as it was learned (smoothed and resampled), "
        f"{raw_reproduction_rms_deg(result.skill, result.demonstration):.2f} deg RMS from the raw "
        "capture (the tag's tilt is poorly observed by the camera: a degree or two of noise)."
    )
    report.heading("Generalised to a new words area with a turned eraser, run on the UR5")
    report.text(
        f"Words area {tuple(round(v, 3) for v in result.area.rectangle)} m; the eraser's anchor "
        f"orientation turned by {result.turn_deg:+g} deg about the board's normal. The generalised "
        f"wipe's mean orientation is {result.anchor_error_deg:.2f} deg from the asked one (the "
        f"reproduction's mean turned by {result.turn_deg:+g} deg); its quaternions are unit to "
        f"{result.norm_error:.1e}. Full-pose IK (position and orientation), then MuJoCo: "
        f"**{100 * result.coverage:.1f}% wiped**, the eraser at most **{result.tilt_deg:.2f} deg** "
        f"from the board's normal, verdict **{result.verdict}**."
    )
    report.figure(
        "orientation",
        _plot_orientation(result),
        "the eraser's turn about the board's normal and its tilt from it",
    )
    if result.report is not None:
        report.text("```\n" + result.report.summary() + "\n```")
        report.figure(
            "board",
            plot_board(
                result.area,
                [
                    ("planned path", plan.Y[:, :2], None),
                    ("eraser in MuJoCo (touching)", tool_xy, result.report.touching),
                ],
                title=f"words area {100 * result.coverage:.1f}% wiped ({result.verdict[:50]})",
                mask=mask,
                demo=result.demonstration,
            ),
            "the planned path, the eraser in MuJoCo and the wiped cells of the words area",
        )
        if result.report.frames:
            write_run_media(scene, result.report.frames, report, label="wipe", title="Wipe")
    if result.ik is not None:
        write_joint_csv(result.ik.trajectory, folder / "wipe_joints.csv", setup=scene.joint_setup())
        write_joint_json(
            result.ik.trajectory, folder / "wipe_joints.json", setup=scene.joint_setup()
        )
        report.link("wipe_joints.csv", "joint trajectory (CSV)")
        report.link("wipe_joints.json", "joint trajectory (ROS JointTrajectory as JSON)")
        report.text("")
    report.criteria(result.criteria)
    report.json(
        "results",
        {
            "experiment": "capture with orientation",
            "settings": dataclasses.asdict(settings),
            "frames": captured.n_frames,
            "missing_frames": len(captured.missing_frames),
            "capture_rmse_m": result.capture_rmse,
            "mode": result.mode,
            "parameters": list(result.rows),
            "reproduction_deg": result.reproduction_deg,
            "turn_deg": result.turn_deg,
            "anchor_error_deg": result.anchor_error_deg,
            "norm_error": result.norm_error,
            "ik_orientation_error_rad": (
                float(result.ik.orientation_error.max()) if result.ik is not None else None
            ),
            "tool_tilt_deg": result.tilt_deg,
            "coverage": result.coverage,
            "verdict": result.verdict,
            "criteria": result.criteria,
            "passed": result.passed,
        },
    )
    report.write()
