"""The :class:`Skill`: every learned dimension of a demonstration on one shared time base."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..demonstration import Demonstration
from ..dmp.state import MAX_DURATION
from ..exceptions import InvalidParameterError, NamesMismatchError, ToolboxError
from ..validation import check_number
from .dimension_skill import DimensionSkill

__all__ = ["Skill"]


def _guarded(name: str, rollout: Callable[[], Demonstration]) -> Demonstration:
    """``rollout()``, its overflow reported as a bad input of dimension ``name``."""
    try:
        with np.errstate(all="ignore"):
            return rollout()
    except (ArithmeticError, ValueError) as exc:
        if isinstance(exc, ToolboxError):
            raise
        raise InvalidParameterError(
            f"cannot roll out dimension {name!r}: the numbers overflow ({exc}); check the "
            "goal, start, amplitude and duration against the demonstrated ones"
        ) from exc


@dataclass(frozen=True, eq=False)
class Skill:
    """A learned skill: one DMP per dimension of the demonstration, and how it was learned.

    Attributes:
        dimensions: one :class:`DimensionSkill` per dimension, in the demonstration's column order.
        t: the time base the skill was learned on (the preprocessed demonstration's), shape (T,)
        [s]. preprocessing: what was done to the recording before learning (see
            :class:`toolbox.learning.preprocessing.Preprocessing`), as plain values.
        settings: the learning settings (budget, seed, k, objective, forced patterns), plain values.
        version: the toolbox version that learned the skill.
    """

    dimensions: tuple[DimensionSkill, ...]
    t: NDArray[np.float64]
    preprocessing: Mapping[str, Any] = field(default_factory=dict)
    settings: Mapping[str, Any] = field(default_factory=dict)
    version: str = ""

    def __post_init__(self) -> None:
        t = np.array(self.t, dtype=np.float64).reshape(-1)
        t.flags.writeable = False
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "dimensions", tuple(self.dimensions))
        if not self.dimensions:
            raise InvalidParameterError("a skill needs at least one dimension")
        for d in self.dimensions:
            if not isinstance(d, DimensionSkill):
                raise InvalidParameterError(
                    f"a skill's dimensions are DimensionSkill objects, got {type(d).__name__}"
                )
            t_dim = d.dmp.t_
            if t_dim is None or not np.array_equal(t_dim, t):
                n = 0 if t_dim is None else t_dim.size
                raise InvalidParameterError(
                    f"dimension {d.name!r} was fitted on another time base than the skill's "
                    f"({n} vs {t.size} samples); every dimension shares one"
                )
        names = [d.name for d in self.dimensions]
        if len(set(names)) != len(names):
            raise NamesMismatchError(f"dimension names must be unique, got {names}")
        if not self.version:
            # the package's version; looked up at run time (importing it here would be a cycle)
            package = sys.modules.get(__name__.split(".", 1)[0])
            object.__setattr__(self, "version", str(getattr(package, "__version__", "unknown")))

    # --- access -----------------------------------------------------------------------------------
    @property
    def names(self) -> tuple[str, ...]:
        """The dimension names, in order."""
        return tuple(d.name for d in self.dimensions)

    @property
    def duration(self) -> float:
        """Duration of the demonstration [s]."""
        return float(self.t[-1] - self.t[0])

    @property
    def verified(self) -> bool:
        """Whether every dimension passed the virtual generalisation."""
        return all(d.verified for d in self.dimensions)

    def __getitem__(self, name: str) -> DimensionSkill:
        """The dimension called ``name``.

        Raises:
            NamesMismatchError: no such dimension; the message lists the valid names.
        """
        for d in self.dimensions:
            if d.name == name:
                return d
        raise NamesMismatchError(f"no dimension named {name!r}; valid names: {list(self.names)}")

    def __repr__(self) -> str:
        return f"Skill(names={list(self.names)}, duration={self.duration:.3g} s)"

    def describe(self) -> str:
        """One line per dimension (the paper's ``Pattern(alpha_z, nfs)`` and the checks)."""
        return "\n".join(d.describe() for d in self.dimensions)

    # --- motion -----------------------------------------------------------------------------------
    def reproduce(self) -> Demonstration:
        """Roll every dimension out as learned, on the demonstration's time base.

        Returns:
            Demonstration of shape (T, D) with the skill's names, positions, velocities and
            accelerations of the DMPs.
        """
        return self.generalize()

    def generalize(
        self,
        *,
        goal: Mapping[str, float] | None = None,
        start: Mapping[str, float] | None = None,
        amplitude: Mapping[str, float] | None = None,
        duration: float | None = None,
    ) -> Demonstration:
        """Roll the skill out in a new situation.

        Args:
            goal: new goal per dimension name [m]; for a rhythmic dimension, its new anchor.
            start: new start per dimension name [m].
            amplitude: new amplitude factor per rhythmic dimension name [-] (1 = as demonstrated).
            duration: new duration [s] for every dimension (temporal scaling); ``None`` keeps it.

        Returns:
            Demonstration of shape (T', D) starting at the demonstration's first time stamp.

        Raises:
            NamesMismatchError: a name that is not a dimension of the skill (lists the valid ones).
            InvalidParameterError: a non-finite value, an amplitude for a discrete dimension, or a
                duration that is not positive.
        """
        goals = self._per_dimension(goal, "goal")
        starts = self._per_dimension(start, "start")
        amps = self._per_dimension(amplitude, "amplitude")
        for name in amps:
            if self[name].pattern != "rhythmic":
                rhythmic = [d.name for d in self.dimensions if d.pattern == "rhythmic"]
                raise InvalidParameterError(
                    f"amplitude applies to rhythmic dimensions only; {name!r} is discrete "
                    f"(rhythmic dimensions: {rhythmic}); give it a new goal instead"
                )
        if duration is not None:
            check_number(duration, "duration [s] (positive)", lo=0.0, hi=MAX_DURATION, open_lo=True)
        outs = [
            _guarded(
                d.name,
                lambda d=d: d.dmp.rollout(  # type: ignore[misc]
                    goal=goals.get(d.name),
                    start=starts.get(d.name),
                    amplitude=amps.get(d.name),
                    duration=None if duration is None else float(duration),
                ),
            )
            for d in self.dimensions
        ]
        t = outs[0].t
        Y = np.column_stack([o.Y[:, 0] for o in outs])
        Yd = np.column_stack([o.Yd[:, 0] for o in outs])
        Ydd = np.column_stack([o.Ydd[:, 0] for o in outs])
        return Demonstration(t, Y, self.names, Yd=Yd, Ydd=Ydd)

    def _per_dimension(self, values: Mapping[str, float] | None, what: str) -> dict[str, float]:
        if values is None:
            return {}
        if not isinstance(values, Mapping):
            raise InvalidParameterError(
                f"{what} must map dimension names to numbers, got {type(values).__name__}"
            )
        out: dict[str, float] = {}
        for name, value in values.items():
            if name not in self.names:
                raise NamesMismatchError(
                    f"{what} names unknown dimension {name!r}; valid names: {list(self.names)}"
                )
            out[name] = check_number(value, f"{what} of {name!r}")
        return out

    # --- files ------------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The skill as plain JSON values (the skill file's content)."""
        from .serialization import skill_to_dict

        return skill_to_dict(self)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the skill as JSON, atomically (see :mod:`toolbox.skill.serialization`).

        Raises:
            FileFormatError: the folder does not exist or cannot be written.
        """
        from .serialization import save_skill

        save_skill(self, path)
