r"""Virtual generalisation: does the model generalise as its pattern promises (Alg. 1, 15-28)?

The paper's test (Sec. II-C, Eq. 13): roll the learned DMP out in new situations (discrete: new
goals, rhythmic: new amplitude factors), refit each generalised trajectory with the same
(alpha_z, nfs) and compare weight vectors by cosine similarity
:math:`r = w_a^T w_b / (|w_a| |w_b|)`; the pattern is verified when every :math:`|1 - r|` is below
:data:`DEFAULT_THRESHOLD` (:math:`\text{threshold}_4`).

**Which weights are compared.** Comparing the learned weights :math:`w_a` with the refit
:math:`w_g` of a generalised trajectory (the paper's literal reading, reported as
``Verification.learned_similarities``) mostly measures something else: locally weighted regression
is not idempotent (refitting a DMP's own *reproduction* already gives other weights, because the
rollout blends neighbouring basis functions), so on noisy demonstrations :math:`r(w_a, w_g)` drops
to 0.93-0.99 for a correct model. The verdict therefore compares :math:`w_g` with :math:`w_o`, the
refit of the model's own reproduction, so both vectors went through the same rollout-and-refit.

**Why Eq. 13 alone cannot fail here.** The transformation system is linear in :math:`y - y_0` and
:math:`g - y_0`, and the forcing term depends only on the phase. A discrete DMP's rollout to a new
goal :math:`g'` is therefore (up to the start velocity) :math:`y_0 + k (y - y_0)` with
:math:`k = (g' - y_0) / (g - y_0)`, and a rhythmic rollout with amplitude factor :math:`a` is the
reproduction scaled by :math:`a` about the anchor. Refitting divides the same scale out of the
forcing term again, so :math:`w_g = w_o` up to integration error, for the right pattern *and for
the wrong one*: the weights record the model, not whether the model suits the demonstration.
``tests/test_verification.py`` and ``bench/bench_learn.py`` measure this for the paper's
wrong-pattern study (Sec. IV-A); see ``docs/benchmarks/learn.rst``.

**The criterion that can fail.** Beside :math:`r`, each generalised trajectory is analysed again
with :func:`toolbox.analysis.analyze_pattern`, and the model's pattern must be *kept* by every one
of them. A rhythmic model forced on a point-to-point motion generalises to a scaled single sweep,
which the analysis calls discrete; a discrete model forced on an oscillation generalises to a
scaled oscillation, which the analysis calls rhythmic. A dimension is verified only when both
criteria hold. The analysis is made for recordings as users give them, noise included, so when
the raw recording is known (``recording=``, as :func:`toolbox.learn` passes it) each
generalisation is analysed as a recording of it would look: the raw recording, on its own time
base, changed by what the generalisation changes in the model's reproduction,
:math:`y_{raw} + (y_{gen} - y_{rep})`. Its noise is the recording's, and so is every part of the
motion the model does not reproduce: a rhythmic DMP has one period, and on a real walk, whose
stride period varies by a few per cent, it drifts out of phase with the recording; a real sensor
signal keeps sharp content above the 5 Hz filter (in Daphnet's accelerometers the part the
filter removes spans more than the part it keeps). Adding back only what the preprocessing
removed, :math:`y_{gen} + (y_{raw} - y_{pre})` (the reading before), put that content at the
recording's phase beside a rollout at the model's:
the reproduction itself could then read as noise ("range below the noise floor"), and 28 of the
48 Daphnet signals were reported as not verified (``bench/bench_real_learn.py``, seed 0). This
reading gives the recording itself for the reproduction (a = 1). It is not perfect either: the
part of the motion the model does not reproduce is not scaled with a generalisation, so the
half-amplitude run can still read as noise: 12 of those 48 signals stay not verified, and of
the 163 signals of that run it leaves 5 unverified that the reading before verified (against 19
the other way). Where the model reproduces the preprocessed
recording, :math:`y_{rep} = y_{pre}`, the two readings are the same (the paper's wrong-pattern
study, ``bench/bench_learn.py --study``, gives the same table with either).

Refits of a discrete model keep its scale rule (``g - y0``, or the demonstrated range for a
motion that ends where it started, see :class:`toolbox.dmp.DiscreteDMP`): otherwise a new goal
below the start switches the refit to ``g' - y0 < 0`` and flips the sign of the weights (r = -1
for a model that generalises correctly).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError, PatternAmbiguityWarning, ToolboxError
from ..skill.dimension_skill import DMP, Verification

if TYPE_CHECKING:
    from ..dmp import RhythmicDMP  # noqa: F401  (the DMP alias names it)

__all__ = [
    "DEFAULT_AMPLITUDE_FACTORS",
    "DEFAULT_GOAL_OFFSETS",
    "DEFAULT_THRESHOLD",
    "verdict",
    "virtual_generalization",
]

#: :math:`\text{threshold}_4`: the Eq. 13 test passes when every :math:`|1 - r|` is below it.
DEFAULT_THRESHOLD = 0.01
#: New goals of the discrete test: ``goal + offset * range`` of the demonstration.
DEFAULT_GOAL_OFFSETS = (-0.5, 0.5)
#: New amplitude factors of the rhythmic test.
DEFAULT_AMPLITUDE_FACTORS = (0.5, 1.5)


def _refit(pattern: str, dmp: DMP, t: NDArray[np.float64], y: NDArray[np.float64]) -> DMP:
    """Fit a new model with the same (alpha_z, nfs) to a generalised trajectory."""
    from ..dmp import DiscreteDMP, RhythmicDMP

    alpha_z, nfs = float(dmp.alpha_z), int(dmp.nfs)
    if pattern == "discrete":
        # the same scale rule as the model: g - y0, or the range when the model's start and goal
        # (almost) coincide; else a new goal below the start flips the sign of the weights
        same_rule = 0.0 if getattr(dmp, "scaling_", "goal") == "goal" else 1.0 - 1e-12
        return DiscreteDMP(alpha_z=alpha_z, nfs=nfs, goal_tolerance=same_rule).fit(t, y)
    # the trajectory is the model's own rollout, so its period is the model's: estimating it again
    # would only add the estimator's error, at 0.2 to 0.4 s a refit on 10,000 samples. Only the
    # period: anchor and amplitude are estimated from the trajectory. The model's amplitude r
    # would misdescribe a trajectory of amplitude a r (and cannot change a cosine); its anchor
    # moves learned_similarities by ~1e-4, not the verdict.
    own = float(dmp.period_) if isinstance(dmp, RhythmicDMP) else float(t[-1] - t[0])
    return RhythmicDMP(alpha_z=alpha_z, nfs=nfs, period=own).fit(t, y)


def _weights(
    pattern: str, dmp: DMP, t: NDArray[np.float64], y: NDArray[np.float64]
) -> NDArray[np.float64] | None:
    try:
        return np.asarray(_refit(pattern, dmp, t, y).weights_, dtype=np.float64)
    except ToolboxError:  # the trajectory cannot even be refit
        return None


def _cosine(a: NDArray[np.float64] | None, b: NDArray[np.float64] | None) -> float:
    """Eq. 13; 0 when either side could not be fit or is zero."""
    from ..analysis import weight_similarity

    if a is None or b is None:
        return 0.0
    try:
        r = float(weight_similarity(a, b))
    except ToolboxError:
        return 0.0
    return r if np.isfinite(r) else 0.0


def verdict(
    pattern: str,
    settings: tuple[float, ...],
    demo_weights: NDArray[np.float64] | None,
    learned_weights: NDArray[np.float64],
    refits: list[NDArray[np.float64] | None],
    generalized_patterns: list[str],
    threshold: float,
    demo_pattern: str,
    forced: bool,
) -> Verification:
    r"""The :class:`~toolbox.skill.Verification` of one virtual generalisation (Eq. 13 per run).

    Args:
        pattern: the model's pattern.
        settings: the new goals or amplitude factors, one per run.
        demo_weights: the weights refitted to the reproduction (w_o of Eq. 13).
        learned_weights: the model's own weights (w_a).
        refits: the weights refitted to each generalised run (w_g), ``None`` where it failed.
        generalized_patterns: the re-analysis of each run.
        threshold: :math:`\text{threshold}_4`.
        demo_pattern: the analysis of the demonstration.
        forced: whether ``pattern`` was forced.
    """
    sims = tuple(_cosine(demo_weights, w) for w in refits)
    return Verification(
        settings=settings,
        similarities=sims,
        learned_similarities=tuple(_cosine(learned_weights, w) for w in refits),
        threshold=float(threshold),
        similarity_passed=all(abs(1.0 - r) < threshold for r in sims),
        generalized_patterns=tuple(generalized_patterns),
        pattern_kept=all(p == pattern for p in generalized_patterns),
        demo_pattern=demo_pattern,
        forced=forced,
    )


def generalized_pattern(
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    *,
    forced: bool,
    analyze: Callable[..., Any] | None = None,
) -> str:
    """The pattern of a generalised trajectory; the analysis' doubts are not told again.

    A generalisation shows the demonstration's cycles. When the user forced the pattern they
    settled how many cycles make it rhythmic: the paper's two tests alone decide
    (``min_cycles=0``); otherwise the analysis reads it as it read the demonstration.

    Args:
        t: times (T,) [s].
        y: the trajectory, (T,) for a position, (T, 4) unit quaternions for an orientation.
        forced: whether the user forced the pattern.
        analyze: the analysis, :func:`~toolbox.analysis.analyze_pattern` (default) or
            :func:`~toolbox.analysis.analyze_orientation`.

    Returns:
        ``"discrete"`` or ``"rhythmic"``; ``"discrete"`` where the analysis refuses the
        trajectory (a generalised trajectory that is constant: no oscillation).
    """
    from ..analysis import analyze_pattern
    from ..analysis.pattern import MIN_CYCLES

    analysis = analyze_pattern if analyze is None else analyze
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PatternAmbiguityWarning)
            return str(analysis(t, y, min_cycles=0 if forced else MIN_CYCLES).pattern)
    except ToolboxError:
        return "discrete"


def virtual_generalization(
    pattern: str,
    dmp: DMP,
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    *,
    threshold: float = DEFAULT_THRESHOLD,
    goal_offsets: tuple[float, ...] = DEFAULT_GOAL_OFFSETS,
    amplitude_factors: tuple[float, ...] = DEFAULT_AMPLITUDE_FACTORS,
    demo_pattern: str | None = None,
    forced: bool = False,
    recording: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
) -> Verification:
    r"""Generalise a fitted DMP virtually, refit, and report Eq. 13 and the pattern re-analysis.

    Args:
        pattern: the model's pattern, ``"discrete"`` or ``"rhythmic"``.
        dmp: the fitted :class:`~toolbox.dmp.DiscreteDMP` or :class:`~toolbox.dmp.RhythmicDMP`.
        t: the demonstration's time stamps, shape (T,) [s].
        y: the demonstration's positions, shape (T,) [m].
        threshold: :math:`\text{threshold}_4` of the Eq. 13 test, in (0, 1).
        goal_offsets: discrete: new goals ``goal + offset * ptp(y)``.
        amplitude_factors: rhythmic: new amplitude factors (each positive, not 1).
        demo_pattern: the analysis of the demonstration itself (reported; computed if ``None``).
        forced: whether ``pattern`` was forced by the caller (reported).
        recording: the raw recording ``(t_raw, y_raw)`` of this dimension, shapes (T_raw,), if
            ``t, y`` were preprocessed from it. The re-analysis then looks at each generalised
            trajectory as a recording of it would look: ``y_raw`` changed by what the
            generalisation changes in the reproduction, ``y_raw + (y_gen - y_rep)(t_raw)`` (see
            the module docstring). Without it, smooth rollouts of near-still dimensions (a
            millimetre of sway) look rhythmic to an analysis made for noisy recordings.

    Returns:
        The :class:`~toolbox.skill.Verification` evidence.

    Raises:
        InvalidParameterError: a threshold outside (0, 1), an unknown pattern or empty settings.
    """
    if not 0.0 < threshold < 1.0:
        raise InvalidParameterError(f"threshold must lie in (0, 1), got {threshold!r}")
    if pattern not in ("discrete", "rhythmic"):
        raise InvalidParameterError(f"pattern must be 'discrete' or 'rhythmic', got {pattern!r}")
    from ..dmp import DiscreteDMP

    y = np.asarray(y, dtype=np.float64).reshape(-1)
    t = np.asarray(t, dtype=np.float64).reshape(-1)
    if pattern == "discrete":
        span = float(np.ptp(y))
        goal = dmp.goal_ if isinstance(dmp, DiscreteDMP) else dmp.anchor_
        settings = tuple(float(goal) + off * span for off in goal_offsets)
        runs = [dmp.rollout(goal=g) for g in settings]
    else:
        settings = tuple(float(a) for a in amplitude_factors)
        if any(a <= 0 for a in settings):
            raise InvalidParameterError(f"amplitude factors must be positive, got {settings}")
        runs = [dmp.rollout(amplitude=a) for a in settings]
    if not settings:
        raise InvalidParameterError("virtual generalisation needs at least one new situation")
    w_a = np.asarray(dmp.weights_, dtype=np.float64)
    rep = dmp.rollout()
    w_o = _weights(pattern, dmp, rep.t, rep.y)
    refits: list[NDArray[np.float64] | None] = []
    pats: list[str] = []
    if recording is not None:
        t_raw = np.asarray(recording[0], dtype=np.float64).reshape(-1)
        y_raw = np.asarray(recording[1], dtype=np.float64).reshape(-1)
        y_rep = np.interp(t_raw, rep.t, rep.y)  # the reproduction at the recording's stamps
    for run in runs:
        tg, yg = run.t, run.y
        if recording is None:
            pats.append(generalized_pattern(tg, yg, forced=forced))
        else:
            pats.append(
                generalized_pattern(
                    t_raw, y_raw + (np.interp(t_raw, tg, yg) - y_rep), forced=forced
                )
            )
        refits.append(_weights(pattern, dmp, tg, yg))
    if demo_pattern is None:
        demo_pattern = generalized_pattern(
            *((t, y) if recording is None else recording), forced=forced
        )
    return verdict(pattern, settings, w_o, w_a, refits, pats, threshold, demo_pattern, forced)
