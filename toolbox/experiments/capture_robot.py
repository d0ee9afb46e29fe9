"""Experiment 1 from the bundled video: captured, learned, generalised, executed (the main job).

The sample video (``data/samples/wipe_mode1.mp4``: an eraser with an AprilTag wiping a whiteboard
in mode 1) is tracked (:func:`toolbox.capture.capture_video`) into a demonstration of x, y in the
board's frame, compared with the path it was rendered from, learned (pattern and BO of alpha_z,
nfs per dimension), generalised to a new area of words, mapped onto the UR5 and wiped in MuJoCo.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._resources import data_dir, data_file
from ..demonstration import Demonstration
from ..learning import learn
from ..robot import Robot, Scene
from ..skill import Skill
from .exceptions import ExperimentError
from .plots import plot_convergence
from .progress import ProgressCallback, Stages
from .report import Report, check_destination, staged_folder
from .tables import pattern_rows
from .whiteboard import COVERAGE_BAR, DEFAULT_AREAS
from .wipe import WipeOutcome, wipe_new_area
from .wiping import MODES, WordsArea

__all__ = ["SAMPLES", "CaptureRunResult", "run_capture"]

#: the bundled sample: video, camera file and the path the video was rendered from
SAMPLES = data_dir("samples")
#: the sample's tags: tool tag 8 cm; reference tag id 1, 10 cm, task origin at (0.1, 0.08, 0) in it
SAMPLE_SETTINGS = {
    "tag_size": 0.08,
    "reference_tag_id": 1,
    "reference_tag_size": 0.1,
    "reference_origin": (0.1, 0.08, 0.0),
}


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
        return self.outcome.run.passed and self.outcome.coverage >= COVERAGE_BAR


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
    *,
    budget: int = 40,
    seed: int = 0,
    smoke: bool = False,
    area: WordsArea | None = None,
    progress: ProgressCallback | None = None,
) -> CaptureRunResult:
    """Capture the bundled video, learn, generalise to ``area``, run on the UR5, write the report.

    Args:
        out_dir: the report folder (replaced if it exists; written only if the run succeeds).
        budget: evaluations of the Bayesian search per dimension.
        seed: the seed of the search.
        smoke: a quick setting for tests: at most 8 evaluations, no rendered frames.
        area: the new words area; default the whiteboard experiment's area of the captured mode.
        progress: ``progress(message, fraction)``.

    Returns:
        The :class:`CaptureRunResult`; the report is ``out_dir/report.md``.

    Raises:
        ExperimentError: the captured motion shows neither wiping mode's patterns.
        CaptureError: the video cannot be captured (see :mod:`toolbox.capture`).
    """
    from ..capture import capture_video

    check_destination(out_dir)
    budget = min(budget, 8) if smoke else budget
    stages = Stages([("capture", 12.0), ("learn", 12.0), ("robot", 6.0)], progress)
    captured = capture_video(
        data_file("samples", "wipe_mode1.mp4"),
        data_file("samples", "wipe_camera.json"),
        progress=stages.callback("capture"),
        **SAMPLE_SETTINGS,  # type: ignore[arg-type]
    )
    demo = captured.demonstration.select(("x", "y"))
    rmse = _capture_error(demo)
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
            plot_convergence({"video": skill}, title="BO"),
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
            n_frames=0 if smoke else 4,
            progress=stages.callback("robot"),
        )
        report.text(
            f"Words area {tuple(round(v, 3) for v in target.rectangle)} m: "
            f"**{100 * outcome.coverage:.1f}% wiped** in MuJoCo "
            f"(bar {100 * COVERAGE_BAR:.0f}%); verdict **{outcome.run.verdict()}**."
        )
        if outcome.run.report is not None:
            report.text("```\n" + outcome.run.report.summary() + "\n```")
        result = CaptureRunResult(
            Path(out_dir), demo, rmse, skill, mode, outcome, len(captured.missing_frames)
        )
        report.heading("Bar (issue 6)")
        right = sum(1 for r in rows if r["pattern"] == r["expected"])
        report.table(
            "bar",
            [
                {
                    "measure": "patterns right",
                    "value": f"{right}/{len(rows)}",
                    "bar": f"{len(rows)}/{len(rows)}",
                    "met": right == len(rows),
                },
                {
                    "measure": "words area wiped in MuJoCo",
                    "value": f"{100 * outcome.coverage:.1f}% ({outcome.run.verdict()[:40]})",
                    "bar": f">= {100 * COVERAGE_BAR:.0f}%, PASS",
                    "met": result.passed,
                },
            ],
            caption="measured against the bar",
        )
        report.json(
            "results",
            {
                "experiment": "capture",
                "budget": budget,
                "seed": seed,
                "smoke": smoke,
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


def _capture_error(demo: Demonstration) -> dict[str, float]:
    truth_file = SAMPLES / "wipe_mode1_truth.csv"
    if not truth_file.is_file():
        return {}
    truth = Demonstration.from_csv(truth_file)
    return {
        name: float(
            np.sqrt(
                np.mean((demo.column(name) - np.interp(demo.t, truth.t, truth.column(name))) ** 2)
            )
        )
        for name in ("x", "y")
    }
