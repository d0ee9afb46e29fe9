"""How much work an experiment does: the search budget, the seed, how many demonstrations, frames.

Every experiment takes one :class:`ExperimentSettings`. The defaults are the paper's full runs;
a quick run (as the tests, the tutorials and ``dmp-toolbox demo --quick`` use) is a smaller budget,
fewer demonstrations and no rendering, stated explicitly::

    ExperimentSettings(budget=8, demonstrations=1, render=False)
"""

from __future__ import annotations

from dataclasses import dataclass

from ..exceptions import InvalidParameterError
from ..tuning.exceptions import InvalidBudgetError
from ..validation import MIN_BUDGET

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
        if not _is_int(self.budget) or self.budget < MIN_BUDGET:
            raise InvalidBudgetError(
                f"budget must be an integer >= {MIN_BUDGET} (the search's initial design alone "
                f"takes {MIN_BUDGET} evaluations), got {self.budget!r}"
            )
        if not _is_int(self.seed) or self.seed < 0:
            raise InvalidParameterError(f"seed must be a non-negative integer, got {self.seed!r}")
        if self.demonstrations is not None and (
            not _is_int(self.demonstrations) or self.demonstrations < 1
        ):
            raise InvalidParameterError(
                "demonstrations must be a positive integer (how many of each set to learn) or "
                f"None (all), got {self.demonstrations!r}"
            )
        if not isinstance(self.render, bool):
            raise InvalidParameterError(f"render must be True or False, got {self.render!r}")

    def first(self, available: int) -> int:
        """How many of ``available`` demonstrations to learn."""
        return available if self.demonstrations is None else min(self.demonstrations, available)

    def frames(self, wanted: int) -> int:
        """MuJoCo states to keep for rendering: ``wanted``, or 0 when not rendering."""
        return wanted if self.render else 0


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)
