"""``dmp-toolbox generalize SKILL.json -o TRAJ.csv``: roll a skill out in a new situation."""

from __future__ import annotations

import argparse
import math
from typing import Any

from ..exceptions import InvalidParameterError

__all__ = ["add_parser", "parse_assignments", "run"]


def add_parser(subparsers: Any) -> None:
    """Register the ``generalize`` sub-command."""
    p: argparse.ArgumentParser = subparsers.add_parser(
        "generalize",
        help="roll a skill out with new goals, starts, amplitudes or duration; write a CSV",
        description=(
            "Generalise SKILL.json to a new situation and write the trajectory (t,<name>,... "
            "columns) to TRAJ.csv. Without options it reproduces the demonstration."
        ),
    )
    p.add_argument("skill", metavar="SKILL.json", help="a skill written by 'dmp-toolbox learn'")
    p.add_argument("-o", "--output", metavar="TRAJ.csv", required=True, help="trajectory to write")
    p.add_argument(
        "--goal",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="new goal of a dimension [m] (rhythmic: its anchor); repeatable",
    )
    p.add_argument(
        "--start",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="new start of a dimension [m]; repeatable",
    )
    p.add_argument(
        "--amplitude",
        action="append",
        default=[],
        metavar="NAME=FACTOR",
        help="amplitude factor of a rhythmic dimension (1 = as shown); repeatable",
    )
    p.add_argument("--duration", type=float, default=None, metavar="S", help="new duration [s]")
    p.set_defaults(run=run)


def parse_assignments(items: list[str], option: str) -> dict[str, float]:
    """``["x=0.4", "y=1"]`` -> ``{"x": 0.4, "y": 1.0}``.

    Raises:
        InvalidParameterError: an item that is not ``NAME=NUMBER`` or repeats a name.
    """
    out: dict[str, float] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        try:
            number = float(value)
        except ValueError:
            number = math.nan
        if not sep or not name or not math.isfinite(number):
            raise InvalidParameterError(
                f"{option} {item!r}: expected NAME=NUMBER with a finite number, e.g. {option} x=0.4"
            )
        if name in out:
            raise InvalidParameterError(f"{option} gives {name!r} twice")
        out[name] = number
    return out


def run(args: argparse.Namespace) -> int:
    """Load, generalise, then write the CSV atomically."""
    from ..skill import load_skill
    from ._common import check_input, check_output

    out = check_output(args.output, "the trajectory", inputs=(args.skill,))
    check_input(args.skill, "skill file")
    goal = parse_assignments(args.goal, "--goal")
    start = parse_assignments(args.start, "--start")
    amplitude = parse_assignments(args.amplitude, "--amplitude")
    skill = load_skill(args.skill)
    traj = skill.generalize(goal=goal, start=start, amplitude=amplitude, duration=args.duration)
    traj.to_csv(out)
    return 0
