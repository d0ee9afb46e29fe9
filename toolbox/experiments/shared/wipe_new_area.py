"""One wiping skill sent to a new words area: generalise, IK, MuJoCo, coverage, report files.

Shared by the whiteboard, wrong-pattern and capture experiments.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ...demonstration import Demonstration
from ...robot import Robot, Scene, write_joint_csv, write_joint_json
from ...robot.video import video_frame_count
from ...skill import Skill
from .board_figure import plot_board
from .board_geometry import MODE_YAW, WordsArea
from .board_run import BoardRun, run_on_board
from .report_folder import Report
from .run_media import write_run_media
from .skill_figures import plot_learning
from .wipe_request import WipeRequest, generalize_request, wipe_request

__all__ = ["WipeOutcome", "wipe_new_area"]


@dataclass(frozen=True, eq=False)
class WipeOutcome:
    """A skill generalised to a words area and run on the robot.

    Attributes:
        label: a short name (file prefix), e.g. ``"mode1"``.
        mode: the demonstration mode (1 or 2).
        area: the words area.
        request: the generalisation request as the skill read it.
        generalized: the generalised path (x, y) [m].
        run: the IK and MuJoCo result with the coverage.
        files: report files written for it (names relative to the report folder).
    """

    label: str
    mode: int
    area: WordsArea
    request: WipeRequest
    generalized: Demonstration
    run: BoardRun
    files: tuple[str, ...]

    @property
    def coverage(self) -> float:
        """Fraction of the words area wiped, in [0, 1]."""
        return self.run.coverage

    def summary(self) -> dict[str, object]:
        """Plain numbers for the report's JSON."""
        rep = self.run.report
        return {
            "label": self.label,
            "mode": self.mode,
            "words_area": list(self.area.rectangle),
            "request": self.request.to_dict(),
            "coverage": self.coverage,
            "path_coverage": self.run.path_coverage,
            "off_area_fraction": self.run.off_area,
            "simulated": self.run.simulated,
            "mujoco_passed": self.run.passed,
            "verdict": self.run.verdict(),
            "ik_max_position_error_m": (
                float(self.run.ik.position_error.max()) if self.run.ik is not None else None
            ),
            "tracking_error_rad": rep.tracking_error if rep is not None else None,
            "path_error_m": rep.path_error if rep is not None else None,
            "touching_fraction": float(self.run.touching.mean()),
            "collisions": len(rep.collisions) if rep is not None else None,
            "files": list(self.files),
        }


def wipe_new_area(
    skill: Skill,
    demo: Demonstration,
    mode: int,
    area: WordsArea,
    *,
    robot: Robot,
    scene: Scene,
    report: Report,
    label: str,
    title: str,
    rate_hz: float = 250.0,
    stills: int = 4,
    render: bool = True,
    request: WipeRequest | None = None,
    desired: Demonstration | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> WipeOutcome:
    """Generalise ``skill`` to ``area``, run it on the UR5 in MuJoCo, write its files.

    Args:
        skill: the wiping skill (dimensions ``x``, ``y``).
        demo: the demonstration it was learned from (read for the request, drawn in the plots).
        mode: 1 or 2 (see :mod:`.board_geometry`).
        area: the new words area.
        robot: the UR5 with its eraser.
        scene: the whiteboard scene of ``robot``.
        report: where the files go; plots, frames and joint files are added to its page.
        label: file prefix.
        title: the plots' titles.
        rate_hz: rate of the path given to IK [Hz].
        stills: MuJoCo stills to show (evenly spaced over the run).
        render: render the stills and the video of the run (:mod:`.run_media`).
        request: the generalisation request; default :func:`wipe_request` of ``mode`` and ``area``.
        desired: a path to draw beside the generalisation (dotted), e.g. the right-pattern one.
        progress: ``progress(done, total)`` of the simulation.

    Returns:
        The :class:`WipeOutcome`.
    """
    asked = request if request is not None else wipe_request(mode, area, demo)
    generalized, used = generalize_request(skill, asked)
    duration = float(generalized.t[-1] - generalized.t[0])
    run = run_on_board(
        generalized,
        area,
        robot=robot,
        scene=scene,
        yaw=MODE_YAW[mode],
        rate_hz=rate_hz,
        n_frames=video_frame_count(duration) if render else 0,
        progress=progress,
    )
    files: list[str] = []
    folder = report.folder
    extra = None if desired is None else ("desired (right patterns)", desired)
    fig = plot_learning(
        skill,
        demo,
        generalized,
        title=f"{title}: learned, then generalised to the words area "
        f"{tuple(round(v, 2) for v in area.rectangle)} m",
        asked={name: used.describe(name) for name in skill.names},
        extra=extra,
    )
    files.append(
        report.figure(
            f"{label}_learning",
            fig,
            f"{title}: demonstration, reproduction and generalisation to the new words area",
        ).name
    )
    fig = plot_board(
        area,
        [
            ("planned path", run.path.Y[:, :2], None),
            (
                "eraser in MuJoCo (touching)" if run.simulated else "eraser on the board (not run)",
                run.tool_xy,
                run.touching,
            ),
            *([] if desired is None else [("desired (right patterns)", desired.Y[:, :2], None)]),
        ],
        title=f"{title}: words area {100 * run.coverage:.1f}% wiped ({run.verdict()[:60]})",
        mask=run.mask,
        demo=demo,
    )
    files.append(
        report.figure(
            f"{label}_board",
            fig,
            f"{title}: the task-space path on the "
            "board; blue: wiped, red: missed part of the words area",
        ).name
    )
    generalized.to_csv(folder / f"{label}_path.csv")
    files.append(f"{label}_path.csv")
    if run.ik is not None:
        write_joint_csv(
            run.ik.trajectory, folder / f"{label}_joints.csv", setup=scene.joint_setup()
        )
        write_joint_json(
            run.ik.trajectory, folder / f"{label}_joints.json", setup=scene.joint_setup()
        )
        files += [f"{label}_joints.csv", f"{label}_joints.json"]
        report.link(f"{label}_joints.csv", "joint trajectory (CSV: t and one column per joint)")
        report.link(f"{label}_joints.json", "joint trajectory (ROS JointTrajectory as JSON)")
        report.text("")
    if run.report is not None and run.report.frames:
        files += write_run_media(
            scene, run.report.frames, report, label=label, title=title, stills=stills
        )
    return WipeOutcome(label, mode, area, used, generalized, run, tuple(files))
