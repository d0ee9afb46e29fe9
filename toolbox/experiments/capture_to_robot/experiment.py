"""Experiment 1 from the bundled video: captured, learned, generalised, executed on the UR5.

The sample video (``data/samples/wipe_mode1.mp4``: an eraser with an AprilTag wiping a whiteboard
in mode 1) is tracked (:func:`toolbox.capture.capture_video`) into a demonstration of x, y in the
board's frame, compared with the path it was rendered from, learned (pattern and BO of alpha_z,
nfs per dimension), generalised to a new area of words, mapped onto the UR5 and wiped in MuJoCo.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path

from ..._resources import data_file
from ...demonstration import Demonstration
from ...learning import learn
from ...progress import MessageProgress
from ...robot import Robot, Scene
from ...skill import Skill
from ..exceptions import ExperimentError
from ..settings import ExperimentSettings
from ..shared.board_geometry import MODES, WordsArea
from ..shared.parameter_tables import pattern_rows
from ..shared.progress import Stages
from ..shared.report_folder import Report, check_destination, staged_folder
from ..shared.skill_figures import CONVERGENCE_TITLE, plot_convergence
from ..shared.wipe_new_area import WipeOutcome, wipe_new_area
from ..whiteboard.task import DEFAULT_AREAS, MIN_COVERAGE
from .sample import SAMPLE_SETTINGS, capture_error

__all__ = ["CaptureRunResult", "run_capture"]


@dataclass(frozen=True, eq=False)
class CaptureRunResult:
    """What :func:`run_capture` measured.

    Attributes:
        out_dir: the report folder.
        demonstration: the captured path (x, y) [m].
        capture_rmse: RMS error of the capture against the rendered path per dimension [m]
            (empty without a truth file).
        skill: the learned skill.
        mode: the wiping mode the learned patterns show (1 or 2).
        outcome: the new words area wiped on the robot.
        missing_frames: frames without the tool tag.
    """

    out_dir: Path
    demonstration: Demonstration
    capture_rmse: dict[str, float]
    skill: Skill
    mode: int
    outcome: WipeOutcome
    missing_frames: int

    @property
    def passed(self) -> bool:
        """MuJoCo passes and at least 95 % of the words area is wiped."""
        return self.outcome.run.passed and self.outcome.coverage >= MIN_COVERAGE


def _mode_of(skill: Skill) -> int:
    found = {d.name: d.pattern for d in skill.dimensions}
    for mode, patterns in MODES.items():
        if all(found.get(n) == p for n, p in patterns.items()):
            return mode
    raise ExperimentError(
        f"the captured motion is neither wiping mode (learned patterns {found}); "
        "mode 1 is x discrete, y rhythmic; mode 2 is x rhythmic, y discrete"
    )


def run_capture(
    out_dir: str | os.PathLike[str],
    settings: ExperimentSettings | None = None,
    *,
    area: WordsArea | None = None,
    progress: MessageProgress | None = None,
) -> CaptureRunResult:
    """Capture the bundled video, learn, generalise to ``area``, run on the UR5, write the report.

    Args:
        out_dir: the report folder (replaced if it exists; written only if the run succeeds).
        settings: budget, seed, rendering; default :class:`ExperimentSettings` () (the full run).
        area: the new words area; default the whiteboard experiment's area of the captured mode.
        progress: ``progress(done, total, message=...)``, thousandths of the whole run and
            the stage running (:class:`toolbox.progress.MessageProgress`).

    Returns:
        The :class:`CaptureRunResult`; the report is ``out_dir/report.md``.

    Raises:
        ExperimentError: the captured motion shows neither wiping mode's patterns.
        CaptureError: the video cannot be captured (see :mod:`toolbox.capture`).
    """
    from ...capture import capture_video

    settings = ExperimentSettings() if settings is None else settings
    budget, seed = settings.budget, settings.seed
    check_destination(out_dir)
    stages = Stages([("capture", 12.0), ("learn", 12.0), ("robot", 6.0)], progress)
    captured = capture_video(
        data_file("samples", "wipe_mode1.mp4"),
        data_file("samples", "wipe_camera.json"),
        progress=stages.callback("capture"),
        **SAMPLE_SETTINGS,  # type: ignore[arg-type]
    )
    demo = captured.demonstration.select(("x", "y"))
    rmse = capture_error(demo)
    stages.update("learn", 0, 1)
    skill = learn(demo, budget=budget, seed=seed, progress=stages.callback("learn"))
    mode = _mode_of(skill)
    target = area if area is not None else DEFAULT_AREAS[mode]
    with staged_folder(out_dir) as folder:
        report = Report(folder, "Experiment 1 from the bundled video: capture to robot")
        report.text(
            f"The bundled video `wipe_mode1.mp4`: {captured.n_frames} frames, tool tag missing "
            f"in {len(captured.missing_frames)}. The captured path (x, y in the board frame) is "
            f"learned with budget {budget}, seed {seed}; its patterns are mode {mode}'s."
        )
        demo.to_csv(folder / "demonstration.csv")
        report.link("demonstration.csv", "the captured demonstration (t, x, y)")
        skill.save(folder / "skill.json")
        report.link("skill.json", "the learned skill")
        report.text("")
        if rmse:
            report.text(
                "Capture error against the path the video was rendered from (RMS): "
                + ", ".join(f"{k} {1e3 * v:.2f} mm" for k, v in rmse.items())
                + "."
            )
        report.heading("Pattern and optimal parameters")
        rows = pattern_rows({(mode, 1): skill}, MODES)
        report.table(
            "parameters",
            [
                {
                    k: r[k]
                    for k in (
                        "dimension",
                        "expected",
                        "pattern",
                        "alpha_z",
                        "nfs",
                        "epsilon",
                        "verified",
                    )
                }
                for r in rows
            ],
        )
        report.figure(
            "convergence",
            plot_convergence({"video": skill}, title=CONVERGENCE_TITLE),
            "best epsilon so far over the Bayesian search, per dimension",
        )
        report.heading("Generalised to a new words area, run on the UR5 in MuJoCo")
        outcome = wipe_new_area(
            skill,
            demo,
            mode,
            target,
            robot=(robot := Robot.for_task("ur5", "whiteboard")),
            scene=Scene(robot, "whiteboard"),
            report=report,
            label="wipe",
            title="Captured wipe",
            render=settings.render,
            progress=stages.callback("robot"),
        )
        report.text(
            f"Words area {tuple(round(v, 3) for v in target.rectangle)} m: "
            f"**{100 * outcome.coverage:.1f}% wiped** in MuJoCo "
            f"(required: at least {100 * MIN_COVERAGE:.0f}%); verdict **{outcome.run.verdict()}**."
        )
        if outcome.run.report is not None:
            report.text("```\n" + outcome.run.report.summary() + "\n```")
        result = CaptureRunResult(
            Path(out_dir), demo, rmse, skill, mode, outcome, len(captured.missing_frames)
        )
        right = sum(1 for r in rows if r["pattern"] == r["expected"])
        report.criteria(
            [
                {
                    "criterion": "dimensions learned with the demonstrated pattern",
                    "measured": f"{right}/{len(rows)}",
                    "required": f"{len(rows)}/{len(rows)}",
                    "met": right == len(rows),
                },
                {
                    "criterion": "words area wiped in MuJoCo, run passes",
                    "measured": f"{100 * outcome.coverage:.1f}% ({outcome.run.verdict()[:40]})",
                    "required": f">= {100 * MIN_COVERAGE:.0f}%, PASS",
                    "met": result.passed,
                },
            ]
        )
        report.json(
            "results",
            {
                "experiment": "capture",
                "budget": budget,
                "seed": seed,
                "settings": dataclasses.asdict(settings),
                "frames": captured.n_frames,
                "missing_frames": len(captured.missing_frames),
                "capture_rmse_m": rmse,
                "mode": mode,
                "parameters": rows,
                "outcome": outcome.summary(),
                "passed": result.passed,
            },
        )
        report.write()
    stages.done()
    return result
