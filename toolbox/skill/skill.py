"""The :class:`Skill`: every learned dimension of a demonstration on one shared time base."""

from __future__ import annotations

import os
import sys
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..demonstration import Demonstration
from ..dmp.state import MAX_DURATION, MAX_WEIGHT
from ..exceptions import InvalidParameterError, NamesMismatchError, ToolboxError
from ..validation import check_count, check_number, check_seed
from .dimension_skill import DimensionSkill
from .orientation_skill import ORIENTATION_KEY, OrientationSkill, rotation_band
from .sampling import SampleClippedWarning, draw_weights

if TYPE_CHECKING:
    from ..dmp.rollout import Rollout
    from ..execution import Executor

__all__ = ["Skill"]


def _guarded(name: str, rollout: Callable[[], Rollout]) -> Rollout:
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
        orientation: the tool's orientation (columns qw, qx, qy, qz learned as one quaternion
            DMP, :class:`OrientationSkill`), or ``None``. Its columns come after the dimensions'
            in :attr:`names` and in every rollout.
    """

    dimensions: tuple[DimensionSkill, ...]
    t: NDArray[np.float64]
    preprocessing: Mapping[str, Any] = field(default_factory=dict)
    settings: Mapping[str, Any] = field(default_factory=dict)
    version: str = ""
    orientation: OrientationSkill | None = None

    def __post_init__(self) -> None:
        t = np.array(self.t, dtype=np.float64).reshape(-1)
        t.flags.writeable = False
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "dimensions", tuple(self.dimensions))
        if not self.dimensions and self.orientation is None:
            raise InvalidParameterError("a skill needs at least one dimension or an orientation")
        if self.orientation is not None:
            if not isinstance(self.orientation, OrientationSkill):
                raise InvalidParameterError(
                    "a skill's orientation is an OrientationSkill, got "
                    f"{type(self.orientation).__name__}"
                )
            t_o = self.orientation.dmp.t_
            if t_o is None or not np.array_equal(t_o, t):
                raise InvalidParameterError(
                    "the orientation was fitted on another time base than the skill's; every "
                    "dimension shares one"
                )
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
        names = list(self.names)
        if len(set(names)) != len(names):
            raise NamesMismatchError(f"dimension names must be unique, got {names}")
        if not self.version:
            # the package's version; looked up at run time (importing it here would be a cycle)
            package = sys.modules.get(__name__.split(".", 1)[0])
            object.__setattr__(self, "version", str(getattr(package, "__version__", "unknown")))

    # --- access -----------------------------------------------------------------------------------
    @property
    def names(self) -> tuple[str, ...]:
        """The column names of a rollout: the dimensions', then qw, qx, qy, qz (orientation)."""
        extra = () if self.orientation is None else self.orientation.names
        return (*(d.name for d in self.dimensions), *extra)

    @property
    def duration(self) -> float:
        """Duration of the demonstration [s]."""
        return float(self.t[-1] - self.t[0])

    @property
    def verified(self) -> bool:
        """Whether every dimension (and the orientation) passed the virtual generalisation."""
        ok = self.orientation is None or self.orientation.verified
        return ok and all(d.verified for d in self.dimensions)

    def __getitem__(self, name: str) -> DimensionSkill:
        """The dimension called ``name``.

        Raises:
            NamesMismatchError: no such dimension; the message lists the valid names.
        """
        for d in self.dimensions:
            if d.name == name:
                return d
        valid = [d.name for d in self.dimensions]
        hint = "; the orientation (qw..qz) is skill.orientation" if self.orientation else ""
        raise NamesMismatchError(f"no dimension named {name!r}; valid names: {valid}{hint}")

    def __repr__(self) -> str:
        return f"Skill(names={list(self.names)}, duration={self.duration:.3g} s)"

    def describe(self) -> str:
        """One line per dimension (the paper's ``Pattern(alpha_z, nfs)`` and the checks)."""
        lines = [d.describe() for d in self.dimensions]
        if self.orientation is not None:
            lines.append(self.orientation.describe())
        return "\n".join(lines)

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
        goal: Mapping[str, Any] | None = None,
        start: Mapping[str, Any] | None = None,
        amplitude: Mapping[str, float] | None = None,
        duration: float | None = None,
    ) -> Demonstration:
        """Roll the skill out in a new situation.

        Args:
            goal: new goal per dimension name [m]; for a rhythmic dimension, its new anchor. The
                key ``"q"`` gives the orientation's new goal (anchor, if rhythmic) as a unit
                quaternion ``(w, x, y, z)``.
            start: new start per dimension name [m]; ``"q"``: a new start orientation.
            amplitude: new amplitude factor per rhythmic dimension name [-] (1 = as demonstrated);
                ``"q"``: of a rhythmic orientation's angular amplitude.
            duration: new duration [s] for every dimension (temporal scaling); ``None`` keeps it.

        Returns:
            Demonstration of shape (T', D) starting at the demonstration's first time stamp; with
            an orientation, its last four columns are qw, qx, qy, qz (unit norm to rounding).

        Raises:
            NamesMismatchError: a name that is not a dimension of the skill (lists the valid ones),
                or ``"q"`` for a skill without orientation.
            InvalidParameterError: a non-finite value, an amplitude for a discrete dimension, or a
                duration that is not positive. NotARotationError: a ``"q"`` that is not a unit
                quaternion.
        """
        models = [d.dmp for d in self.dimensions]
        return self._generalize_with(models, goal, start, amplitude, duration)

    def band(
        self,
        *,
        goal: Mapping[str, float] | None = None,
        start: Mapping[str, float] | None = None,
        amplitude: Mapping[str, float] | None = None,
        duration: float | None = None,
        width: float = 2.0,
    ) -> tuple[Demonstration, Demonstration]:
        """The spread of a skill learned from several recordings, in a (new) situation.

        Every member (one DMP per recording, :attr:`DimensionSkill.members`) is generalised as
        :meth:`generalize` would; the band is their mean minus and plus ``width`` standard
        deviations, sample by sample. A dimension without members has a band of zero width
        around :meth:`generalize`. The orientation's members
        (:attr:`OrientationSkill.members`) give its columns qw..qz: the chordal mean rotation of
        their rollouts turned by minus and plus ``width`` times the per-axis standard deviation
        of their rotation vectors about it (:func:`~toolbox.skill.orientation_skill.rotation_band`;
        each bound turned from the mean by ``width`` times the members' RMS angle about it), unit
        quaternions.

        Args:
            goal: as :meth:`generalize`.
            start: as :meth:`generalize`.
            amplitude: as :meth:`generalize`.
            duration: as :meth:`generalize` [s].
            width: the band's half-width in standard deviations, finite and >= 0.

        Returns:
            ``(lower, upper)``, Demonstrations of the shape of :meth:`generalize`'s.

        Raises:
            InvalidParameterError: as :meth:`generalize`, or a bad ``width``.
        """
        k = check_number(width, "width", lo=0.0)
        runs = self._member_rollouts(goal, start, amplitude, duration)
        Y = np.stack([r.Y for r in runs])
        mid, sd = Y.mean(axis=0), (Y.std(axis=0, ddof=1) if len(runs) > 1 else 0.0 * Y[0])
        t = runs[0].t
        lower, upper = mid - k * sd, mid + k * sd
        if self.orientation is not None and self.orientation.members:
            runs_q = self._orientation_rollouts(goal, start, amplitude, duration)
            Q = np.stack([r.y for r in runs_q])
            _, lower[:, -4:], upper[:, -4:] = rotation_band(Q, k)
        return Demonstration(t, lower, self.names), Demonstration(t, upper, self.names)

    def sample(
        self,
        n: int,
        *,
        seed: int = 0,
        goal: Mapping[str, float] | None = None,
        start: Mapping[str, float] | None = None,
        amplitude: Mapping[str, float] | None = None,
        duration: float | None = None,
    ) -> list[Demonstration]:
        r"""Draw ``n`` motions from the skill's weight distribution (several recordings).

        Per dimension, weight vectors are drawn from the normal distribution of the members'
        weights (their mean and covariance, as a ProMP keeps them) and rolled out with the skill's
        fitted start, goal, scale and period, generalised as :meth:`generalize` says. Same seed,
        same samples. A dimension without members always rolls out its mean model. The
        orientation's weights (nfs, 3) are drawn so too, flattened, from its members' (after the
        dimensions', so that the dimensions' draws do not depend on it), and rolled out with the
        mean quaternion DMP's start, goal (anchor), scale and period.

        Every drawn weight is clipped to the bound every fitted model keeps,
        :math:`|c_i w_i| \le 10^{12}` with :math:`c_i` the phase at basis function i's centre
        (:func:`toolbox.dmp.state.weight_limits`), so that each drawn model is one the toolbox
        saves and loads; a draw that had to be clipped is reported by a
        :class:`~toolbox.skill.sampling.SampleClippedWarning`. Fitted members lie far inside
        the bound (phase-scaled weights of hundreds on the bundled recordings), so only a spread
        of members fitted at extreme alpha_z or nfs reaches it. Clipping, not redrawing, keeps
        the draws of a seed the same whatever the bound does to other draws.

        Args:
            n: number of samples, >= 1.
            seed: the seed of the draw, a non-negative integer.
            goal: as :meth:`generalize`.
            start: as :meth:`generalize`.
            amplitude: as :meth:`generalize`.
            duration: as :meth:`generalize` [s].

        Raises:
            InvalidParameterError: a bad ``n`` or ``seed``, or as :meth:`generalize`.
        """
        count = check_count(n, "n", minimum=1)
        draws = self._drawn_models(count, check_seed(seed))
        return [
            self._generalize_with(models, goal, start, amplitude, duration, q_model=q_model)
            for models, q_model in draws
        ]

    def _drawn_models(self, count: int, seed: int) -> list[tuple[list[Any], Any]]:
        """:meth:`sample`'s fitted models: per draw, one per dimension and the orientation's.

        The orientation's is ``None`` for a skill without orientation members (its mean model
        rolls out). Warns :class:`~toolbox.skill.sampling.SampleClippedWarning` if a draw was
        clipped to the weights' bound.
        """
        rng = np.random.default_rng(seed)
        columns: list[list[Any]] = []
        clipped: dict[str, int] = {}
        for d in self.dimensions:
            if not d.members:
                columns.append([d.dmp] * count)
                continue
            ws, clipped[d.name] = draw_weights(d.members, count, rng)
            state = d.dmp.state()
            columns.append([type(d.dmp).from_state({**state, "weights": w}) for w in ws])
        o = self.orientation
        q_models: list[Any] = [None] * count
        if o is not None and o.members:
            from ..dmp.orientation_state import quaternion_dmp_from_state

            ws, clipped[ORIENTATION_KEY] = draw_weights(o.members, count, rng)
            state = o.dmp.state()
            q_models = [quaternion_dmp_from_state({**state, "weights": w.tolist()}) for w in ws]
        if any(clipped.values()):
            where = ", ".join(f"{k!r} {v} of {count}" for k, v in clipped.items() if v)
            warnings.warn(
                f"Skill.sample: draws clipped to the weights' bound (|c_i w_i| <= {MAX_WEIGHT:g}, "
                f"c_i the phase at basis function i's centre): {where}; the members' weights "
                "spread that far only when recordings were fitted at a very high alpha_z or nfs",
                SampleClippedWarning,
                stacklevel=3,
            )
        return [([col[i] for col in columns], q_models[i]) for i in range(count)]

    # --- rollouts ---------------------------------------------------------------------------------
    def _member_rollouts(
        self,
        goal: Mapping[str, Any] | None,
        start: Mapping[str, Any] | None,
        amplitude: Mapping[str, float] | None,
        duration: float | None,
    ) -> list[Demonstration]:
        n = max((len(d.members) for d in self.dimensions), default=0)
        if n == 0:
            return [self.generalize(goal=goal, start=start, amplitude=amplitude, duration=duration)]
        pick = [list(d.members) if d.members else [d.dmp] * n for d in self.dimensions]
        return [
            self._generalize_with([col[i] for col in pick], goal, start, amplitude, duration)
            for i in range(n)
        ]

    def _orientation_rollouts(
        self,
        goal: Mapping[str, Any] | None,
        start: Mapping[str, Any] | None,
        amplitude: Mapping[str, float] | None,
        duration: float | None,
    ) -> list[Rollout]:
        """Every orientation member rolled out as :meth:`generalize` rolls out the mean."""
        q_goal, _ = self._orientation_value(goal, "goal")
        q_start, _ = self._orientation_value(start, "start")
        q_amp, _ = self._orientation_value(amplitude, "amplitude")
        assert self.orientation is not None
        return [
            _guarded(
                "q",
                lambda m=m: m.rollout(  # type: ignore[misc]
                    goal=q_goal,
                    start=q_start,
                    amplitude=q_amp,
                    duration=None if duration is None else float(duration),
                ),
            )
            for m in self.orientation.members
        ]

    def _generalize_with(
        self,
        models: Sequence[Any],
        goal: Mapping[str, Any] | None,
        start: Mapping[str, Any] | None,
        amplitude: Mapping[str, float] | None,
        duration: float | None,
        q_model: Any = None,
    ) -> Demonstration:
        """:meth:`generalize`, ``models[i]`` rolled out for dimension ``i``, ``q_model`` for q.

        ``q_model`` ``None`` rolls out the orientation's mean model.
        """
        q_goal, goal = self._orientation_value(goal, "goal")
        q_start, start = self._orientation_value(start, "start")
        q_amp, amplitude = self._orientation_value(amplitude, "amplitude")
        goals, starts, amps = self._request(goal, start, amplitude, duration)
        outs = [
            _guarded(
                d.name,
                lambda d=d, m=m: m.rollout(  # type: ignore[misc]
                    goal=goals.get(d.name),
                    start=starts.get(d.name),
                    amplitude=amps.get(d.name),
                    duration=None if duration is None else float(duration),
                ),
            )
            for d, m in zip(self.dimensions, models, strict=True)
        ]
        cols = [o.columns for o in outs]
        if self.orientation is not None:
            o = self.orientation
            if q_amp is not None and o.pattern != "rhythmic":
                raise InvalidParameterError(
                    "amplitude applies to a rhythmic orientation only; this one is discrete: "
                    "give it a new goal orientation instead"
                )
            q_dmp = o.dmp if q_model is None else q_model
            rot = _guarded(
                "q",
                lambda: q_dmp.rollout(
                    goal=q_goal,
                    start=q_start,
                    amplitude=q_amp,
                    duration=None if duration is None else float(duration),
                ),
            )
            outs.append(rot)
            cols.append(rot.columns)
        t = outs[0].t
        Y, Yd, Ydd = (np.hstack([c[i] for c in cols]) for i in range(3))
        return Demonstration(t, Y, self.names, Yd=Yd, Ydd=Ydd)

    def executor(
        self,
        *,
        goal: Mapping[str, Any] | None = None,
        start: Mapping[str, Any] | None = None,
        amplitude: Mapping[str, float] | None = None,
        duration: float | None = None,
    ) -> Executor:
        """An executor that steps the skill in a control loop (:mod:`toolbox.execution`).

        Takes the arguments of :meth:`generalize` (the key ``"q"`` for the orientation);
        stepping it with nothing changed reproduces the generalised motion. Goal, amplitude and
        duration may then change at any time (``set_goal``, ``set_amplitude``,
        ``set_duration``) without a jump. With an orientation, the quaternion DMP is stepped by
        :class:`~toolbox.execution.orientation.QuaternionPart` into the columns qw, qx, qy, qz.

        Example::

            ex = skill.executor(goal={"x": 0.4})
            while not ex.done:
                y = ex.step(0.001)          # positions (D,), the skill's column order

        With an orientation, its columns qw..qz come last and the key ``"q"`` takes its goal,
        start or amplitude as in :meth:`generalize`; the quaternion DMP's
        :class:`~toolbox.dmp.QuaternionStepper` steps it.

        Raises:
            NamesMismatchError: a name that is not a dimension of the skill.
            InvalidParameterError: as :meth:`generalize`; a skill with an orientation only (the
                executor steps at least one position dimension).
        """
        from ..execution import Executor
        from ..execution.orientation import QuaternionPart

        q_goal, goal = self._orientation_value(goal, "goal")
        q_start, start = self._orientation_value(start, "start")
        q_amp, amplitude = self._orientation_value(amplitude, "amplitude")
        goals, starts, amps = self._request(goal, start, amplitude, duration)
        if not self.dimensions:
            raise InvalidParameterError(
                "the executor steps position dimensions with the orientation; this skill has "
                "only an orientation: use skill.orientation.dmp.stepper() for it alone"
            )
        stepper = None
        if self.orientation is not None:
            o = self.orientation
            if q_amp is not None and o.pattern != "rhythmic":
                raise InvalidParameterError(
                    "amplitude applies to a rhythmic orientation only; this one is discrete: "
                    "give it a new goal orientation instead"
                )
            stepper = QuaternionPart(
                o.dmp,
                goal=q_goal,
                start=q_start,
                amplitude=q_amp,
                duration=None if duration is None else float(duration),
            )
        return Executor(
            [d.dmp for d in self.dimensions],
            goal=goals,
            start=starts,
            amplitude=amps,
            duration=None if duration is None else float(duration),
            orientation=stepper,
            columns=self.names,
        )

    def _request(
        self,
        goal: Mapping[str, float] | None,
        start: Mapping[str, float] | None,
        amplitude: Mapping[str, float] | None,
        duration: float | None,
    ) -> tuple[dict[str, float], dict[str, float], dict[str, float]]:
        """The checked goals, starts and amplitudes of :meth:`generalize` / :meth:`executor`."""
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
        return goals, starts, amps

    def _orientation_value(
        self, values: Mapping[str, Any] | None, what: str
    ) -> tuple[Any, Mapping[str, Any] | None]:
        """Split the orientation's entry (key ``"q"``) off a per-dimension mapping."""
        if not isinstance(values, Mapping) or ORIENTATION_KEY not in values:
            return None, values
        if self.orientation is None:
            raise NamesMismatchError(
                f"{what} names {ORIENTATION_KEY!r}, the orientation, but this skill has none "
                f"(no columns qw, qx, qy, qz); valid names: {[d.name for d in self.dimensions]}"
            )
        rest = {k: v for k, v in values.items() if k != ORIENTATION_KEY}
        value = values[ORIENTATION_KEY]
        if what == "amplitude":
            if isinstance(value, bool) or not isinstance(value, int | float | np.number):
                raise InvalidParameterError(
                    f"amplitude of 'q' must be a number (a factor on the angular amplitude), "
                    f"got {value!r}"
                )
            return float(value), rest
        from ..dmp.quaternion import as_rotation

        return as_rotation(value, what), rest

    def _per_dimension(self, values: Mapping[str, float] | None, what: str) -> dict[str, float]:
        if values is None:
            return {}
        if not isinstance(values, Mapping):
            raise InvalidParameterError(
                f"{what} must map dimension names to numbers, got {type(values).__name__}"
            )
        out: dict[str, float] = {}
        valid = [d.name for d in self.dimensions]
        for name, value in values.items():
            if name not in valid:
                hint = (
                    f" (the orientation is {ORIENTATION_KEY!r}: a quaternion (w, x, y, z))"
                    if self.orientation is not None
                    else ""
                )
                raise NamesMismatchError(
                    f"{what} names unknown dimension {name!r}; valid names: {valid}{hint}"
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
