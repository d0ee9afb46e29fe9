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
    print(summary(skill, traj, out, goal=goal, start=start, amplitude=amplitude))
    return 0


def summary(
    skill: Any,
    traj: Any,
    out: Any,
    *,
    goal: dict[str, float],
    start: dict[str, float],
    amplitude: dict[str, float],
) -> str:
    """What ``generalize`` wrote: the file, then per dimension what was asked and what came out."""
    lines = [
        f"wrote {out}: {traj.t.size} samples over {traj.duration:.4g} s (t,{','.join(traj.names)})"
    ]
    width = max(len(n) for n in traj.names)
    for d in skill.dimensions:
        y = traj.column(d.name)
        if d.pattern == "discrete":
            asked = (
                f"start {start.get(d.name, d.start):.4g} -> goal {goal.get(d.name, d.goal):.4g}"
                f" (demonstrated {d.start:.4g} -> {d.goal:.4g})"
            )
            got = f"ends at {y[-1]:.4g}"
        else:
            asked = (
                f"anchor {goal.get(d.name, d.anchor):.4g}, amplitude x"
                f"{amplitude.get(d.name, 1.0):.3g} (demonstrated anchor {d.anchor:.4g})"
            )
            got = f"range [{y.min():.4g}, {y.max():.4g}]"
        lines.append(f"  {d.name:<{width}}  {d.pattern:<8}  asked: {asked};  {got}")
    return "\n".join(lines)
