r"""The orientation (qw, qx, qy, qz) of a skill learned from several recordings.

The orientation is one group, learned by one quaternion DMP as for one recording
(:mod:`toolbox.learning.orientation`), from the mean of the aligned recordings:

1. **Pattern, decided from all.** Each raw recording's orientation is analysed
   (:func:`toolbox.analysis.analyze_orientation`); the majority decides, a recording that
   disagrees is reported with a :class:`~toolbox.exceptions.PatternAmbiguityWarning`, an even
   split is refused (:class:`~toolbox.exceptions.PatternVoteError`) unless
   ``patterns={"q": ...}`` decides. The calls are kept in the orientation's ``analysis`` line.
2. **One hemisphere.** q and -q are one rotation, so the recordings are first written in one
   chart: every sample as the rotation vector :math:`r_i(t) = \log(\bar q^{-1} q_i(t))` about the
   chordal L2 mean :math:`\bar q` of all samples of all recordings (:meth:`Rotation.mean
   <scipy.spatial.transform.Rotation.mean>`). Mapped back by :math:`\bar q \exp(r)`, every
   recording's quaternions are on the same side of :math:`\bar q` (sign-consistent across
   recordings, not only along each one).
3. **Alignment in time,** as the positions (:mod:`toolbox.learning.alignment`), on the three
   coordinates of :math:`r_i` together: time normalisation to the mean duration if discrete;
   if rhythmic, each recording's period (estimated on its coordinate of largest variance) scaled
   to the mean period, then the common shift of largest cross-correlation (summed over the three
   coordinates) with the first recording.
4. **The mean rotation** per sample: the chordal L2 mean of the aligned quaternions (the unit
   eigenvector of the largest eigenvalue of :math:`\sum_i q_i q_i^\top`, Markley et al. 2007,
   the mean :meth:`Rotation.mean <scipy.spatial.transform.Rotation.mean>` computes), made
   continuous along time.
5. **The quaternion DMP** is fitted to that mean rotation, (alpha_z, nfs) searched on its epsilon
   for orientation, and verified (Alg. 1 lines 15-28) on it.
6. **Spread.** Each aligned recording is also fitted with the chosen (alpha_z, nfs) (a rhythmic
   one with the mean's period, a discrete one with the mean's scale rule, so that their weights
   are comparable): these ``members`` of :class:`~toolbox.skill.OrientationSkill` keep the
   variation of the orientation as the positions' members do (:mod:`toolbox.learning.several`):
   :meth:`toolbox.skill.Skill.band` rolls them out and gives the mean rotation turned by plus or
   minus a multiple of their standard deviation (rotation vectors about the mean), and
   :meth:`toolbox.skill.Skill.sample` draws weights from their mean and covariance.
"""

from __future__ import annotations

import warnings
from collections import Counter
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from ..exceptions import PatternAmbiguityWarning, PatternVoteError, ToolboxError
from ..skill.orientation_skill import OrientationSkill, chordal_mean
from .alignment import _period, _phase_reader
from .orientation import OrientationJob, learn_orientation

__all__ = [
    "align_orientations",
    "fit_members",
    "learn_orientation_jointly",
    "mean_rotation",
    "vote_orientation",
]

#: the skill file's bound on the orientation's ``analysis`` line
MAX_ANALYSIS_CHARS = 200


def vote_orientation(
    recordings: Sequence[tuple[NDArray[np.float64], NDArray[np.float64]]], forced: str | None
) -> tuple[str, tuple[str, ...], str]:
    """The orientation's pattern by majority over the raw recordings.

    Args:
        recordings: ``(t, q)`` per recording: time stamps (T_i,) [s], unit quaternions (T_i, 4).
        forced: the pattern forced by ``patterns={"q": ...}``, or ``None``.

    Returns:
        ``(pattern, every recording's call, one line naming the calls and the majority's reason)``.

    Raises:
        PatternVoteError: as many recordings call the orientation discrete as rhythmic.
    """
    from ..analysis import analyze_orientation

    analyses = []
    for i, (t, q) in enumerate(recordings):
        try:
            analyses.append(analyze_orientation(t, q))
        except ToolboxError as exc:
            raise type(exc)(f"recording {i}, the orientation (qw, qx, qy, qz): {exc}") from exc
    calls = tuple(str(a.pattern) for a in analyses)
    counts = Counter(calls).most_common()
    if forced is None and len(counts) > 1 and counts[0][1] == counts[1][1]:
        raise PatternVoteError(
            "the orientation (qw, qx, qy, qz): the recordings disagree evenly on the pattern ("
            + "; ".join(f"recording {i}: {a.pattern} ({a.reason})" for i, a in enumerate(analyses))
            + "); decide with patterns={'q': 'discrete' | 'rhythmic'} or add a recording"
        )
    pattern = forced if forced is not None else counts[0][0]
    if forced is None:
        for i, a in enumerate(analyses):
            if calls[i] != pattern:
                warnings.warn(
                    f"the orientation (qw, qx, qy, qz): recording {i} looks {a.pattern} "
                    f"({a.reason}); learned as {pattern}, the call of {counts[0][1]} of "
                    f"{len(calls)} recordings",
                    PatternAmbiguityWarning,
                    stacklevel=3,
                )
    agree = next((a for a in analyses if str(a.pattern) == pattern), analyses[0])
    others = [str(i) for i, c in enumerate(calls) if c != pattern]
    line = (
        f"{'forced ' if forced is not None else ''}{pattern}: called so by "
        f"{calls.count(pattern)} of {len(calls)} recordings"
        + (f" (not recording {', '.join(others)})" if others else "")
        + f"; {agree.reason}"
    )
    line = line if len(line) <= MAX_ANALYSIS_CHARS else line[: MAX_ANALYSIS_CHARS - 3] + "..."
    return pattern, calls, line


def mean_rotation(Q: NDArray[np.float64]) -> NDArray[np.float64]:
    r"""The chordal L2 mean rotation of N recordings, sample by sample.

    Args:
        Q: unit quaternions (w, x, y, z), shape (N, T, 4): recording, sample.

    Returns:
        The mean unit quaternions, shape (T, 4), continuous along time (first ``w >= 0``). Each
        is the unit eigenvector of the largest eigenvalue of :math:`\sum_i q_i q_i^\top`, which
        does not depend on the signs of the :math:`q_i`.
    """
    from ..dmp.quaternion import continuous

    return continuous(chordal_mean(Q))


def _chart(
    recordings: Sequence[tuple[NDArray[np.float64], NDArray[np.float64]]],
) -> tuple[Rotation, list[NDArray[np.float64]]]:
    """The common reference rotation and each recording as rotation vectors about it (T_i, 3)."""
    every = Rotation.from_quat(np.concatenate([q for _, q in recordings]), scalar_first=True)
    ref = every.mean()
    return ref, [
        (ref.inv() * Rotation.from_quat(q, scalar_first=True)).as_rotvec() for _, q in recordings
    ]


def align_orientations(
    recordings: Sequence[tuple[NDArray[np.float64], NDArray[np.float64]]],
    pattern: str,
    rel: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The recordings' orientations on the common time base, in one hemisphere (steps 2-3).

    Args:
        recordings: ``(t, q)`` per recording: time stamps (T_i,) [s], unit quaternions (T_i, 4).
        pattern: the orientation's pattern, ``"discrete"`` or ``"rhythmic"``.
        rel: the common time base from its start, shape (T,) [s], spanning the mean duration.

    Returns:
        The aligned unit quaternions, shape (N, T, 4), all on the side of the common reference.
    """
    ref, charts = _chart(recordings)
    mean_d = float(rel[-1])
    out = np.empty((len(recordings), rel.size, 3))
    periods: list[float | None] = [None] * len(recordings)
    if pattern == "rhythmic":
        periods = [
            _period(t, r[:, int(np.argmax(r.var(axis=0)))])
            for (t, _), r in zip(recordings, charts, strict=True)
        ]
    if pattern == "rhythmic" and all(p is not None for p in periods):
        ps = np.array(periods, dtype=float)
        mean_p = float(ps.mean())
        lags = np.linspace(-mean_p / 2, mean_p / 2, 41)
        for i, ((t, _), r) in enumerate(zip(recordings, charts, strict=True)):
            span = float(t[-1] - t[0])
            readers = [
                _phase_reader(t - t[0], r[:, c], float(ps[i]), span, mean_p) for c in range(3)
            ]

            def read(at: NDArray[np.float64], readers: list[Any] = readers) -> NDArray[np.float64]:
                return np.column_stack([f(at) for f in readers])

            lag = 0.0
            if i > 0:
                ref0 = out[0] - out[0].mean(axis=0)
                ys = (read(rel + shift) for shift in lags)
                scores = [float(np.sum(ref0 * (y - y.mean(axis=0)))) for y in ys]
                lag = float(lags[int(np.argmax(scores))])
            out[i] = read(rel + lag)
    else:
        for i, ((t, _), r) in enumerate(zip(recordings, charts, strict=True)):
            at = rel * float(t[-1] - t[0]) / mean_d
            out[i] = np.column_stack([np.interp(at, t - t[0], r[:, c]) for c in range(3)])
    # q_ref exp(r) with |r| <= pi has a non-negative dot product with q_ref: one hemisphere
    return np.stack([(ref * Rotation.from_rotvec(o)).as_quat(scalar_first=True) for o in out])


def fit_members(dmp: Any, t: NDArray[np.float64], Q: NDArray[np.float64]) -> tuple[Any, ...]:
    """Step 6: each aligned recording fitted with the mean model's (alpha_z, nfs).

    Args:
        dmp: the fitted mean :class:`~toolbox.dmp.DiscreteQuaternionDMP` or
            :class:`~toolbox.dmp.RhythmicQuaternionDMP`.
        t: the skill's time base (T,) [s].
        Q: the aligned unit quaternions (N, T, 4).

    Returns:
        One fitted quaternion DMP per recording, of the mean's class and nfs (a rhythmic one with
        the mean's period, a discrete one with its scale rule, ``scaling_``).

    Raises:
        ToolboxError: (its subclass) a recording that cannot be fitted, named by its index.
    """
    from ..dmp import DiscreteQuaternionDMP, RhythmicQuaternionDMP

    a, n = float(dmp.alpha_z), int(dmp.nfs)
    opts = {"regression": dmp.regression, "ridge": dmp.ridge, "substeps": dmp.substeps}
    members = []
    for i, q in enumerate(Q):
        try:
            if isinstance(dmp, RhythmicQuaternionDMP):
                m: Any = RhythmicQuaternionDMP(a, n, period=float(dmp.period_), **opts)
            else:
                rule = 0.0 if dmp.scaling_ == "goal" else 1.0 - 1e-12  # the mean's scale rule
                m = DiscreteQuaternionDMP(a, n, goal_tolerance=rule, **opts)
            members.append(m.fit(t, q))
        except ToolboxError as exc:
            raise type(exc)(
                f"recording {i}, the orientation (qw, qx, qy, qz), fitted with the skill's "
                f"(alpha_z {a:.3g}, nfs {n}): {exc}"
            ) from exc
    return tuple(members)


def learn_orientation_jointly(
    raw: Sequence[tuple[NDArray[np.float64], NDArray[np.float64]]],
    prepared: Sequence[tuple[NDArray[np.float64], NDArray[np.float64]]],
    t: NDArray[np.float64],
    *,
    forced: str | None,
    budget: int,
    seed: int,
    k: tuple[float, float, float],
    objective: str,
    threshold: float,
    alpha_bounds: tuple[float, float] = (0.01, 50.0),
    nfs_bounds: tuple[int, int] = (2, 200),
) -> OrientationSkill:
    r"""Steps 1-5 of the module docstring: the orientation of a skill learned from several.

    Args:
        raw: ``(t, q)`` per recording as given (continuous signs): what the pattern is voted on.
        prepared: ``(t, q)`` per recording after the preprocessing: what is aligned and averaged.
        t: the skill's common time base, shape (T,) [s].
        forced: the orientation's pattern forced by ``patterns={"q": ...}``, or ``None``.
        budget: evaluations of the search.
        seed: its seed.
        k: (k1, k2, k3) of Eq. 9.
        objective: ``"paper"`` or ``"parsimonious"``.
        threshold: :math:`\text{threshold}_4` of Eq. 13.
        alpha_bounds: the search box's ``(lo, hi)`` of alpha_z (checked).
        nfs_bounds: the search box's ``(lo, hi)`` of nfs (checked).

    Returns:
        The :class:`~toolbox.skill.OrientationSkill` of the mean rotation, with one member per
        recording (step 6); its ``analysis`` names every recording's call.
    """
    pattern, calls, line = vote_orientation(raw, forced)
    unit = [(tt, q / np.linalg.norm(q, axis=1, keepdims=True)) for tt, q in prepared]
    Q = align_orientations(unit, pattern, t - t[0])
    mean_q = mean_rotation(Q)
    job = OrientationJob(
        t,
        mean_q,
        pattern,
        budget,
        seed,
        k,
        objective,
        threshold,
        alpha_bounds=alpha_bounds,
        nfs_bounds=nfs_bounds,
    )
    learned = learn_orientation(job)
    majority = Counter(calls).most_common(1)[0][0]
    verification = replace(learned.verification, forced=forced is not None, demo_pattern=majority)
    members = fit_members(learned.dmp, t, Q)
    return replace(learned, verification=verification, analysis=line, members=members)
