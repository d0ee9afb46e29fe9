"""How much work an experiment does: the search budget, the seed, how many demonstrations, frames.

Every experiment takes one :class:`ExperimentSettings`. The defaults are the paper's full runs;
a quick run (as the tests, the tutorials and ``dmp-toolbox demo --quick`` use) is a smaller budget,
fewer demonstrations and no rendering, stated explicitly::

    ExperimentSettings(budget=8, demonstrations=1, render=False)
"""

from __future__ import annotations

from dataclasses import dataclass

from ..tuning.exceptions import InvalidBudgetError
from ..validation import check_budget, check_count, check_flag, check_seed

__all__ = ["ExperimentSettings"]


@dataclass(frozen=True)
class ExperimentSettings:
    """The settings of one experiment run, checked when made.

    Attributes:
        budget: evaluations of the Bayesian search per learned dimension (at least 5: the
            search's initial design alone takes 5).
        seed: the seed of every search (a non-negative integer); same seed, same result.
        demonstrations: learn only the first this many demonstrations of each set (per wiping
            mode for the whiteboard); ``None``: all of them (five per mode, eight for stacking).
        render: render MuJoCo frames and the video of the runs (needs an OpenGL context:
            ``MUJOCO_GL=egl`` without a display).
    """

    budget: int = 40
    seed: int = 0
    demonstrations: int | None = None
    render: bool = True

    def __post_init__(self) -> None:
        check_budget(self.budget, error=InvalidBudgetError)
        check_seed(self.seed)
        if self.demonstrations is not None:
            check_count(
                self.demonstrations, "demonstrations", minimum=1, why="or None: all of them"
            )
        check_flag(self.render, "render")

    def first(self, available: int) -> int:
        """How many of ``available`` demonstrations to learn."""
        return available if self.demonstrations is None else min(self.demonstrations, available)

    def frames(self, wanted: int) -> int:
        """MuJoCo states to keep for rendering: ``wanted``, or 0 when not rendering."""
        return wanted if self.render else 0
