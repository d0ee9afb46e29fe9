"""Experiment 2 with orientation: each box carried with a yaw turn and placed rotated.

The eight carries of ``data/demonstrations/stacking_yaw_{1..8}.csv`` (the stacking carries with
the box's orientation, qw..qz: the box turns about the table's vertical by 25 to 60 degrees as it
is carried) are learned as position + orientation skills (x, y, z and one quaternion DMP), then
four boxes are stacked as a twisted tower: each carry is generalised to its new start and goal and
to its goal yaw (:data:`~toolbox.experiments.stacking.task.DEFAULT_YAWS_DEG`), mapped onto the UR5
with full-pose IK (position and orientation) and run in MuJoCo. The placed boxes' positions and
yaws are compared with the plan.

Success: every dimension and the orientation learned as discrete; each orientation reproduced
within 1 degree RMS; every carry ends at its goal orientation within 0.5 degree with unit
quaternions (within 1e-9); the full-pose IK within 0.01 rad; in MuJoCo no collision, every box
within 10 mm / 5 mm of its place and within 3 degrees of its planned yaw. The same plan is also
solved with full-pose IK on the Panda (its flange as the TCP; slowed uniformly to its joint
velocity limits by :func:`toolbox.robot.timing.fit_limits`), IK only: its orientation residual is
a criterion too.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..._resources import data_file
from ...demonstration import Demonstration
from ...exceptions import InvalidParameterError
from ...learning import learn
from ...progress import MessageProgress
from ...robot import CheckReport, Robot, write_joint_csv, write_joint_json
from ...robot.timing import TimedPath, TimingError, fit_limits
from ...robot.transforms import matrix_from_rpy, quaternion_matrices
from ...robot.video import video_frame_count
from ...skill import Skill
from ..settings import ExperimentSettings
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
from .execution import execute_stack
from .figure import plot_stack
from .plan import StackPlan, check_stack_task, check_yaws, clearances, plan_stack
from .task import (
    DEFAULT_ORDER,
    DEFAULT_POSITIONS,
    DEFAULT_YAWS_DEG,
    TOLERANCE_XY,
    TOLERANCE_YAW_DEG,
    TOLERANCE_Z,
)
from .yaw import yaw_of, yaw_quaternion

__all__ = [
    "MAX_GOAL_ANGLE_DEG",
    "MAX_IK_ORIENTATION_RAD",
    "MAX_NORM_ERROR",
    "MAX_REPRODUCTION_DEG",
    "RotatedStackingResult",
    "rotated_demonstration",
    "run_stacking_rotated",
]

#: success criteria: orientation reproduction RMS [deg], a carry's end from its goal orientation
#: [deg], unit norm, the full-pose IK's orientation residual [rad]
MAX_REPRODUCTION_DEG, MAX_GOAL_ANGLE_DEG, MAX_NORM_ERROR, MAX_IK_ORIENTATION_RAD = (
    1.0,
    0.5,
    1e-9,
    0.01,
)
N_DEMONSTRATIONS = 8


def rotated_demonstration(number: int) -> Demonstration:
    """Carry ``number`` (1-8) with the box's orientation: ``t, x, y, z, qw, qx, qy, qz``.

    Read from the bundled ``data/demonstrations/stacking_yaw_<number>.csv``.

    Raises:
        InvalidParameterError: ``number`` is not 1 to 8.
    """
    if not isinstance(number, int) or isinstance(number, bool) or not 1 <= number <= 8:
        raise InvalidParameterError(f"number must be an integer 1 to 8, got {number!r}")
    return Demonstration.from_csv(data_file("demonstrations", f"stacking_yaw_{number}.csv"))


@dataclass(frozen=True, eq=False)
class RotatedStackingResult:
    """What :func:`run_stacking_rotated` measured.

    Attributes:
        out_dir: the report folder.
        rows: the learned parameters, one row per dimension and one for the orientation (``q``).
        skills: demonstration number -> skill (x, y, z and an orientation).
        reproduction_deg: demonstration number -> orientation reproduction RMS [deg].
        plan: the planned stacking run (with its yaw plan).
        goal_errors_deg: box -> angle of its carry's last orientation from the goal [deg].
        norm_error: largest ``| |q| - 1 |`` over every planned carry.
        ik_orientation_error: largest full-pose IK orientation residual [rad] (NaN if IK failed).
        report: MuJoCo's report, ``None`` if IK failed (``failure`` says why).
        failure: why the plan was not simulated, else ``""``.
        errors: box -> (horizontal, vertical) distance of its final centre from its target [m].
        yaw_errors_deg: box -> its final yaw minus its planned yaw, modulo 90 degrees [deg].
        clear: no carried box comes near another on the way (lower bound of the gap > 0).
        panda: the plan's full-pose IK on the Panda at the timing its limits allow, ``None`` if
            none works (``panda_failure`` says why).
        panda_failure: why the Panda's IK failed, else ``""``.
    """

    out_dir: Path
    rows: tuple[dict[str, Any], ...]
    skills: dict[int, Skill]
    reproduction_deg: dict[int, float]
    plan: StackPlan
    goal_errors_deg: dict[str, float]
    norm_error: float
    ik_orientation_error: float
    report: CheckReport | None
    failure: str
    errors: dict[str, tuple[float, float]]
    yaw_errors_deg: dict[str, float]
    clear: bool
    panda: TimedPath | None = None
    panda_failure: str = ""

    @property
    def discrete(self) -> int:
        """Dimensions and orientations learned as discrete (the criterion: all of them)."""
        return sum(1 for r in self.rows if r["pattern"] == "discrete")

    @property
    def stacked(self) -> bool:
        """Every box within tolerance of its place and of its planned yaw."""
        return (
            bool(self.errors)
            and all(h <= TOLERANCE_XY and v <= TOLERANCE_Z for h, v in self.errors.values())
            and bool(self.yaw_errors_deg)
            and all(abs(e) <= TOLERANCE_YAW_DEG for e in self.yaw_errors_deg.values())
        )

    @property
    def criteria(self) -> list[dict[str, Any]]:
        """The success criteria: what was measured, what is required, whether it is met."""
        worst_rep = max(self.reproduction_deg.values())
        worst_goal = max(self.goal_errors_deg.values())
        worst_yaw = max((abs(e) for e in self.yaw_errors_deg.values()), default=math.nan)
        ik = self.ik_orientation_error
        panda = float(self.panda.ik.orientation_error.max()) if self.panda is not None else math.nan
        verdict = self.verdict
        return [
            {
                "criterion": "dimensions and orientations learned as discrete",
                "measured": f"{self.discrete}/{len(self.rows)}",
                "required": f"{len(self.rows)}/{len(self.rows)}",
                "met": self.discrete == len(self.rows),
            },
            {
                "criterion": "orientation reproduced (RMS angle, worst demonstration)",
                "measured": f"{worst_rep:.3f} deg",
                "required": f"<= {MAX_REPRODUCTION_DEG:g} deg",
                "met": worst_rep <= MAX_REPRODUCTION_DEG,
            },
            {
                "criterion": "each carry ends at its goal orientation (worst carry)",
                "measured": f"{worst_goal:.3f} deg",
                "required": f"<= {MAX_GOAL_ANGLE_DEG:g} deg",
                "met": worst_goal <= MAX_GOAL_ANGLE_DEG,
            },
            {
                "criterion": "unit quaternions along every carry (largest | |q| - 1 |)",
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
                "criterion": "full-pose IK on the Panda (IK only), orientation residual (max)",
                "measured": f"{panda:.2e} rad (time x{self.panda.stretch:.2f})"
                if self.panda is not None
                else f"no timing works: {self.panda_failure[:50]}",
                "required": f"<= {MAX_IK_ORIENTATION_RAD:g} rad",
                "met": bool(panda <= MAX_IK_ORIENTATION_RAD),
            },
            {
                "criterion": "rotated stack built in MuJoCo, no collision",
                "measured": verdict[:60],
                "required": "PASS, every box in place, clear on the way",
                "met": verdict == "PASS" and self.stacked and self.clear,
            },
            {
                "criterion": "placed boxes' yaw against the plan (worst box)",
                "measured": f"{worst_yaw:.2f} deg",
                "required": f"<= {TOLERANCE_YAW_DEG:g} deg",
                "met": bool(worst_yaw <= TOLERANCE_YAW_DEG),
            },
        ]

    @property
    def verdict(self) -> str:
        """MuJoCo's verdict in words (PASS, FAIL with the reasons, or why it was not run)."""
        return mujoco_verdict(self.report, self.failure)

    @property
    def passed(self) -> bool:
        """Every success criterion met."""
        return all(c["met"] for c in self.criteria)


def run_stacking_rotated(
    out_dir: str | os.PathLike[str],
    settings: ExperimentSettings | None = None,
    *,
    demonstrations: Mapping[int, Demonstration] | None = None,
    positions: Mapping[str, Sequence[float]] | None = None,
    order: Sequence[str] = DEFAULT_ORDER,
    yaws_deg: Mapping[str, float] | None = None,
    progress: MessageProgress | None = None,
) -> RotatedStackingResult:
    """Run the rotated stacking experiment and write its report folder (see the module docstring).

    Args:
        out_dir: the report folder (replaced if it exists; written only if the run succeeds).
        settings: budget, seed, how many demonstrations, rendering; default
            :class:`ExperimentSettings` () (the full run: eight demonstrations).
        demonstrations: number -> demonstration with columns ``x, y, z, qw, qx, qy, qz`` (table
            frame, the box's rotation from rest); default the first ``settings.demonstrations``
            of the bundled eight (:func:`rotated_demonstration`).
        positions: box -> (x, y) of its new position [m]; default :data:`DEFAULT_POSITIONS`.
        order: the stack from the bottom up; default :data:`DEFAULT_ORDER`.
        yaws_deg: box -> the yaw it is placed with [deg], every box but the bottom one, within
            +-90; default :data:`DEFAULT_YAWS_DEG`.
        progress: ``progress(done, total, message=...)``.

    Returns:
        The :class:`RotatedStackingResult`; the report is ``out_dir/report.md``.

    Raises:
        InvalidParameterError: a bad task (boxes, positions, yaws) or demonstrations without
            qw..qz, before any learning.
    """
    settings = ExperimentSettings() if settings is None else settings
    check_destination(out_dir)
    if demonstrations is None:
        count = settings.first(N_DEMONSTRATIONS)
        demos = {i: rotated_demonstration(i) for i in range(1, count + 1)}
    else:
        demos = dict(demonstrations)
        if not demos:
            raise InvalidParameterError("demonstrations is empty")
    lacking = [k for k, d in demos.items() if not {"qw", "qx", "qy", "qz"} <= set(d.names)]
    if lacking:
        raise InvalidParameterError(
            f"demonstrations {lacking} have no orientation: the rotated stack needs columns "
            "x, y, z, qw, qx, qy, qz"
        )
    where = dict(DEFAULT_POSITIONS if positions is None else positions)
    check_stack_task(where, order)
    unknown = sorted(set(where) - set(DEFAULT_POSITIONS))
    if unknown:
        raise InvalidParameterError(
            f"unknown boxes {unknown}; the table scene has {sorted(DEFAULT_POSITIONS)}"
        )
    asked = dict(DEFAULT_YAWS_DEG if yaws_deg is None else yaws_deg)
    yaws = {b: math.radians(float(v)) for b, v in asked.items() if _is_number(v)}
    check_yaws({**asked, **yaws}, order)
    stages = Stages(
        [("learn", 12.0 * len(demos)), ("ik", 4.0), ("mujoco", 6.0), ("panda", 4.0)], progress
    )
    skills: dict[int, Skill] = {}
    for i, key in enumerate(sorted(demos)):
        stages.update("learn", i, len(demos), f"demonstration {key}")
        skills[key] = learn(demos[key], budget=settings.budget, seed=settings.seed, n_jobs=1)
    rows = tuple(_rows(skills))
    reproduction = {k: reproduction_rms_deg(s, demos[k]) for k, s in skills.items()}
    plan = plan_stack(skills, where, order, yaws={b: yaws[b] for b in order[1:]})
    goal_errors = {
        m.box: float(angle_deg(quaternions_of(m.path)[-1], yaw_quaternion(m.yaw)))
        for m in plan.moves
    }
    worst_norm = max(norm_error(m.path) for m in plan.moves)
    stages.update("ik", 0, 1)
    keep = video_frame_count(float(plan.t[-1] - plan.t[0])) if settings.render else 0
    run = execute_stack(plan, where, n_frames=keep, stages=stages)
    ik_error = float(run.ik.orientation_error.max()) if run.ik is not None else math.nan
    stages.update("panda", 0, 1)
    panda, panda_failure = _on_the_panda(plan, stages)
    result = RotatedStackingResult(
        Path(out_dir),
        rows,
        skills,
        reproduction,
        plan,
        goal_errors,
        worst_norm,
        ik_error,
        run.report,
        run.failure,
        run.errors,
        {b: math.degrees(e) for b, e in run.yaw_errors.items()},
        all(c.others > 0.0 for c in clearances(plan, where).values()),
        panda,
        panda_failure,
    )
    with staged_folder(out_dir) as folder:
        _write(folder, result, demos, run, settings)
    stages.done()
    return result


def _on_the_panda(plan: StackPlan, stages: Stages) -> tuple[TimedPath | None, str]:
    """Full-pose IK of ``plan`` on the Panda, slowed uniformly until its limits allow it."""
    assert plan.rotations is not None
    robot = Robot.for_task("panda", "table")
    rest = matrix_from_rpy(robot.config.task_frame("table").tool_rpy)
    try:
        timed = fit_limits(
            robot, plan.t, plan.tcp, quaternion_matrices(plan.rotations) @ rest,
            task_frame="table", orientation_tolerance=MAX_IK_ORIENTATION_RAD,
            progress=stages.callback("panda"),
        )  # fmt: skip
    except TimingError as exc:
        return None, " ".join(str(exc).split())
    return timed, ""


def _is_number(value: Any) -> bool:
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError):
        return False


def _rows(skills: Mapping[int, Skill]) -> list[dict[str, Any]]:
    """Table III's rows per dimension, and one for the orientation (dimension ``q``)."""
    assert all(s.orientation is not None for s in skills.values())  # every one has qw..qz
    expected = {"x": "discrete", "y": "discrete", "z": "discrete", "q": "discrete"}
    return pattern_rows({(0, k): s for k, s in skills.items()}, {0: expected})


def _plot_yaw(result: RotatedStackingResult, demos: Mapping[int, Demonstration]) -> Any:
    """Each carry's planned yaw over time, with its goal, and the demonstration it came from."""
    fig = new_figure(7.0, 3.6)
    ax = fig.add_subplot()
    for move in result.plan.moves:
        yaw = np.degrees(np.unwrap(yaw_of(quaternions_of(move.path))))
        (line,) = ax.plot(move.path.t, yaw, label=f"{move.box} (skill {move.skill})")
        ax.axhline(math.degrees(move.yaw), color=line.get_color(), ls=":", lw=1)
        demo = demos[move.skill]
        shown = np.degrees(np.unwrap(yaw_of(quaternions_of(demo))))
        ax.plot(demo.t, shown, color=line.get_color(), ls="--", lw=0.8, alpha=0.6)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("yaw [deg]")
    ax.set_title("carries: generalised yaw (solid), goal (dotted), demonstration (dashed)")
    ax.legend(fontsize=8)
    return fig


def _write(
    folder: Path,
    result: RotatedStackingResult,
    demos: Mapping[int, Demonstration],
    run: Any,
    settings: ExperimentSettings,
) -> None:
    report = Report(folder, "Experiment 2 with orientation: a rotated stack of boxes")
    report.text(
        f"{len(demos)} demonstrations of putting one box onto another while turning it about the "
        f"vertical, learned with budget {settings.budget} evaluations per dimension (seed "
        f"{settings.seed}): x, y, z of the box centre in the table frame and the box's "
        "orientation (qw, qx, qy, qz) as one quaternion DMP. Four boxes are then stacked with "
        "each moved box placed rotated: "
        + ", ".join(
            f"{b} at {math.degrees(y):+.0f} deg" for b, y in (result.plan.yaws or {}).items()
        )
        + "."
    )
    report.heading("Pattern and optimal parameters")
    report.table(
        "parameters",
        [{k: v for k, v in r.items() if k not in ("mode", "cell")} for r in result.rows],
        caption="per demonstration: x, y, z and the orientation q (one quaternion DMP)",
    )
    for key, skill in result.skills.items():
        skill.save(folder / f"skill_demo{key}.json")
    report.table(
        "reproduction",
        [
            {
                "demonstration": k,
                "orientation RMS, as learned [deg]": v,
                "orientation RMS, raw recording [deg]": raw_reproduction_rms_deg(
                    result.skills[k], demos[k]
                ),
            }
            for k, v in result.reproduction_deg.items()
        ],
        caption="orientation reproduction: against the demonstration as learned (smoothed and "
        "resampled: the success criterion) and against the raw recording (its 0.3 degree "
        "tracking noise included)",
    )
    report.figure("yaw", _plot_yaw(result, demos), "the box's yaw along each carry")
    report.heading("The rotated stack on the UR5 in MuJoCo")
    boxes = result.report.boxes if result.report is not None else {}
    moves = [
        {
            "box": m.box,
            "skill (demonstration)": m.skill,
            "start": np.round(m.start, 3).tolist(),
            "goal": np.round(m.goal, 3).tolist(),
            "goal yaw [deg]": round(math.degrees(m.yaw), 2),
            "carry's end from goal orientation [deg]": result.goal_errors_deg[m.box],
            "final": np.round(boxes[m.box], 4).tolist() if m.box in boxes else None,
            "error xy [mm]": 1e3 * result.errors[m.box][0] if result.errors else None,
            "error z [mm]": 1e3 * result.errors[m.box][1] if result.errors else None,
            "yaw error [deg]": result.yaw_errors_deg.get(m.box),
        }
        for m in result.plan.moves
    ]
    report.table("moves", moves, caption="the moves, bottom of the stack first")
    report.text(
        f"Full-pose IK (position and orientation): orientation residual at most "
        f"{result.ik_orientation_error:.2e} rad. MuJoCo verdict: **{result.verdict}**. "
        f"Stack built with every box in place and turned as planned: **{result.stacked}**. "
        "A yaw error is taken modulo 90 degrees (a cube looks the same every quarter turn)."
    )
    if result.report is not None:
        report.text("```\n" + result.report.summary() + "\n```")
        report.figure(
            "stack",
            plot_stack(
                [(m.box, m.path.Y[:, :3]) for m in result.plan.moves],
                result.report.boxes,
                result.plan.targets,
                title="the carried boxes' paths",
            ),
            "top view and height of the generalised box paths; final and target positions",
        )
        if result.report.frames:
            write_run_media(
                run.scene, result.report.frames, report, label="stack", title="Rotated stack",
                stills=5,
            )  # fmt: skip
    if run.ik is not None:
        write_joint_csv(
            run.ik.trajectory, folder / "stack_joints.csv", setup=run.scene.joint_setup()
        )
        write_joint_json(
            run.ik.trajectory, folder / "stack_joints.json", setup=run.scene.joint_setup()
        )
        report.link("stack_joints.csv", "joint trajectory (CSV)")
        report.link("stack_joints.json", "joint trajectory (ROS JointTrajectory as JSON)")
        report.text("")
    if result.panda is not None:
        p = result.panda
        why = (
            f"set by {p.limiting_joint}'s {p.limiting_kind} limit"
            if p.limiting_joint is not None
            else "its own timing"
        )
        report.text(
            f"On the Panda (IK only, its flange as the TCP) the same plan takes {p.stretch:.2f}x "
            f"its time ({p.duration:.1f} s, {why}); its full-pose IK is within "
            f"{p.ik.orientation_error.max():.2e} rad and {1e3 * p.ik.position_error.max():.3f} mm."
        )
    else:
        report.text(f"On the Panda no timing of the plan works: {result.panda_failure}")
    report.criteria(result.criteria)
    report.json(
        "results",
        {
            "experiment": "stacking with orientation",
            "settings": dataclasses.asdict(settings),
            "parameters": list(result.rows),
            "reproduction_deg": result.reproduction_deg,
            "moves": moves,
            "norm_error": result.norm_error,
            "ik_orientation_error_rad": result.ik_orientation_error,
            "panda_ik_orientation_error_rad": (
                float(result.panda.ik.orientation_error.max()) if result.panda else None
            ),
            "panda_time_stretch": result.panda.stretch if result.panda else None,
            "verdict": result.verdict,
            "tolerance": {"xy_m": TOLERANCE_XY, "z_m": TOLERANCE_Z, "yaw_deg": TOLERANCE_YAW_DEG},
            "criteria": result.criteria,
            "passed": result.passed,
        },
    )
    report.write()
