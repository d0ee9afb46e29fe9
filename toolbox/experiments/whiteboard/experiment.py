"""Experiment 1, clean the whiteboard (paper Sec. III-A, Table II, Fig. 5-6).

Learn the five demonstrations of each wiping mode, tabulate the pattern and (alpha_z, nfs) of every
dimension as the paper's Table II, learn one skill per mode from all its demonstrations together
(:mod:`toolbox.experiments.shared.several`: pattern by vote, joint fit, the spread kept), then
send the first demonstration's skill of each mode to a new area of words (another place and size
on the board), map it onto the UR5 and wipe in MuJoCo with the eraser. Measured: how many of
the 20 dimensions got the right pattern, the fraction of each words area the eraser wiped, with
MuJoCo's verdict (the paper's success criteria), and per mode the RMS distance of the skill from
all its demonstrations to the mean recording against the mean RMS distance between the recordings
(a criterion of its own, :attr:`WhiteboardResult.several_passed`).
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ...demonstration import Demonstration
from ...exceptions import InvalidParameterError
from ...learning import learn
from ...progress import MessageProgress
from ...robot import Robot, Scene
from ...skill import Skill
from ..settings import ExperimentSettings
from ..shared.board_geometry import MODE_YAW, MODES, WordsArea
from ..shared.board_run import run_on_board
from ..shared.demonstrations import whiteboard_demonstration
from ..shared.parameter_tables import pattern_rows, table_ii_markdown
from ..shared.progress import Stages
from ..shared.report_folder import Report, check_destination, staged_folder
from ..shared.several import (
    SeveralOutcome,
    learn_several,
    plot_several,
    several_criterion,
    several_markdown,
    several_note,
    write_several_criteria,
)
from ..shared.skill_figures import CONVERGENCE_TITLE, plot_convergence
from ..shared.wipe_new_area import WipeOutcome, wipe_new_area
from ..shared.wipe_request import generalize_request, wipe_request
from .task import DEFAULT_AREAS, MIN_COVERAGE

__all__ = ["WhiteboardResult", "run_whiteboard"]


@dataclass(frozen=True, eq=False)
class WhiteboardResult:
    """What :func:`run_whiteboard` measured.

    Attributes:
        out_dir: the report folder.
        rows: one row per learned dimension (Table II in long form): mode, demonstration,
            dimension, expected and learned pattern, alpha_z, nfs, epsilon, verified.
        skills: ``(mode, demonstration number)`` -> the learned skill.
        outcomes: mode -> the new words area wiped by that mode's first skill.
        all_runs: every skill sent to its mode's words area (mode, demonstration, coverage,
            MuJoCo verdict), the first ones included.
        several: mode -> the one skill learned from all its demonstrations (modes with at
            least two demonstrations), with its table rows.
    """

    out_dir: Path
    rows: tuple[dict[str, Any], ...]
    skills: dict[tuple[int, int], Skill]
    outcomes: dict[int, WipeOutcome]
    all_runs: tuple[dict[str, Any], ...] = ()
    several: dict[int, SeveralOutcome] = field(default_factory=dict)

    @property
    def patterns_right(self) -> int:
        """Dimensions whose learned pattern is the demonstrated one."""
        return sum(1 for r in self.rows if r["pattern"] == r["expected"])

    @property
    def n_dimensions(self) -> int:
        """Dimensions learned."""
        return len(self.rows)

    @property
    def coverages(self) -> dict[int, float]:
        """Mode -> fraction of its words area wiped in MuJoCo."""
        return {m: o.coverage for m, o in self.outcomes.items()}

    @property
    def passed(self) -> bool:
        """The success criteria: every pattern right, MuJoCo passes, >= 95 % of each area wiped."""
        return self.patterns_right == self.n_dimensions and all(
            o.run.passed and o.coverage >= MIN_COVERAGE for o in self.outcomes.values()
        )

    @property
    def several_passed(self) -> bool:
        """Each mode's skill from all its demonstrations nearer their mean than they each other.

        RMS, every dimension; ``False`` when no mode had two demonstrations.
        """
        return bool(self.several) and all(o.closer for o in self.several.values())


def run_whiteboard(
    out_dir: str | os.PathLike[str],
    settings: ExperimentSettings | None = None,
    *,
    demonstrations: Mapping[tuple[int, int], Demonstration] | None = None,
    areas: Mapping[int, WordsArea] | None = None,
    progress: MessageProgress | None = None,
) -> WhiteboardResult:
    """Run experiment 1 and write its report folder (see the module docstring).

    Args:
        out_dir: the report folder (replaced if it exists; written only if the run succeeds).
        settings: budget, seed, how many demonstrations per mode, rendering; default
            :class:`ExperimentSettings` () (the full run: five demonstrations per mode).
        demonstrations: ``(mode, number)`` -> demonstration (``x``, ``y``), number from 1; default
            the project's synthetic set (the first ``settings.demonstrations`` of each mode).
        areas: mode -> new words area; default :data:`DEFAULT_AREAS`.
        progress: ``progress(done, total, message=...)``, thousandths of the whole run and
            the stage running (:class:`toolbox.progress.MessageProgress`).

    Returns:
        The :class:`WhiteboardResult`; the report is ``out_dir/report.md``.
    """
    settings = ExperimentSettings() if settings is None else settings
    budget, seed = settings.budget, settings.seed
    check_destination(out_dir)
    demos = _demonstrations(demonstrations, settings)
    areas = dict(DEFAULT_AREAS if areas is None else areas)
    modes = sorted({m for m, _ in demos})
    for m in modes:
        if m not in areas:
            raise InvalidParameterError(f"no words area for mode {m}; give areas={{{m}: ...}}")
    groups = {m: {d: demos[(mm, d)] for mm, d in demos if mm == m} for m in modes}
    joint = [m for m in modes if len(groups[m]) >= 2]
    stages = Stages(
        [
            ("learn", 10.0 * len(demos)),
            ("one skill per mode", 12.0 * len(joint)),
            *[(f"mode {m} on the robot", 8.0) for m in modes],
        ],
        progress,
    )
    skills: dict[tuple[int, int], Skill] = {}
    for i, key in enumerate(sorted(demos)):
        stages.update("learn", i, len(demos), f"mode {key[0]} demonstration {key[1]}")
        skills[key] = learn(demos[key], budget=budget, seed=seed, n_jobs=1)
    stages.update("learn", 1, 1)
    rows = tuple(pattern_rows(skills, MODES))
    several: dict[int, SeveralOutcome] = {}
    for i, m in enumerate(joint):
        stages.update("one skill per mode", i, len(joint), f"mode {m}, {len(groups[m])} recordings")
        several[m] = learn_several(m, groups[m], budget=budget, seed=seed, expected=MODES[m])
    stages.update("one skill per mode", 1, 1)
    with staged_folder(out_dir) as folder:
        report = Report(folder, "Experiment 1: clean the whiteboard (paper Sec. III-A)")
        report.text(
            f"{len(demos)} demonstrations learned (budget {budget} evaluations per dimension, "
            f"seed {seed}). Mode 1: x moves across (discrete), y wipes (rhythmic); mode 2: x "
            "wipes (rhythmic), y moves down (discrete)."
        )
        report.heading("Table II: pattern and optimal parameters")
        report.text(table_ii_markdown(rows))
        report.table("table_ii", list(rows), caption="every learned dimension", show=False)
        right = sum(1 for r in rows if r["pattern"] == r["expected"])
        report.text(f"**Patterns right: {right} of {len(rows)}.**")
        _write_table_files(report, rows)
        for key, skill in skills.items():
            skill.save(folder / f"skill_mode{key[0]}_demo{key[1]}.json")
        _write_several(report, several)
        report.heading("BO convergence")
        report.figure(
            "convergence",
            plot_convergence(
                {f"M{m}D{d}": s for (m, d), s in skills.items()}, title=CONVERGENCE_TITLE
            ),
            "best epsilon so far over the Bayesian search, every dimension",
        )
        robot = Robot.for_task("ur5", "whiteboard")
        scene = Scene(robot, "whiteboard")
        outcomes: dict[int, WipeOutcome] = {}
        for mode in modes:
            first = min(d for m, d in demos if m == mode)
            report.heading(f"Mode {mode}: demonstration {first} sent to a new words area")
            outcomes[mode] = wipe_new_area(
                skills[(mode, first)],
                demos[(mode, first)],
                mode,
                areas[mode],
                robot=robot,
                scene=scene,
                report=report,
                label=f"mode{mode}",
                title=f"Mode {mode}, demonstration {first}",
                render=settings.render,
                progress=stages.callback(f"mode {mode} on the robot"),
            )
            o = outcomes[mode]
            report.text(
                f"Words area {tuple(round(v, 3) for v in o.area.rectangle)} m: "
                f"**{100 * o.coverage:.1f}% wiped** in MuJoCo; verdict **{o.run.verdict()}**."
            )
        others = _other_skills(skills, demos, areas, outcomes, robot, scene)
        report.heading("Every skill sent to its mode's words area")
        report.table(
            "coverage_all",
            others,
            caption="each learned skill generalised to the new words area and run in MuJoCo",
        )
        result = WhiteboardResult(
            Path(out_dir), rows, skills, outcomes, tuple(others), several=several
        )
        report.criteria(
            [
                {
                    "criterion": "dimensions learned with the demonstrated pattern",
                    "measured": f"{result.patterns_right}/{len(rows)}",
                    "required": f"{len(rows)}/{len(rows)}",
                    "met": result.patterns_right == len(rows),
                },
                *[
                    {
                        "criterion": f"mode {m}: words area wiped in MuJoCo, run passes",
                        "measured": f"{100 * c:.1f}% ({outcomes[m].run.verdict()[:40]})",
                        "required": f">= {100 * MIN_COVERAGE:.0f}%, PASS",
                        "met": c >= MIN_COVERAGE and outcomes[m].run.passed,
                    }
                    for m, c in result.coverages.items()
                ],
            ]
        )
        report.json(
            "results",
            {
                "experiment": "whiteboard",
                "budget": budget,
                "seed": seed,
                "settings": dataclasses.asdict(settings),
                "patterns_right": result.patterns_right,
                "dimensions": len(rows),
                "table_ii": list(rows),
                "outcomes": {str(m): o.summary() for m, o in outcomes.items()},
                "all_runs": others,
                "several": {
                    str(m): {
                        "demonstrations": list(o.numbers),
                        "rows": list(o.rows),
                        "closer": o.closer,
                        "outvoted": list(o.warnings),
                        "refused": o.refused,
                    }
                    for m, o in several.items()
                },
                "passed": result.passed,
                "several_passed": result.several_passed,
            },
        )
        report.write()
    stages.done()
    return result


def _demonstrations(
    given: Mapping[tuple[int, int], Demonstration] | None, settings: ExperimentSettings
) -> dict[tuple[int, int], Demonstration]:
    if given is not None:
        demos = dict(given)
        for key in demos:
            if not (isinstance(key, tuple) and len(key) == 2 and key[0] in MODES):
                raise InvalidParameterError(
                    f"demonstrations are keyed by (mode, number) with mode 1 or 2, got {key!r}"
                )
        if not demos:
            raise InvalidParameterError("demonstrations is empty")
        return demos
    count = settings.first(5)
    return {(m, i + 1): whiteboard_demonstration(m, i) for m in MODES for i in range(count)}


def _other_skills(
    skills: Mapping[tuple[int, int], Skill],
    demos: Mapping[tuple[int, int], Demonstration],
    areas: Mapping[int, WordsArea],
    outcomes: Mapping[int, WipeOutcome],
    robot: Robot,
    scene: Scene,
) -> list[dict[str, Any]]:
    """Send every skill to its mode's words area (the first ones are already in ``outcomes``)."""
    rows = []
    for (mode, number), skill in sorted(skills.items()):
        first = outcomes.get(mode)
        if first is not None and number == min(d for m, d in skills if m == mode):
            run = first.run  # already run, with its plots
        else:
            path, _ = generalize_request(
                skill, wipe_request(mode, areas[mode], demos[(mode, number)])
            )
            run = run_on_board(
                path, areas[mode], robot=robot, scene=scene, yaw=MODE_YAW[mode], n_frames=0
            )
        rows.append(
            {
                "mode": mode,
                "demonstration": number,
                "coverage [%]": 100 * run.coverage,
                "MuJoCo": run.verdict()[:60],
            }
        )
    return rows


def _write_table_files(report: Report, rows: tuple[dict[str, Any], ...]) -> None:
    from ..._files import atomic_write

    with atomic_write(report.folder / "table_ii.md") as fh:
        fh.write(table_ii_markdown(rows) + "\n")
    report.link("table_ii.md", "Table II in the paper's layout (Markdown)")
    report.link("table_ii.csv", "every learned dimension (CSV)")
    report.link("results.json", "all numbers of this report (JSON)")
    report.text("")


def _write_several(report: Report, several: Mapping[int, SeveralOutcome]) -> None:
    """The section of the skills learned from all the demonstrations of a mode."""
    report.heading("One skill per mode from all its demonstrations")
    if not several:
        report.text(
            "Learning one skill from several demonstrations needs at least two per mode; this "
            "run has one."
        )
        return
    report.text(
        "Each mode's demonstrations learned together as one skill: the pattern of each "
        "dimension by majority vote over the recordings (votes: how many called it so), the "
        "recordings aligned (time normalisation if discrete, phase alignment if rhythmic), one "
        "DMP fitted to them jointly with (alpha_z, nfs) searched on epsilon summed over them, "
        "and one member DMP per recording kept as the spread. Success: per dimension, the "
        "reproduction's RMS distance to the mean recording is below the mean RMS distance "
        "between two recordings."
    )
    report.text(several_markdown(list(several.values()), "Mode"))
    note = several_note(list(several.values()))
    if note:
        report.text(note)
    report.table(
        "several",
        [r for o in several.values() for r in o.rows],
        caption="one skill per mode from its demonstrations",
        show=False,
    )
    report.link("several.csv", "the table above, every number (CSV)")
    report.text("")
    write_several_criteria(report, [several_criterion(o, f"mode {m}") for m, o in several.items()])
    for m, o in several.items():
        for w in o.warnings:
            report.text(f"Mode {m}: {w}")
        if o.skill is None:
            continue
        o.skill.save(report.folder / f"skill_mode{m}_several.json")
        report.figure(
            f"mode{m}_several",
            plot_several(o),
            f"mode {m}: the skill learned from demonstrations "
            f"{', '.join(str(n) for n in o.numbers)}: the mean aligned recording (grey), the "
            "reproduction, its band (mean plus or minus two standard deviations of the "
            "members) and a generalisation",
        )
