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
            "columns) to TRAJ.csv. Without options it reproduces the demonstration. A skill with "
            "an orientation (qw, qx, qy, qz) takes its new goal as --goal q=W,X,Y,Z (a unit "
            "quaternion, scalar first) and writes the quaternion columns."
        ),
    )
    p.add_argument("skill", metavar="SKILL.json", help="a skill written by 'dmp-toolbox learn'")
    p.add_argument("-o", "--output", metavar="TRAJ.csv", required=True, help="trajectory to write")
    p.add_argument(
        "--goal",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="new goal of a dimension [m] (rhythmic: its anchor), or of the orientation as "
        "q=W,X,Y,Z (a unit quaternion); repeatable",
    )
    p.add_argument(
        "--start",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="new start of a dimension [m], or q=W,X,Y,Z; repeatable",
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


def parse_assignments(items: list[str], option: str, *, quaternion: bool = False) -> dict[str, Any]:
    """``["x=0.4", "y=1"]`` -> ``{"x": 0.4, "y": 1.0}``; with ``quaternion``, ``q=w,x,y,z`` too.

    Raises:
        InvalidParameterError: an item that is not ``NAME=NUMBER`` (or ``q=W,X,Y,Z``: four finite
            numbers), or that repeats a name.
    """
    out: dict[str, Any] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if quaternion and name == "q":
            if name in out:
                raise InvalidParameterError(f"{option} gives {name!r} twice")
            out[name] = _quaternion(item, value, option)
            continue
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


def _quaternion(item: str, value: str, option: str) -> tuple[float, ...]:
    try:
        parts = tuple(float(v) for v in value.split(","))
    except ValueError:
        parts = ()
    if len(parts) != 4 or not all(math.isfinite(v) for v in parts):
        raise InvalidParameterError(
            f"{option} {item!r}: the orientation is q=W,X,Y,Z, four finite numbers of a unit "
            f"quaternion (scalar first), e.g. {option} q=1,0,0,0"
        )
    return parts


def run(args: argparse.Namespace) -> int:
    """Load, generalise, then write the CSV atomically."""
    from ..skill import load_skill
    from ._common import check_input, check_output

    out = check_output(args.output, "the trajectory", inputs=(args.skill,))
    check_input(args.skill, "skill file")
    goal = parse_assignments(args.goal, "--goal", quaternion=True)
    start = parse_assignments(args.start, "--start", quaternion=True)
    amplitude = parse_assignments(args.amplitude, "--amplitude")
    skill = load_skill(args.skill)
    traj = skill.generalize(goal=goal, start=start, amplitude=amplitude, duration=args.duration)
    traj.to_csv(out)
    return 0
