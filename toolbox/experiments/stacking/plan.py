"""Plan a stack of boxes with learned box-moving skills: which skill per move, the robot's TCP path.

Each move carries one box from where it lies to the top of the stack by generalising a learned
skill to the new start and goal (all three dimensions discrete). The skill is the one whose
demonstration is most like the move: the smallest distortion, the sum over x and y of
``|log(|new displacement| / |demonstrated displacement|)|`` (a DMP with goal scaling stretches its
demonstrated shape by that ratio) plus a penalty for each reversed direction. Between moves the
gripper goes up, across and down along minimum-jerk segments: those are transit moves, not
demonstrated.

The gripper's tool centre point is the face of the gripper, held on the top face of the box: the
TCP path is the box centre's path raised by half a box.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ...demonstration import Demonstration
from ...exceptions import InvalidParameterError
from ...robot import GraspEvent
from ...skill import Skill
from .task import BOX

__all__ = [
    "Clearance",
    "Move",
    "StackPlan",
    "check_stack_task",
    "choose_skill",
    "clearances",
    "plan_stack",
]

HOVER = 0.10  # the gripper's height above a box before it goes down to it [m]
DESCEND_S, ASCEND_S, TRANSIT_S = 1.0, 0.8, 1.5
FLIP_PENALTY = 1.0  # distortion added per dimension whose direction is the demonstration's reverse


@dataclass(frozen=True, eq=False)
class Move:
    """One box carried onto the stack.

    Attributes:
        box: the box's name. skill: the key of the skill used. start, goal: box centre (3,) [m].
        path: the generalised box-centre path (x, y, z) [m].
        t0: when the carry starts in the whole plan [s] (the grasp).
    """

    box: str
    skill: int
    start: NDArray[np.float64]
    goal: NDArray[np.float64]
    path: Demonstration
    t0: float


@dataclass(frozen=True, eq=False)
class StackPlan:
    """The whole stacking run as one Cartesian TCP path with its grasp schedule.

    Attributes:
        t: time stamps (T,) [s]. tcp: TCP positions (T, 3) in the table frame [m].
        grasps: weld and release events. moves: the carries. targets: box -> final centre (3,).
    """

    t: NDArray[np.float64]
    tcp: NDArray[np.float64]
    grasps: tuple[GraspEvent, ...]
    moves: tuple[Move, ...]
    targets: dict[str, NDArray[np.float64]]


def _distortion(demo_delta: NDArray[np.float64], new_delta: NDArray[np.float64]) -> float:
    a = np.maximum(np.abs(demo_delta[:2]), 1e-4)
    b = np.maximum(np.abs(new_delta[:2]), 1e-4)
    flips = np.count_nonzero(np.sign(demo_delta[:2]) != np.sign(new_delta[:2]))
    return float(np.sum(np.abs(np.log(b / a))) + FLIP_PENALTY * flips)


def choose_skill(
    skills: Mapping[int, Skill], start: NDArray[np.float64], goal: NDArray[np.float64]
) -> int:
    """The key of the skill whose demonstrated displacement is most like ``goal - start``."""
    new = np.asarray(goal, float) - np.asarray(start, float)
    scores = {}
    for key, skill in skills.items():
        demo = np.array([skill[n].goal - skill[n].start for n in ("x", "y", "z")])
        scores[key] = _distortion(demo, new)
    return min(scores, key=lambda k: (scores[k], k))


def _z(height: float) -> NDArray[np.float64]:
    return np.array([0.0, 0.0, height])


def _min_jerk(
    p0: NDArray[np.float64], p1: NDArray[np.float64], duration: float, rate: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    n = max(2, round(duration * rate) + 1)
    u = np.linspace(0.0, 1.0, n)
    s = u**3 * (10 - 15 * u + 6 * u**2)
    return np.linspace(0.0, duration, n), p0 + (p1 - p0) * s[:, None]


def check_stack_task(positions: Mapping[str, Sequence[float]], order: Sequence[str]) -> None:
    """Check a stacking task before any work.

    Raises:
        InvalidParameterError: fewer than two boxes, a repeated box, a box without a position, or
            a position that is not two finite numbers.
    """
    if isinstance(order, str) or len(order) < 2 or len(set(order)) != len(order):
        raise InvalidParameterError(f"order must name at least two different boxes, got {order!r}")
    missing = [b for b in order if b not in positions]
    if missing:
        raise InvalidParameterError(f"no position for {missing}; positions has {list(positions)}")
    for box, xy in positions.items():
        try:
            ok = len(xy) >= 2 and bool(np.all(np.isfinite(np.asarray(xy[:2], dtype=float))))
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise InvalidParameterError(f"position of {box!r} must be (x, y) in metres, got {xy!r}")


def plan_stack(
    skills: Mapping[int, Skill],
    positions: Mapping[str, Sequence[float]],
    order: Sequence[str],
    *,
    rate_hz: float = 250.0,
) -> StackPlan:
    """Plan stacking ``order`` (bottom first) from the boxes' ``positions`` (x, y on the table).

    Args:
        skills: learned box-moving skills (dimensions ``x, y, z``), by demonstration number.
        positions: box name -> (x, y) of its centre on the table [m].
        order: the boxes from the bottom of the stack to the top; the first stays where it is.
        rate_hz: sampling rate of the planned path [Hz].

    Returns:
        The :class:`StackPlan`.

    Raises:
        InvalidParameterError: fewer than two boxes, a box without a position, a repeated box.
    """
    check_stack_task(positions, order)
    if not skills:
        raise InvalidParameterError("no skills to stack with")
    base = np.array([*positions[order[0]][:2], BOX / 2])
    targets = {order[0]: base}
    up = _z(BOX / 2)  # box centre -> TCP on its top face
    pieces_t: list[NDArray[np.float64]] = []
    pieces_p: list[NDArray[np.float64]] = []
    grasps: list[GraspEvent] = []
    moves: list[Move] = []
    clock = 0.0

    def add(t: NDArray[np.float64], p: NDArray[np.float64]) -> None:
        nonlocal clock
        skip = 1 if pieces_t else 0  # segments share their end points
        pieces_t.append(clock + t[skip:] - t[0])
        pieces_p.append(p[skip:])
        clock = float(pieces_t[-1][-1]) if pieces_t[-1].size else clock

    first = np.array([*positions[order[1]][:2], BOX / 2]) + up
    here = first + _z(HOVER)
    for level, box in enumerate(order[1:], start=1):
        start = np.array([*positions[box][:2], BOX / 2])
        goal = base + _z(BOX * level)
        above = start + up + _z(HOVER)
        if np.linalg.norm(here - above) > 1e-9:
            add(*_min_jerk(here, above, TRANSIT_S, rate_hz))
        add(*_min_jerk(above, start + up, DESCEND_S, rate_hz))
        grasps.append(GraspEvent(clock, box, True))
        key = choose_skill(skills, start, goal)
        path = (
            skills[key]
            .generalize(
                start=dict(zip(("x", "y", "z"), start.tolist(), strict=True)),
                goal=dict(zip(("x", "y", "z"), goal.tolist(), strict=True)),
            )
            .resample(rate_hz)
        )
        moves.append(Move(box, key, start, goal, path, clock))
        carry = path.Y.copy()
        carry[0] = start  # the DMP starts exactly at the start; guard against rounding
        add(path.t, carry + up)
        grasps.append(GraspEvent(clock, box, False))
        targets[box] = goal
        top = pieces_p[-1][-1]
        here = top + _z(HOVER)
        add(*_min_jerk(top, here, ASCEND_S, rate_hz))
    t = np.concatenate(pieces_t)
    return StackPlan(t, np.concatenate(pieces_p), tuple(grasps), tuple(moves), targets)


class Clearance(NamedTuple):
    """How close a carried box comes to the other boxes along its planned path.

    Attributes:
        others: smallest gap to every box except the one it lands on [m]; negative: they would
            overlap (a collision on the way).
        landing: smallest gap to the box it lands on [m]: 0 when it sets down exactly, negative
            when the planned path presses into it (the contact in MuJoCo stops it).
    """

    others: float
    landing: float


def clearances(plan: StackPlan, positions: Mapping[str, Sequence[float]]) -> dict[str, Clearance]:
    """The :class:`Clearance` of each carry of ``plan``.

    The boxes are axis-aligned cubes of edge :data:`BOX`; two are apart by
    ``max(|dx|, |dy|, |dz|) - BOX`` (negative: they overlap). The other boxes are where they are at
    the time of the move: the stack built so far and the boxes not yet moved.

    Args:
        plan: the stacking plan.
        positions: box -> (x, y) where it lies at the start [m].

    Returns:
        Box -> the :class:`Clearance` of its carry.
    """
    where = {b: np.array([*map(float, xy[:2]), BOX / 2]) for b, xy in positions.items()}
    out: dict[str, Clearance] = {}
    for move in plan.moves:
        below = move.goal - _z(BOX)
        gap = {
            b: float(np.min(np.max(np.abs(move.path.Y - p), axis=1) - BOX))
            for b, p in where.items()
            if b != move.box
        }
        land = [g for b, g in gap.items() if np.allclose(where[b], below, atol=1e-9)]
        rest = [g for b, g in gap.items() if not np.allclose(where[b], below, atol=1e-9)]
        out[move.box] = Clearance(min(rest, default=float("inf")), min(land, default=float("inf")))
        where[move.box] = move.goal
    return out
