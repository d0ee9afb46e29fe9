"""``dmp-toolbox demo whiteboard|stack|wrong-pattern|capture|... -o DIR``: the experiments."""

from __future__ import annotations

import argparse
import os
import time
from typing import Any

from ._common import progress_bar

__all__ = [
    "EXPERIMENTS",
    "QUICK_DEMONSTRATIONS",
    "add_parser",
    "criteria_lines",
    "quick_settings",
    "run",
]

#: experiment name -> (function in toolbox.experiments, one-line description)
EXPERIMENTS: dict[str, tuple[str, str]] = {
    "whiteboard": (
        "run_whiteboard",
        "experiment 1: learn the 10 wiping demonstrations (Table II), wipe a new words area",
    ),
    "stack": (
        "run_stacking",
        "experiment 2: learn the 8 stacking demonstrations (Table III), stack four boxes",
    ),
    "wrong-pattern": (
        "run_wrong_patterns",
        "Sec. IV-A: the wiping skills learned with the opposite patterns, and what fails",
    ),
    "capture": (
        "run_capture",
        "experiment 1 from the bundled video: capture, learn, generalise, run on the UR5",
    ),
    "stack-rotated": (
        "run_stacking_rotated",
        "experiment 2 with orientation: the 8 carries turn the box, learned with its orientation; "
        "four boxes stacked each placed rotated (full-pose IK)",
    ),
    "capture-orientation": (
        "run_capture_orientation",
        "the bundled video with the eraser's orientation: learned, turned, wiped on the UR5 with "
        "the eraser kept flat on the board",
    ),
}


def add_parser(subparsers: Any) -> None:
    """Register the ``demo`` sub-command."""
    p: argparse.ArgumentParser = subparsers.add_parser(
        "demo",
        help="run one of the paper's experiments end to end and write its report folder",
        description=(
            "Run one of the paper's experiments end to end (learning, generalisation, inverse "
            "kinematics onto the UR5, MuJoCo) and write its report folder DIR: report.html "
            "(one page with the tables, plots and the video of the run, readable offline) and "
            "report.md, CSV, JSON and PNG files and the joint trajectories. "
            + " ".join(f"{name}: {text}." for name, (_, text) in EXPERIMENTS.items())
        ),
        epilog=(
            "Exit code 0 if the experiment met its success criteria (the report's 'Success "
            "criteria' table), 1 if it ran but fell short, 2 on bad input (nothing written)."
        ),
    )
    p.add_argument("experiment", choices=list(EXPERIMENTS), help="which experiment")
    p.add_argument("-o", "--output", metavar="DIR", required=True, help="report folder to write")
    p.add_argument(
        "--budget", type=int, default=40, help="BO evaluations per dimension (default 40)"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the searches (default 0)")
    p.add_argument(
        "--quick",
        action="store_true",
        help=(
            "a quick run: budget at most 8, fewer demonstrations, no rendering "
            "(also when DMP_TOOLBOX_SMOKE=1)"
        ),
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the experiment; exit 0 if it met its success criteria, 1 if it ran but fell short."""
    from .. import experiments
    from ..validation import check_budget, check_seed

    check_budget(args.budget, "--budget")  # the same bounds as learn(budget=, seed=)
    check_seed(args.seed, "--seed")
    quick = bool(args.quick) or os.environ.get("DMP_TOOLBOX_SMOKE") == "1"
    settings = (
        quick_settings(args.experiment, args.budget, args.seed)
        if quick
        else experiments.ExperimentSettings(budget=args.budget, seed=args.seed)
    )
    function = getattr(experiments, EXPERIMENTS[args.experiment][0])
    start = time.perf_counter()
    with progress_bar(args.quiet, desc=args.experiment, unit="%", percent=True) as progress:
        result = function(args.output, settings, progress=progress)
    elapsed = time.perf_counter() - start
    print(_summary(args.experiment, result))
    page = os.path.join(args.output, "report.html")
    print(f"report: {page} (also report.md; {elapsed:.0f} s)")
    print("success criteria met" if result.passed else "success criteria NOT met (see the report)")
    return 0 if result.passed else 1


#: demonstrations learned per set in a quick run (per wiping mode for the whiteboard)
QUICK_DEMONSTRATIONS = {"whiteboard": 2, "stack": 4, "stack-rotated": 2}


def quick_settings(experiment: str, budget: int, seed: int) -> Any:
    """The settings of ``demo EXPERIMENT --quick``: budget <= 8, fewer demonstrations, no frames.

    Returns:
        An :class:`toolbox.experiments.ExperimentSettings`.
    """
    from ..experiments import ExperimentSettings

    return ExperimentSettings(
        budget=min(budget, 8),
        seed=seed,
        demonstrations=QUICK_DEMONSTRATIONS.get(experiment),
        render=False,
    )


def criteria_lines(criteria: list[dict[str, Any]]) -> str:
    """One line per success criterion: ``criterion: measured (required ...) met|NOT met``."""
    return "\n".join(
        f"{c['criterion']}: {c['measured']} (required {c['required']}) "
        + ("met" if c["met"] else "NOT met")
        for c in criteria
    )


def _summary(name: str, result: Any) -> str:
    from ..experiments.shared.parameter_tables import table_ii_markdown, table_iii_markdown

    if name == "whiteboard":
        cov = ", ".join(f"mode {m} {100 * c:.1f}%" for m, c in result.coverages.items())
        return (
            "Table II: Pattern (alpha_z, nfs)\n"
            + table_ii_markdown(result.rows)
            + f"\npatterns right: {result.patterns_right}/{result.n_dimensions}; words area wiped "
            f"in MuJoCo: {cov}"
        )
    if name == "stack":
        verdict = (
            "not simulated"
            if result.report is None
            else ("PASS" if result.report.passed else "FAIL")
        )
        return (
            "Table III: Pattern (alpha_z, nfs)\n"
            + table_iii_markdown(result.rows)
            + f"\ndiscrete: {result.discrete}/{len(result.rows)}; stack built: {result.stacked}; "
            f"MuJoCo: {verdict}"
        )
    if name in ("stack-rotated", "capture-orientation"):
        return criteria_lines(result.criteria)
    if name == "wrong-pattern":
        return "; ".join(
            f"mode {m}: words area wiped with the right patterns {100 * c.right.coverage:.1f}%, "
            f"with the wrong ones {100 * c.wrong.coverage:.1f}%"
            for m, c in result.cases.items()
        )
    from .learn import dimension_line

    o, skill = result.outcome, result.skill
    width = max(len(d.name) for d in skill.dimensions)
    lines = [f"captured wiping mode {result.mode}; learned:"]
    lines += ["  " + dimension_line(d, skill.t.size, width) for d in skill.dimensions]
    lines.append(f"words area wiped in MuJoCo: {100 * o.coverage:.1f}%; MuJoCo: {o.run.verdict()}")
    return "\n".join(lines)
