r"""Algorithm 1 on the orientation: qw, qx, qy, qz learned as one quaternion DMP.

1. **Pattern** (lines 1-12): :func:`toolbox.analysis.analyze_orientation` on the recording as
   given (the log map about the mean rotation, three principal angles), unless forced.
2. **BO of (alpha_z, nfs)** (line 13): :func:`toolbox.tuning.optimize` on
   :class:`toolbox.dmp.OrientationFitObjective` (epsilon with angle, angular velocity and angular
   acceleration errors; its exact CasADi derivative drives the polish), as for positions.
3. **Virtual generalisation** (lines 15-28), as :mod:`toolbox.learning.verification` does for a
   position: a discrete model is rolled out to new goal orientations, the demonstrated goal
   turned about the demonstrated turn's axis by ``offset * range`` for each offset of
   :data:`~toolbox.learning.verification.DEFAULT_GOAL_OFFSETS` (range: the demonstrated angular
   range); a rhythmic one with new amplitude factors. Each generalised orientation is refit with the
   same (alpha_z, nfs), its three weight columns compared by Eq. 13 (flattened) with the refit of
   the model's own reproduction, and analysed again: the pattern must be kept. A discrete turn
   that ends where it started is searched with alpha_z of at least
   :data:`~toolbox.learning.goal_reach.ALPHA_Z_FLOOR`, as a position that does
   (:mod:`toolbox.learning.goal_reach`). When the raw recording is known, each generalisation
   is analysed as a recording of it would look (:func:`as_recorded`): the raw recording, on its
   own time base, turned by what the generalisation changes in the model's reproduction,
   :math:`q_{gen}\, \bar q_{rep}\, q_{raw}`, the rotation analogue of the positions'
   :math:`y_{raw} + (y_{gen} - y_{rep})` (:mod:`toolbox.learning.verification` says why). The
   reading before, :math:`q_{gen}\, \bar q_{pre}\, q_{raw}` (the rotation the preprocessing
   removed, applied again), is the same where the model reproduces the preprocessed recording
   (:math:`q_{rep} = q_{pre}`); where it does not (a rhythmic model of one period on a wrist
   whose period varies drifts out of phase), it put the recording's motion at the recording's
   phase beside the model's, and even the reproduction could read as another pattern.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation, Slerp

from ..exceptions import PatternAmbiguityWarning, ToolboxError
from ..skill.dimension_skill import Verification
from ..skill.orientation_skill import ORIENTATION_KEY, OrientationSkill
from .analysis_warnings import named_analysis
from .goal_reach import goal_reaching_bounds
from .verification import (  # verdict: Eq. 13 with the same zero rules as for positions
    DEFAULT_AMPLITUDE_FACTORS,
    DEFAULT_GOAL_OFFSETS,
    DEFAULT_THRESHOLD,
    generalized_pattern,
    verdict,
)

__all__ = [
    "OrientationJob",
    "as_recorded",
    "learn_orientation",
    "new_goals",
    "orientation_verification",
]

#: What the user-facing messages call the orientation group.
ORIENTATION_SUBJECT = "the orientation (qw, qx, qy, qz)"


@dataclass(frozen=True)
class OrientationJob:
    """Everything needed to learn the orientation (picklable); q are (T, 4) unit quaternions."""

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    forced: str | None
    budget: int
    seed: int
    k: tuple[float, float, float]
    objective: str
    threshold: float
    raw_t: NDArray[np.float64] | None = None
    raw_q: NDArray[np.float64] | None = None
    alpha_bounds: tuple[float, float] = (0.01, 50.0)
    nfs_bounds: tuple[int, int] = (2, 200)


def _refit(pattern: str, dmp: Any, t: NDArray[np.float64], q: NDArray[np.float64]) -> Any:
    from ..dmp import DiscreteQuaternionDMP, RhythmicQuaternionDMP

    a, n = float(dmp.alpha_z), int(dmp.nfs)
    if pattern == "discrete":
        same_rule = 0.0 if dmp.scaling_ == "goal" else 1.0 - 1e-12
        return DiscreteQuaternionDMP(a, n, goal_tolerance=same_rule).fit(t, q)
    try:
        return RhythmicQuaternionDMP(a, n).fit(t, q)
    except ToolboxError:
        return RhythmicQuaternionDMP(a, n, period=float(dmp.period_)).fit(t, q)


def _weights(pattern: str, dmp: Any, t: NDArray[np.float64], q: NDArray[np.float64]) -> Any:
    try:
        return np.asarray(_refit(pattern, dmp, t, q).weights_, dtype=np.float64).ravel()
    except ToolboxError:
        return None


def _analysed(t: NDArray[np.float64], q: NDArray[np.float64], *, forced: bool) -> str:
    """The pattern of a generalised orientation (``min_cycles`` as for positions)."""
    from ..analysis import analyze_orientation

    return generalized_pattern(t, q, forced=forced, analyze=analyze_orientation)


def _at(t: NDArray[np.float64], q: NDArray[np.float64], t_new: NDArray[np.float64]) -> Any:
    """Orientations q (T, 4) at times t, slerped to ``t_new`` (clipped to the span)."""
    slerp = Slerp(t, Rotation.from_quat(q, scalar_first=True))
    return slerp(np.clip(t_new, t[0], t[-1]))


def as_recorded(
    run: Any, rep: Any, recording: tuple[NDArray[np.float64], NDArray[np.float64]]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    r"""A generalised orientation as a recording of it would look (see the module docstring).

    Args:
        run: the generalised rollout (``t`` (T,) [s], ``y`` (T, 4) unit quaternions).
        rep: the model's reproduction, on the same kind of time base.
        recording: the raw recording ``(t_raw, q_raw)``, shapes (T_raw,) [s] and (T_raw, 4).

    Returns:
        ``(t_raw, q)``: :math:`q_{gen}(t_{raw})\, \bar q_{rep}(t_{raw})\, q_{raw}`, (T_raw, 4)
        unit quaternions; ``q_raw`` itself (up to sign) when ``run`` is the reproduction.
    """
    from ..dmp.quaternion import continuous

    t_raw, q_raw = recording
    raw = Rotation.from_quat(continuous(q_raw), scalar_first=True)
    change = _at(run.t, run.y, t_raw) * _at(rep.t, rep.y, t_raw).inv()  # in the world frame
    return t_raw, np.asarray((change * raw).as_quat(scalar_first=True), dtype=np.float64)


def new_goals(dmp: Any, offsets: tuple[float, ...]) -> tuple[tuple[float, ...], list[Any]]:
    """The discrete test's new goals: the goal turned about the turn's axis by offset * range."""
    from ..dmp.orientation_primitive import log_error

    turn = -log_error(dmp.goal_, dmp.start_[None, :])[0]
    norm = float(np.linalg.norm(turn))
    axis = turn / norm if norm > 1e-9 else np.array([0.0, 0.0, 1.0])
    angles = tuple(float(off * dmp.range_) for off in offsets)
    goal = Rotation.from_quat(dmp.goal_, scalar_first=True)
    goals = [(Rotation.from_rotvec(a * axis) * goal).as_quat(scalar_first=True) for a in angles]
    return angles, goals


def orientation_verification(
    pattern: str,
    dmp: Any,
    t: NDArray[np.float64],
    q: NDArray[np.float64],
    *,
    threshold: float = DEFAULT_THRESHOLD,
    demo_pattern: str | None = None,
    forced: bool = False,
    recording: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
) -> Verification:
    r"""Generalise a fitted quaternion DMP virtually, refit, report Eq. 13 and the re-analysis.

    Args:
        pattern: the model's pattern, ``"discrete"`` or ``"rhythmic"``.
        dmp: the fitted quaternion DMP.
        t: the demonstration's time stamps (T,) [s].
        q: the demonstrated orientation (T, 4) (continuous signs, unit norm).
        threshold: :math:`\text{threshold}_4` of the Eq. 13 test, in (0, 1).
        demo_pattern: the analysis of the demonstration (computed if ``None``).
        forced: whether ``pattern`` was forced (reported).
        recording: the raw recording ``(t_raw, q_raw)`` if ``t, q`` were preprocessed from it;
            each generalisation is then analysed as :func:`as_recorded` gives it.

    Returns:
        The :class:`~toolbox.skill.Verification` evidence.
    """
    if pattern == "discrete":
        settings, goals = new_goals(dmp, DEFAULT_GOAL_OFFSETS)
        runs = [dmp.rollout(goal=g) for g in goals]
    else:
        settings = tuple(float(a) for a in DEFAULT_AMPLITUDE_FACTORS)
        runs = [dmp.rollout(amplitude=a) for a in settings]
    w_a = np.asarray(dmp.weights_, dtype=np.float64).ravel()
    rep = dmp.rollout()
    w_o = _weights(pattern, dmp, rep.t, rep.y)
    refits, pats = [], []
    for run in runs:
        if recording is None:
            pats.append(_analysed(run.t, run.y, forced=forced))
        else:
            pats.append(_analysed(*as_recorded(run, rep, recording), forced=forced))
        refits.append(_weights(pattern, dmp, run.t, run.y))
    if demo_pattern is None:
        demo_pattern = _analysed(*((t, q) if recording is None else recording), forced=forced)
    return verdict(pattern, settings, w_o, w_a, refits, pats, threshold, demo_pattern, forced)


def _objective(pattern: str, job: OrientationJob) -> tuple[str, Any]:
    from ..dmp import OrientationFitObjective
    from ..dmp.period import NoPeriodError

    try:
        return pattern, OrientationFitObjective(pattern, job.t, job.q, k=job.k)
    except NoPeriodError:
        if pattern != "rhythmic":  # pragma: no cover - a discrete objective needs no period
            raise
        if job.forced:
            period = float(job.t[-1] - job.t[0])
            return pattern, OrientationFitObjective(pattern, job.t, job.q, k=job.k, period=period)
        warnings.warn(
            "the pattern analysis found a rhythmic orientation but no period could be "
            "estimated; learning it as discrete",
            PatternAmbiguityWarning,
            stacklevel=3,
        )
        return "discrete", OrientationFitObjective("discrete", job.t, job.q, k=job.k)


def learn_orientation(
    job: OrientationJob, progress: Callable[[], None] | None = None
) -> OrientationSkill:
    """Alg. 1 on the orientation (see the module docstring).

    A discrete turn that ends where it started is searched with alpha_z of at least
    :data:`~toolbox.learning.goal_reach.ALPHA_Z_FLOOR` (see :mod:`toolbox.learning.goal_reach`).
    """
    from ..analysis import analyze_orientation
    from ..tuning import optimize

    raw = (job.t, job.q) if job.raw_t is None or job.raw_q is None else (job.raw_t, job.raw_q)
    analysis = named_analysis(analyze_orientation, ORIENTATION_KEY, job.forced, *raw)
    pattern, obj = _objective(job.forced or analysis.pattern, job)
    alpha_bounds = job.alpha_bounds
    if pattern == "discrete":  # a turn back to its start needs a spring that reaches new goals
        alpha_bounds = goal_reaching_bounds(
            alpha_bounds, obj.fitted, ORIENTATION_KEY, stacklevel=3, subject=ORIENTATION_SUBJECT
        )
    res = optimize(
        obj,
        budget=job.budget,
        seed=job.seed,
        objective=job.objective,
        alpha_bounds=alpha_bounds,
        nfs_bounds=job.nfs_bounds,
        progress=None if progress is None else (lambda *_: progress()),
    )
    ver = orientation_verification(
        pattern,
        res.dmp,
        obj.t,
        obj.q,
        threshold=job.threshold,
        demo_pattern=analysis.pattern,
        forced=job.forced is not None,
        recording=None if job.raw_t is None or job.raw_q is None else (job.raw_t, job.raw_q),
    )
    h = res.history
    history = np.column_stack([h.alpha_z, h.nfs, h.epsilon]) if len(h) else np.zeros((0, 3))
    return OrientationSkill(
        res.dmp,
        cost=float(res.epsilon),
        verification=ver,
        history=history,
        polished=bool(res.polished),
        analysis=analysis.reason,
    )
