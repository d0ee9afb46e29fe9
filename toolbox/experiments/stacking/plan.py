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

With ``yaws`` (each box placed turned about the vertical) the skills have an orientation
(qw..qz): each carry is generalised to the box's start orientation (upright, as it lies) and its
goal yaw, and the plan holds the gripper's rotation from rest at every sample, turning back along
the shortest way on the transit moves. The skill is then chosen on the turn too (the same
distortion of the demonstrated yaw turn).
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
from .yaw import turn_between, yaw_of, yaw_quaternion

__all__ = [
    "Clearance",
    "Move",
    "StackPlan",
    "check_stack_task",
    "check_yaws",
    "choose_skill",
    "clearances",
    "demonstrated_turn",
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
        path: the generalised box-centre path (x, y, z [m], then qw..qz with a yaw plan).
        t0: when the carry starts in the whole plan [s] (the grasp).
        yaw: the yaw the box is placed with [rad] (0 without a yaw plan).
    """

    box: str
    skill: int
    start: NDArray[np.float64]
    goal: NDArray[np.float64]
    path: Demonstration
    t0: float
    yaw: float = 0.0


@dataclass(frozen=True, eq=False)
class StackPlan:
    """The whole stacking run as one Cartesian TCP path with its grasp schedule.

    Attributes:
        t: time stamps (T,) [s]. tcp: TCP positions (T, 3) in the table frame [m].
        grasps: weld and release events. moves: the carries. targets: box -> final centre (3,).
        rotations: with a yaw plan, the gripper's rotation from rest in the table frame as unit
            quaternions (T, 4) (w, x, y, z); ``None``: the rest orientation throughout.
        yaws: with a yaw plan, box -> its planned yaw on the stack [rad] (the bottom box: 0).
    """

    t: NDArray[np.float64]
    tcp: NDArray[np.float64]
    grasps: tuple[GraspEvent, ...]
    moves: tuple[Move, ...]
    targets: dict[str, NDArray[np.float64]]
    rotations: NDArray[np.float64] | None = None
    yaws: dict[str, float] | None = None


def _distortion(demo_delta: NDArray[np.float64], new_delta: NDArray[np.float64]) -> float:
    a = np.maximum(np.abs(demo_delta[:2]), 1e-4)
    b = np.maximum(np.abs(new_delta[:2]), 1e-4)
    flips = np.count_nonzero(np.sign(demo_delta[:2]) != np.sign(new_delta[:2]))
    return float(np.sum(np.abs(np.log(b / a))) + FLIP_PENALTY * flips)


def _turn_distortion(demo_turn: float, new_turn: float) -> float:
    a, b = max(abs(demo_turn), 1e-3), max(abs(new_turn), 1e-3)
    flip = np.sign(demo_turn) != np.sign(new_turn) and min(abs(demo_turn), abs(new_turn)) > 1e-3
    return float(abs(np.log(b / a)) + FLIP_PENALTY * flip)


def demonstrated_turn(skill: Skill) -> float:
    """The yaw turn of a skill's demonstration, from its start to its goal orientation [rad]."""
    o = skill.orientation
    if o is None:
        raise InvalidParameterError("the skill has no orientation (learned without qw..qz)")
    turn = float(yaw_of(o.goal) - yaw_of(o.start))
    return float((turn + np.pi) % (2.0 * np.pi) - np.pi)


def choose_skill(
    skills: Mapping[int, Skill],
    start: NDArray[np.float64],
    goal: NDArray[np.float64],
    turn: float | None = None,
) -> int:
    """The key of the skill whose demonstrated move is most like ``goal - start`` (and ``turn``).

    Args:
        skills: the learned skills by demonstration number.
        start: the box centre's start (3,) [m].
        goal: the box centre's goal (3,) [m].
        turn: the yaw turn of the move [rad]; ``None``: positions only. With a turn, its
            distortion against the demonstrated turn is added (as for a third dimension).
    """
    new = np.asarray(goal, float) - np.asarray(start, float)
    scores = {}
    for key, skill in skills.items():
        demo = np.array([skill[n].goal - skill[n].start for n in ("x", "y", "z")])
        scores[key] = _distortion(demo, new)
        if turn is not None:
            scores[key] += _turn_distortion(demonstrated_turn(skill), turn)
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
    yaws: Mapping[str, float] | None = None,
) -> StackPlan:
    """Plan stacking ``order`` (bottom first) from the boxes' ``positions`` (x, y on the table).

    Args:
        skills: learned box-moving skills (dimensions ``x, y, z``; with ``yaws`` also an
            orientation), by demonstration number.
        positions: box name -> (x, y) of its centre on the table [m].
        order: the boxes from the bottom of the stack to the top; the first stays where it is.
        rate_hz: sampling rate of the planned path [Hz].
        yaws: box -> the yaw it is placed with on the stack [rad] (every box but the bottom
            one); ``None``: no turn, the gripper at rest orientation throughout.

    Returns:
        The :class:`StackPlan`.

    Raises:
        InvalidParameterError: fewer than two boxes, a box without a position, a repeated box; with
            ``yaws``: a moved box without a finite yaw, a yaw beyond +-90 degrees, a skill without
            an orientation.
    """
    check_stack_task(positions, order)
    if not skills:
        raise InvalidParameterError("no skills to stack with")
    if yaws is not None:
        check_yaws(yaws, order)
        plain = [k for k, s in skills.items() if s.orientation is None]
        if plain:
            raise InvalidParameterError(
                f"a yaw plan needs skills with an orientation (qw..qz); {plain} have none"
            )
    base = np.array([*positions[order[0]][:2], BOX / 2])
    targets = {order[0]: base}
    up = _z(BOX / 2)  # box centre -> TCP on its top face
    pieces_t: list[NDArray[np.float64]] = []
    pieces_p: list[NDArray[np.float64]] = []
    pieces_q: list[NDArray[np.float64]] = []
    grasps: list[GraspEvent] = []
    moves: list[Move] = []
    clock = 0.0
    rest = yaw_quaternion(0.0)  # the boxes lie upright; the gripper grasps them at rest
    held = rest  # the gripper's rotation from rest at the end of the plan so far

    def add(
        t: NDArray[np.float64], p: NDArray[np.float64], q: NDArray[np.float64] | None = None
    ) -> None:
        nonlocal clock, held
        skip = 1 if pieces_t else 0  # segments share their end points
        pieces_t.append(clock + t[skip:] - t[0])
        pieces_p.append(p[skip:])
        q = np.broadcast_to(held, (t.size, 4)) if q is None else q
        pieces_q.append(q[skip:])
        held = q[-1]
        clock = float(pieces_t[-1][-1]) if pieces_t[-1].size else clock

    def transit(p0: NDArray[np.float64], p1: NDArray[np.float64], duration: float) -> None:
        t, p = _min_jerk(p0, p1, duration, rate_hz)
        s = (p - p0) @ (p1 - p0) / max(float((p1 - p0) @ (p1 - p0)), 1e-18)
        add(t, p, turn_between(held, rest, s) if yaws is not None else None)

    first = np.array([*positions[order[1]][:2], BOX / 2]) + up
    here = first + _z(HOVER)
    for level, box in enumerate(order[1:], start=1):
        start = np.array([*positions[box][:2], BOX / 2])
        goal = base + _z(BOX * level)
        above = start + up + _z(HOVER)
        if np.linalg.norm(here - above) > 1e-9:
            transit(here, above, TRANSIT_S)
        add(*_min_jerk(above, start + up, DESCEND_S, rate_hz))
        grasps.append(GraspEvent(clock, box, True))
        yaw = 0.0 if yaws is None else float(yaws[box])
        key = choose_skill(skills, start, goal, None if yaws is None else yaw)
        begin: dict[str, object] = dict(zip(("x", "y", "z"), start.tolist(), strict=True))
        end: dict[str, object] = dict(zip(("x", "y", "z"), goal.tolist(), strict=True))
        if yaws is not None:
            begin["q"], end["q"] = tuple(rest), tuple(yaw_quaternion(yaw))
        path = _resampled(skills[key].generalize(start=begin, goal=end), rate_hz)
        moves.append(Move(box, key, start, goal, path, clock, yaw))
        carry = path.Y[:, :3].copy()
        carry[0] = start  # the DMP starts exactly at the start; guard against rounding
        add(path.t, carry + up, path.Y[:, 3:] if yaws is not None else None)
        grasps.append(GraspEvent(clock, box, False))
        targets[box] = goal
        top = pieces_p[-1][-1]
        here = top + _z(HOVER)
        add(*_min_jerk(top, here, ASCEND_S, rate_hz))
    t = np.concatenate(pieces_t)
    rotations = None if yaws is None else np.concatenate(pieces_q)
    placed = None if yaws is None else {order[0]: 0.0, **{m.box: m.yaw for m in moves}}
    return StackPlan(
        t, np.concatenate(pieces_p), tuple(grasps), tuple(moves), targets, rotations, placed
    )


def _resampled(path: Demonstration, rate_hz: float) -> Demonstration:
    """``path`` on a uniform grid of ``rate_hz``; quaternion columns renormalised after."""
    out = path.resample(rate_hz)
    if len(out.names) <= 3:
        return out
    q = out.Y[:, 3:] / np.linalg.norm(out.Y[:, 3:], axis=1, keepdims=True)
    return Demonstration(out.t, np.column_stack([out.Y[:, :3], q]), names=out.names)


def check_yaws(yaws: Mapping[str, float], order: Sequence[str]) -> None:
    """Check a yaw plan: every moved box of ``order`` has a finite yaw within +-90 degrees [rad].

    Raises:
        InvalidParameterError: a moved box without a yaw, or one that is not a number in
            [-pi/2, pi/2].
    """
    for box in order[1:]:
        value = yaws.get(box)
        try:
            ok = value is not None and bool(abs(float(value)) <= np.pi / 2)
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise InvalidParameterError(
                f"yaw of {box!r} must be a number of radians in [-pi/2, pi/2] (a quarter turn "
                f"either way), got {value!r}; yaws has {list(yaws)}"
            )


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

    The boxes are cubes of edge :data:`BOX`. Upright and unturned, two are apart by
    ``max(|dx|, |dy|, |dz|) - BOX`` (negative: they overlap). A box turned by a yaw ``psi`` is taken
    as its axis-aligned bounding box, half as wide as ``BOX (|cos psi| + |sin psi|)``: a gap of a
    turned box is a lower bound. The other boxes are where they are at the time of the move: the
    stack built so far and the boxes not yet moved.

    Args:
        plan: the stacking plan.
        positions: box -> (x, y) where it lies at the start [m].

    Returns:
        Box -> the :class:`Clearance` of its carry.
    """
    where = {b: np.array([*map(float, xy[:2]), BOX / 2]) for b, xy in positions.items()}
    turned = dict.fromkeys(where, 0.0)  # each box's yaw where it lies [rad]
    out: dict[str, Clearance] = {}
    for move in plan.moves:
        below = move.goal - _z(BOX)
        carried = move.path.Y[:, :3]
        yaw = yaw_of(move.path.Y[:, 3:]) if move.path.Y.shape[1] > 3 else np.zeros(len(carried))
        gap = {b: _gap(carried, yaw, p, turned[b]) for b, p in where.items() if b != move.box}
        land = [g for b, g in gap.items() if np.allclose(where[b], below, atol=1e-9)]
        rest = [g for b, g in gap.items() if not np.allclose(where[b], below, atol=1e-9)]
        out[move.box] = Clearance(min(rest, default=float("inf")), min(land, default=float("inf")))
        where[move.box], turned[move.box] = move.goal, move.yaw
    return out


def _gap(
    path: NDArray[np.float64],
    yaw: NDArray[np.float64],
    other: NDArray[np.float64],
    other_yaw: float,
) -> float:
    """Smallest gap [m] between a box along ``path`` (T, 3) turned by ``yaw`` (T,) and another."""

    def half(a: NDArray[np.float64] | float) -> NDArray[np.float64]:
        return 0.5 * BOX * (np.abs(np.cos(a)) + np.abs(np.sin(a)))

    d = np.abs(path - other)
    across = np.max(d[:, :2], axis=1) - half(yaw) - half(other_yaw)
    return float(np.min(np.maximum(across, d[:, 2] - BOX)))
