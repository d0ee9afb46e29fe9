"""Experiment 2, stack boxes (paper Sec. III-B, Table III, Fig. 9).

Learn the eight demonstrations of moving one box onto another (x, y, z of the box, all discrete),
tabulate (alpha_z, nfs) per dimension as the paper's Table III, learn one stacking skill from all
eight carries together (:mod:`toolbox.experiments.shared.several`), then stack four boxes in a given
order from new positions: each box is carried by the skill whose demonstration is most like its
move (:mod:`toolbox.experiments.stacking.plan`), generalised to the new start and goal, mapped onto
the UR5 with its gripper and run in MuJoCo, where grasp and release are a weld switched on and off.
Success: every box ends within tolerance of its place in the stack and MuJoCo reports no collision,
no limit violated. The one skill from all carries has a criterion of its own, reported beside
(:attr:`StackingResult.several_passed`): closer to the mean recording than the recordings are to
each other (RMS, per dimension).
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...demonstration import Demonstration
from ...exceptions import InvalidParameterError
from ...learning import learn
from ...progress import MessageProgress
from ...robot import (
    CheckReport,
    Scene,
    write_joint_csv,
    write_joint_json,
)
from ...robot.video import video_frame_count
from ...skill import Skill
from ..settings import ExperimentSettings
from ..shared.demonstrations import stacking_demonstration
from ..shared.parameter_tables import pattern_rows, table_iii_markdown
from ..shared.progress import Stages
from ..shared.report_folder import Report, check_destination, staged_folder
from ..shared.run_media import write_run_media
from ..shared.several import (
    SeveralOutcome,
    learn_several,
    plot_several,
    several_criterion,
    several_markdown,
    several_note,
    write_several_criteria,
)
from ..shared.skill_figures import CONVERGENCE_TITLE, plot_convergence, plot_learning
from .execution import execute_stack
from .figure import plot_stack
from .plan import Clearance, StackPlan, check_stack_task, clearances, plan_stack
from .task import DEFAULT_ORDER, DEFAULT_POSITIONS, TOLERANCE_XY, TOLERANCE_Z

__all__ = ["StackingResult", "run_stacking"]


@dataclass(frozen=True, eq=False)
class StackingResult:
    """What :func:`run_stacking` measured.

    Attributes:
        out_dir: the report folder.
        rows: Table III in long form (one row per learned dimension).
        skills: demonstration number -> skill.
        plan: the planned stacking run.
        report: MuJoCo's report, ``None`` if IK failed (``failure`` says why).
        failure: why the plan was not simulated, else ``""``.
        errors: box -> distance of its final centre from its target, (horizontal, vertical) [m].
        clearances: box -> how close its planned carry comes to the other boxes
            (:func:`toolbox.experiments.stacking.plan.clearances`).
        several: the one stacking skill learned from all the demonstrations together (``None``
            with a single demonstration).
    """

    out_dir: Path
    rows: tuple[dict[str, Any], ...]
    skills: dict[int, Skill]
    plan: StackPlan
    report: CheckReport | None
    failure: str
    errors: dict[str, tuple[float, float]]
    clearances: dict[str, Clearance] = field(default_factory=dict)
    several: SeveralOutcome | None = None

    @property
    def discrete(self) -> int:
        """Dimensions learned as discrete (the success criterion: all of them)."""
        return sum(1 for r in self.rows if r["pattern"] == "discrete")

    @property
    def stacked(self) -> bool:
        """Every box within tolerance of its target."""
        return bool(self.errors) and all(
            h <= TOLERANCE_XY and v <= TOLERANCE_Z for h, v in self.errors.values()
        )

    @property
    def clear(self) -> bool:
        """No carried box would overlap another box on the way (its landing aside)."""
        return all(c.others > 0.0 for c in self.clearances.values())

    @property
    def passed(self) -> bool:
        """The success criteria: all dimensions discrete, the stack built, no collision."""
        return (
            self.discrete == len(self.rows)
            and self.stacked
            and self.clear
            and self.report is not None
            and self.report.passed
        )

    @property
    def several_passed(self) -> bool:
        """The skill from all carries nearer their mean than they are to each other.

        RMS, every dimension; ``False`` with a single demonstration.
        """
        return self.several is not None and self.several.closer


def run_stacking(
    out_dir: str | os.PathLike[str],
    settings: ExperimentSettings | None = None,
    *,
    demonstrations: Mapping[int, Demonstration] | None = None,
    positions: Mapping[str, Sequence[float]] | None = None,
    order: Sequence[str] = DEFAULT_ORDER,
    progress: MessageProgress | None = None,
) -> StackingResult:
    """Run experiment 2 and write its report folder (see the module docstring).

    Args:
        out_dir: the report folder (replaced if it exists; written only if the run succeeds).
        settings: budget, seed, how many demonstrations, rendering; default
            :class:`ExperimentSettings` () (the full run: eight demonstrations).
        demonstrations: number (from 1) -> demonstration (``x, y, z`` of the box centre, table
            frame); default the first ``settings.demonstrations`` of the project's synthetic set
            of eight.
        positions: box -> (x, y) of its new position; default :data:`DEFAULT_POSITIONS`.
        order: the stack from the bottom up; default :data:`DEFAULT_ORDER`.
        progress: ``progress(done, total, message=...)``, thousandths of the whole run and
            the stage running (:class:`toolbox.progress.MessageProgress`).

    Returns:
        The :class:`StackingResult`; the report is ``out_dir/report.md``.
    """
    settings = ExperimentSettings() if settings is None else settings
    budget, seed = settings.budget, settings.seed
    check_destination(out_dir)
    if demonstrations is None:
        count = settings.first(8)
        demos = {i + 1: stacking_demonstration(i) for i in range(count)}
    else:
        demos = dict(demonstrations)
        if not demos:
            raise InvalidParameterError("demonstrations is empty")
    where = dict(DEFAULT_POSITIONS if positions is None else positions)
    check_stack_task(where, order)
    unknown = sorted(set(where) - set(DEFAULT_POSITIONS))
    if unknown:
        raise InvalidParameterError(
            f"unknown boxes {unknown}; the table scene has {sorted(DEFAULT_POSITIONS)}"
        )
    joint = len(demos) >= 2
    stages = Stages(
        [
            ("learn", 10.0 * len(demos)),
            ("one skill from all", 15.0 if joint else 0.0),
            ("ik", 3.0),
            ("mujoco", 6.0),
        ],
        progress,
    )
    skills: dict[int, Skill] = {}
    for i, key in enumerate(sorted(demos)):
        stages.update("learn", i, len(demos), f"demonstration {key}")
        skills[key] = learn(demos[key], budget=budget, seed=seed, n_jobs=1)
    rows = tuple(pattern_rows({(0, k): s for k, s in skills.items()}, {0: _all_discrete()}))
    several = None
    if joint:
        stages.update("one skill from all", 0, 1, f"{len(demos)} recordings")
        several = learn_several(0, demos, budget=budget, seed=seed, expected=_all_discrete())
        stages.update("one skill from all", 1, 1)
    plan = plan_stack(skills, where, order)
    stages.update("ik", 0, 1)
    keep = video_frame_count(float(plan.t[-1] - plan.t[0])) if settings.render else 0
    run = execute_stack(plan, where, n_frames=keep, stages=stages)
    gaps = clearances(plan, where)
    result = StackingResult(
        Path(out_dir), rows, skills, plan, run.report, run.failure, run.errors, gaps, several
    )
    with staged_folder(out_dir) as folder:
        _write(folder, result, demos, run.scene, run.ik, settings)
    stages.done()
    return result


def _all_discrete() -> dict[str, str]:
    return {"x": "discrete", "y": "discrete", "z": "discrete"}


def _write(
    folder: Path,
    result: StackingResult,
    demos: Mapping[int, Demonstration],
    scene: Scene,
    ik: Any,
    settings: ExperimentSettings,
) -> None:
    budget, seed = settings.budget, settings.seed
    report = Report(folder, "Experiment 2: stack boxes (paper Sec. III-B)")
    rows = result.rows
    report.text(
        f"{len(demos)} demonstrations of putting one box onto another learned (budget {budget} "
        f"evaluations per dimension, seed {seed}); x, y, z of the box centre in the table frame."
    )
    report.heading("Table III: pattern and optimal parameters")
    report.text(table_iii_markdown(rows))
    report.table("table_iii", list(rows), show=False)
    from ..._files import atomic_write

    with atomic_write(folder / "table_iii.md") as fh:
        fh.write(table_iii_markdown(rows) + "\n")
    report.text(f"**Dimensions learned as discrete: {result.discrete} of {len(rows)}.**")
    for key, skill in result.skills.items():
        skill.save(folder / f"skill_demo{key}.json")
    report.figure(
        "convergence",
        plot_convergence({f"D{k}": s for k, s in result.skills.items()}, title=CONVERGENCE_TITLE),
        "best epsilon so far over the Bayesian search, every dimension",
    )
    _write_several(report, result.several)
    move0 = result.plan.moves[0]
    report.figure(
        "learning",
        plot_learning(
            result.skills[move0.skill],
            demos[move0.skill],
            move0.path,
            title=f"demonstration {move0.skill} and its generalisation to the first move "
            f"({move0.box})",
            asked={
                n: f"start {move0.start[i]:.3g} m, goal {move0.goal[i]:.3g} m"
                for i, n in enumerate(("x", "y", "z"))
            },
        ),
        "demonstration, reproduction and generalisation (the first move of the stack)",
    )
    report.heading("Stacking four boxes")
    moves = [
        {
            "box": m.box,
            "skill (demonstration)": m.skill,
            "start": np.round(m.start, 3).tolist(),
            "goal": np.round(m.goal, 3).tolist(),
            "peak z [m]": float(m.path.Y[:, 2].max()),
            "final": np.round(result.report.boxes[m.box], 4).tolist() if result.report else None,
            "error xy [mm]": 1e3 * result.errors[m.box][0] if result.errors else None,
            "error z [mm]": 1e3 * result.errors[m.box][1] if result.errors else None,
            "gap to other boxes [mm]": 1e3 * result.clearances[m.box].others,
            "landing gap [mm]": 1e3 * result.clearances[m.box].landing,
        }
        for m in result.plan.moves
    ]
    report.table("moves", moves, caption="the moves, bottom of the stack first")
    verdict = (
        f"not simulated: {result.failure}"
        if result.report is None
        else ("PASS" if result.report.passed else "FAIL: " + "; ".join(result.report.reasons))
    )
    report.text(
        f"MuJoCo verdict: **{verdict}**. Stack built: **{result.stacked}**. On the way no carried "
        f"box overlaps another one: **{result.clear}** (gap to the other boxes along the "
        "planned path; the landing gap is negative where the path presses into the box below, "
        "which the contact in MuJoCo stops). MuJoCo counts as collisions the robot's links "
        "touching anything and the gripper touching the table; gripper-box and box-box contacts "
        "are allowed, so a knocked box would show in the final positions."
    )
    if result.report is not None:
        report.text("```\n" + result.report.summary() + "\n```")
        boxes = result.report.boxes
        report.figure(
            "stack",
            plot_stack(
                [(m.box, m.path.Y) for m in result.plan.moves],
                boxes,
                result.plan.targets,
                title="the carried boxes' paths",
            ),
            "top view and height of the generalised box paths; final and target positions",
        )
        if result.report.frames:
            write_run_media(
                scene, result.report.frames, report, label="stack", title="Stacking", stills=5
            )
    if ik is not None:
        write_joint_csv(ik.trajectory, folder / "stack_joints.csv", setup=scene.joint_setup())
        write_joint_json(ik.trajectory, folder / "stack_joints.json", setup=scene.joint_setup())
        report.link("stack_joints.csv", "joint trajectory (CSV)")
        report.link("stack_joints.json", "joint trajectory (ROS JointTrajectory as JSON)")
        report.text("")
    report.criteria(
        [
            {
                "criterion": "dimensions learned as discrete",
                "measured": f"{result.discrete}/{len(rows)}",
                "required": f"{len(rows)}/{len(rows)}",
                "met": result.discrete == len(rows),
            },
            {
                "criterion": "four-box stack built in MuJoCo, no collision",
                "measured": verdict[:60],
                "required": "PASS, every box in place, clear on the way",
                "met": result.stacked and result.clear and verdict == "PASS",
            },
        ]
    )
    report.json(
        "results",
        {
            "experiment": "stacking",
            "budget": budget,
            "seed": seed,
            "settings": dataclasses.asdict(settings),
            "discrete": result.discrete,
            "dimensions": len(rows),
            "table_iii": list(rows),
            "moves": moves,
            "verdict": verdict,
            "stacked": result.stacked,
            "clear": result.clear,
            "tolerance_m": {"xy": TOLERANCE_XY, "z": TOLERANCE_Z},
            "several": None
            if result.several is None
            else {
                "demonstrations": list(result.several.numbers),
                "rows": list(result.several.rows),
                "closer": result.several.closer,
                "outvoted": list(result.several.warnings),
                "refused": result.several.refused,
            },
            "passed": result.passed,
            "several_passed": result.several_passed,
        },
    )
    report.write()


def _write_several(report: Report, several: SeveralOutcome | None) -> None:
    """The section of the one stacking skill learned from all the carries."""
    report.heading("One stacking skill from all the demonstrations")
    if several is None:
        report.text(
            "Learning one skill from several demonstrations needs at least two; this run has one."
        )
        return
    report.text(
        f"The {len(several.numbers)} carries learned together as one skill: the pattern of each "
        "dimension by majority vote (votes: how many recordings called it so), the recordings "
        "time-normalised to their mean duration, one DMP fitted to them jointly with "
        "(alpha_z, nfs) searched on epsilon summed over them, one member DMP per recording kept "
        "as the spread. Success: per dimension, the reproduction's RMS distance to the mean "
        "recording is below the mean RMS distance between two recordings. (The carries start "
        "and end at different places, so the spread between them is large; the stack below "
        "is built with the per-demonstration skills.)"
    )
    report.text(several_markdown([several], "Skill", {0: f"{len(several.numbers)} carries"}))
    note = several_note([several])
    if note:
        report.text(note)
    report.table("several", list(several.rows), show=False)
    report.link("several.csv", "the table above, every number (CSV)")
    report.text("")
    write_several_criteria(report, [several_criterion(several, "stacking")])
    for w in several.warnings:
        report.text(w)
    if several.skill is None:
        return
    several.skill.save(report.folder / "skill_several.json")
    report.figure(
        "several",
        plot_several(several),
        "the skill learned from all carries: the mean aligned recording (grey), the "
        "reproduction, its band (mean plus or minus two standard deviations of the members) "
        "and a generalisation",
    )
