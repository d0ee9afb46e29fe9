"""The wrong-pattern study (paper Sec. IV-A, Fig. 10-12).

The first demonstration of each wiping mode is learned twice: with the patterns the analysis finds
(the right ones) and with the opposite pattern forced on each dimension (mode 1: x rhythmic, y
discrete; mode 2: x discrete, y rhythmic). Both skills get the same request to wipe the same new
words area (:func:`toolbox.experiments.shared.wipe_request.wipe_request`, read by each skill with
its own patterns) and both run on the UR5 in MuJoCo. Measured, per mode:

- the reproduction error of each skill against the demonstration (RMS over the samples, per
  dimension, also without the first 1.5 s of rest and ramp-in, which a periodic model cannot
  repeat): the paper's conclusion (1), a wrong pattern still repeats the demonstration;
- the RMS distance of the wrong-pattern generalisation from the right-pattern one (the desired
  path, "DT" in the paper's Fig. 12): conclusions (2) and (3);
- the fraction of the words area each wiped in MuJoCo (0 when the path is out of the robot's reach
  and cannot run), beside the fraction the planned path would sweep if it could be followed and
  the share of the path that wipes outside the area: conclusion (4), the task fails.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ...demonstration import Demonstration
from ...exceptions import InvalidParameterError
from ...learning import learn
from ...progress import MessageProgress
from ...robot import Robot, Scene
from ...skill import Skill
from ..settings import ExperimentSettings
from ..shared.board_figure import plot_board
from ..shared.board_geometry import MODES, WordsArea
from ..shared.demonstrations import whiteboard_demonstration
from ..shared.progress import Stages
from ..shared.report_folder import Report, check_destination, staged_folder
from ..shared.wipe_new_area import WipeOutcome, wipe_new_area
from ..shared.wipe_request import wipe_request
from ..whiteboard.task import DEFAULT_AREAS
from .path_errors import path_rms, reproduction_rmse

__all__ = ["WrongPatternCase", "WrongPatternResult", "opposite_patterns", "run_wrong_patterns"]

#: the wrong-pattern skill must wipe at least this much less of the area (absolute fraction)
WORSE_BY = 0.10
#: the demonstrations rest 0.5 s, then ramp in over half a period: left out of the steady error [s]
RAMP_IN_S = 1.5


def opposite_patterns(mode: int) -> dict[str, str]:
    """The opposite of the demonstrated pattern of each dimension of ``mode``."""
    if mode not in MODES:
        raise InvalidParameterError(f"mode must be 1 or 2, got {mode!r}")
    flip = {"discrete": "rhythmic", "rhythmic": "discrete"}
    return {name: flip[p] for name, p in MODES[mode].items()}


@dataclass(frozen=True, eq=False)
class WrongPatternCase:
    """One mode learned with the right and with the wrong patterns.

    Attributes:
        mode: 1 or 2.
        right, wrong: the two skills sent to the words area and run.
        reproduction_right, reproduction_wrong: reproduction RMS error per dimension [m].
        deviation: RMS distance of the wrong generalisation from the right one per dimension [m].
        steady_right, steady_wrong: reproduction RMS error after the first :data:`RAMP_IN_S`
            seconds (the rest and the ramp-in of the strokes) [m].
    """

    mode: int
    right: WipeOutcome
    wrong: WipeOutcome
    right_skill: Skill
    wrong_skill: Skill
    reproduction_right: dict[str, float]
    reproduction_wrong: dict[str, float]
    deviation: dict[str, float]
    steady_right: dict[str, float]
    steady_wrong: dict[str, float]

    @property
    def worse(self) -> bool:
        """The wrong patterns wipe at least :data:`WORSE_BY` less of the area."""
        return self.wrong.coverage <= self.right.coverage - WORSE_BY

    def row(self) -> dict[str, Any]:
        """One line of the summary table."""
        mm = 1e3
        return {
            "mode": self.mode,
            "wrong patterns": ", ".join(
                f"{d.name} {d.pattern}" for d in self.wrong_skill.dimensions
            ),
            "reproduction RMS right [mm]": mm * max(self.reproduction_right.values()),
            "reproduction RMS wrong [mm]": mm * max(self.reproduction_wrong.values()),
            f"same after {RAMP_IN_S:g} s, right [mm]": mm * max(self.steady_right.values()),
            f"same after {RAMP_IN_S:g} s, wrong [mm]": mm * max(self.steady_wrong.values()),
            "GT-DT RMS x [mm]": mm * self.deviation["x"],
            "GT-DT RMS y [mm]": mm * self.deviation["y"],
            "MuJoCo coverage right [%]": 100 * self.right.coverage,
            "MuJoCo coverage wrong [%]": 100 * self.wrong.coverage,
            "path coverage wrong [%]": 100 * self.wrong.run.path_coverage,
            "path off the area right [%]": 100 * self.right.run.off_area,
            "path off the area wrong [%]": 100 * self.wrong.run.off_area,
            "MuJoCo right": self.right.run.verdict()[:40],
            "MuJoCo wrong": self.wrong.run.verdict()[:40],
        }


@dataclass(frozen=True, eq=False)
class WrongPatternResult:
    """What :func:`run_wrong_patterns` measured: one :class:`WrongPatternCase` per mode."""

    out_dir: Path
    cases: dict[int, WrongPatternCase]

    @property
    def passed(self) -> bool:
        """The success criterion: in every mode the wrong patterns wipe >= 10 points less."""
        return bool(self.cases) and all(c.worse for c in self.cases.values())


def run_wrong_patterns(
    out_dir: str | os.PathLike[str],
    settings: ExperimentSettings | None = None,
    *,
    demonstrations: Mapping[int, Demonstration] | None = None,
    areas: Mapping[int, WordsArea] | None = None,
    progress: MessageProgress | None = None,
) -> WrongPatternResult:
    """Run the wrong-pattern study and write its report folder (see the module docstring).

    Args:
        out_dir: the report folder (replaced if it exists; written only if the run succeeds).
        settings: budget, seed, rendering; default :class:`ExperimentSettings` () (the full run).
        demonstrations: mode -> demonstration (``x``, ``y``); default the first of each mode.
        areas: mode -> new words area; default the whiteboard experiment's.
        progress: ``progress(done, total, message=...)``, thousandths of the whole run and
            the stage running (:class:`toolbox.progress.MessageProgress`).

    Returns:
        The :class:`WrongPatternResult`; the report is ``out_dir/report.md``.
    """
    settings = ExperimentSettings() if settings is None else settings
    budget, seed = settings.budget, settings.seed
    check_destination(out_dir)
    demos = (
        {m: whiteboard_demonstration(m, 0) for m in MODES}
        if demonstrations is None
        else dict(demonstrations)
    )
    if not demos or any(m not in MODES for m in demos):
        raise InvalidParameterError(f"demonstrations are keyed by mode 1 or 2, got {list(demos)}")
    areas = dict(DEFAULT_AREAS if areas is None else areas)
    modes = sorted(demos)
    stages = Stages(
        [(f"mode {m} {what}", w) for m in modes for what, w in (("learn", 20.0), ("robot", 8.0))],
        progress,
    )
    robot = Robot.for_task("ur5", "whiteboard")
    scene = Scene(robot, "whiteboard")
    cases: dict[int, WrongPatternCase] = {}
    with staged_folder(out_dir) as folder:
        report = Report(folder, "Wrong patterns (paper Sec. IV-A, Fig. 10-12)")
        report.text(
            "The first demonstration of each mode, learned with the patterns the analysis finds "
            "and with the opposite pattern forced on each dimension; both skills get the same "
            f"request to wipe the same new words area. Budget {budget}, seed {seed}."
        )
        for mode in modes:
            demo = demos[mode]
            stages.update(f"mode {mode} learn", 0, 2, "(right patterns)")
            right = learn(demo, budget=budget, seed=seed, n_jobs=1)
            stages.update(f"mode {mode} learn", 1, 2, "(wrong patterns)")
            wrong = learn(
                demo, budget=budget, seed=seed, n_jobs=1, patterns=opposite_patterns(mode)
            )
            request = wipe_request(mode, areas[mode], demo)
            report.heading(f"Mode {mode}: right patterns")
            kw: dict[str, Any] = {
                "robot": robot,
                "scene": scene,
                "report": report,
                "request": request,
                "stills": 3,
                "render": settings.render,
            }
            stages.update(f"mode {mode} robot", 0, 2)
            ok = wipe_new_area(
                right,
                demo,
                mode,
                areas[mode],
                label=f"mode{mode}_right",
                title=f"Mode {mode}, right patterns",
                **kw,
            )
            report.heading(f"Mode {mode}: wrong patterns")
            stages.update(f"mode {mode} robot", 1, 2)
            bad = wipe_new_area(
                wrong,
                demo,
                mode,
                areas[mode],
                label=f"mode{mode}_wrong",
                title=f"Mode {mode}, wrong patterns",
                desired=ok.generalized,
                **kw,
            )
            cases[mode] = WrongPatternCase(
                mode,
                ok,
                bad,
                right,
                wrong,
                reproduction_rmse(right, demo),
                reproduction_rmse(wrong, demo),
                path_rms(ok.generalized, bad.generalized),
                reproduction_rmse(right, demo, skip=RAMP_IN_S),
                reproduction_rmse(wrong, demo, skip=RAMP_IN_S),
            )
            if bad.request.dropped:
                report.text(
                    "Not applicable to the wrong-pattern skill: " + "; ".join(bad.request.dropped)
                )
            report.figure(
                f"mode{mode}_task",
                plot_board(
                    areas[mode],
                    [
                        (
                            "right patterns, eraser in MuJoCo (desired, DT)",
                            ok.run.tool_xy,
                            ok.run.touching,
                        ),
                        (
                            "wrong patterns, eraser (generalised, GT)",
                            bad.run.tool_xy,
                            bad.run.touching,
                        ),
                    ],
                    title=f"Mode {mode}: right {100 * ok.coverage:.1f}% vs wrong "
                    f"{100 * bad.coverage:.1f}% of the words area wiped in MuJoCo"
                    + ("" if bad.run.simulated else "\n(wrong patterns: out of reach, not run)"),
                    mask=bad.run.mask,
                ),
                f"Mode {mode} (Fig. 12): the task-space paths; shading: what the wrong-pattern "
                "skill wiped (blue) and missed (red)",
            )
        result = WrongPatternResult(Path(out_dir), cases)
        report.heading("Summary")
        report.table("summary", [c.row() for c in cases.values()], caption="right vs wrong")
        report.criteria(
            [
                {
                    "criterion": f"mode {m}: wrong patterns wipe less of the words area in MuJoCo",
                    "measured": f"{100 * c.wrong.coverage:.1f}% vs {100 * c.right.coverage:.1f}%",
                    "required": f"at least {100 * WORSE_BY:.0f} points less",
                    "met": c.worse,
                }
                for m, c in cases.items()
            ]
        )
        report.json(
            "results",
            {
                "experiment": "wrong_patterns",
                "budget": budget,
                "seed": seed,
                "settings": dataclasses.asdict(settings),
                "cases": {
                    str(m): {
                        **c.row(),
                        "reproduction_rmse_right_m": c.reproduction_right,
                        "reproduction_rmse_wrong_m": c.reproduction_wrong,
                        "deviation_rms_m": c.deviation,
                        "reproduction_rmse_steady_right_m": c.steady_right,
                        "reproduction_rmse_steady_wrong_m": c.steady_wrong,
                        "right": c.right.summary(),
                        "wrong": c.wrong.summary(),
                        "worse": c.worse,
                    }
                    for m, c in cases.items()
                },
                "passed": result.passed,
            },
        )
        report.write()
    stages.done()
    return result
