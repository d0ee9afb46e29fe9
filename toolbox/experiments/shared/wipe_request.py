"""The request that sends a wiping skill to a new area of words on the board.

The request is stated in the skill's own terms, as :meth:`toolbox.skill.Skill.generalize` takes
them: the dimension that moves gets a new start and goal (the two edges of the area, in the
demonstrated direction); the dimension that wipes gets a new anchor (the area's centre line) and an
amplitude factor that makes its widest demonstrated stroke reach the area's edges. The request
depends on the task only (the mode and the area, :mod:`.board_geometry`), never on the learned
model, so the same request is given to a skill learned with the wrong patterns
(:mod:`toolbox.experiments.wrong_patterns`), which reads it with its own patterns.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...demonstration import Demonstration
from ...exceptions import InvalidParameterError
from ...skill import Skill
from .board_geometry import WordsArea, check_mode

__all__ = ["WipeRequest", "generalize_request", "wipe_request"]


@dataclass(frozen=True)
class WipeRequest:
    """Keyword arguments of :meth:`Skill.generalize` for a words area, and what was left out.

    Attributes:
        start: new start per dimension name [m], as :meth:`Skill.generalize` takes it.
        goal: new goal (a rhythmic dimension: its anchor) per dimension name [m].
        amplitude: amplitude factor per rhythmic dimension name [-].
        duration: the new duration [s] or ``None``.
        dropped: what the skill could not take (an amplitude for a dimension it learned as
            discrete), as readable notes.
    """

    start: dict[str, float] = field(default_factory=dict)
    goal: dict[str, float] = field(default_factory=dict)
    amplitude: dict[str, float] = field(default_factory=dict)
    duration: float | None = None
    dropped: tuple[str, ...] = ()

    def kwargs(self) -> dict[str, Any]:
        """The arguments of :meth:`Skill.generalize`."""
        return {
            "start": dict(self.start),
            "goal": dict(self.goal),
            "amplitude": dict(self.amplitude),
            "duration": self.duration,
        }

    def describe(self, name: str) -> str:
        """What was asked of dimension ``name``, in words, e.g. ``start 0.22 m, goal 0.52 m``."""
        parts = []
        if name in self.amplitude:
            if name in self.goal:
                parts.append(f"anchor {self.goal[name]:.3g} m")
            parts.append(f"amplitude x{self.amplitude[name]:.3g}")
        else:
            if name in self.start:
                parts.append(f"start {self.start[name]:.3g} m")
            if name in self.goal:
                parts.append(f"goal {self.goal[name]:.3g} m")
        if self.duration is not None:
            parts.append(f"duration {self.duration:.3g} s")
        return ", ".join(parts) if parts else "as demonstrated"

    def to_dict(self) -> dict[str, Any]:
        """Plain values, for the report's JSON."""
        return {**self.kwargs(), "dropped": list(self.dropped)}


def wipe_request(
    mode: int, area: WordsArea, demo: Demonstration, *, duration: float | None = None
) -> WipeRequest:
    """The request that sends a wiping skill of ``mode`` to ``area`` (see the module docstring).

    Args:
        mode: 1 or 2 (which dimension moves and which wipes).
        area: the new words area.
        demo: the demonstration (dimensions ``x`` and ``y``) the skill was learned from: the
            moving dimension's direction and the wiping dimension's widest stroke are read from it.
        duration: a new duration [s], or ``None`` to keep the demonstrated one.

    Returns:
        The :class:`WipeRequest`.

    Raises:
        InvalidParameterError: a mode other than 1 or 2, or a demonstration without ``x``/``y``.
    """
    patterns = check_mode(mode)
    if not {"x", "y"} <= set(demo.names):
        raise InvalidParameterError(
            f"a wiping demonstration needs dimensions 'x' and 'y', got {list(demo.names)}"
        )
    start: dict[str, float] = {}
    goal: dict[str, float] = {}
    amplitude: dict[str, float] = {}
    for name, pattern in patterns.items():
        y = demo.column(name)
        lo, hi = area.span(name)
        if pattern == "discrete":
            forward = y[-1] >= y[0]
            start[name], goal[name] = (lo, hi) if forward else (hi, lo)
        else:
            anchor = 0.5 * (float(np.percentile(y, 99)) + float(np.percentile(y, 1)))
            half = float(np.max(np.abs(y - anchor)))
            goal[name] = 0.5 * (lo + hi)
            amplitude[name] = 0.5 * (hi - lo) / half
    return WipeRequest(start=start, goal=goal, amplitude=amplitude, duration=duration)


def generalize_request(skill: Skill, request: WipeRequest) -> tuple[Demonstration, WipeRequest]:
    """Generalise ``skill`` with ``request``, read with the skill's own patterns.

    An amplitude factor only means something to a rhythmic dimension; for a dimension the skill
    learned as discrete it is left out (and noted in the returned request's ``dropped``). Starts and
    goals are given to every dimension: a rhythmic one reads its goal as the new anchor.

    Returns:
        The generalised path (a :class:`Demonstration` with the skill's names) and the request
        actually used.
    """
    amplitude: dict[str, float] = {}
    dropped: list[str] = []
    for name, value in request.amplitude.items():
        if skill[name].pattern == "rhythmic":
            amplitude[name] = value
        else:
            dropped.append(f"amplitude {value:.3g} of {name!r}: learned as discrete, has none")
    used = WipeRequest(
        start=dict(request.start),
        goal=dict(request.goal),
        amplitude=amplitude,
        duration=request.duration,
        dropped=(*request.dropped, *dropped),
    )
    return skill.generalize(**used.kwargs()), used
