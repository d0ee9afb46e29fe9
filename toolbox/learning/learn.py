"""``learn``: Algorithm 1 of the paper on every dimension of a demonstration.

Per dimension (the paper: "the algorithm will be performed in each dimension"):

1. pattern analysis (Alg. 1 lines 1-12, :func:`toolbox.analysis.analyze_pattern`), unless forced,
   on the recording as given (the analysis is made for raw, noisy samples);
2. Bayesian optimisation of (alpha_z, nfs) on epsilon (line 13, :func:`toolbox.tuning.optimize`),
   on the preprocessed demonstration;
3. virtual generalisation and recognition (lines 15-28,
   :func:`toolbox.learning.verification.virtual_generalization`), on the preprocessed
   demonstration, its re-analysis seeing the generalisations as recordings.

Dimensions are independent, so with several of them they run in parallel worker processes (torch
limited to one thread per worker); all share the preprocessed demonstration's time base. The
worker processes persist: started by the first call that needs them, reused by the later ones,
stopped when the Python process exits or by :func:`shutdown_workers` (see ``n_jobs`` below).

**Orientation.** Columns named ``qw, qx, qy, qz`` (a unit quaternion, scalar first, as MuJoCo) are
one orientation group, learned by one quaternion DMP (:mod:`toolbox.learning.orientation`), never
as four scalars. Before anything else their samples are checked (all four columns, finite, norms
near 1: normalised with a warning when a little off, refused when far) and made continuous: sign
flips between samples (q and -q are the same rotation) are fixed, a turn of more than 90 degrees
between two samples (a tracking flip, not a sign flip) is refused. After the preprocessing
(smoothing and resampling treat the four continuous components as signals) they are normalised
again. ``patterns={"q": ...}`` forces the orientation's pattern.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..demonstration import Demonstration
from ..exceptions import InvalidParameterError, NamesMismatchError
from ..progress import Progress, check_progress, stderr_progress
from ..skill import DimensionSkill, Skill
from ..skill.orientation_skill import ORIENTATION_KEY, OrientationSkill
from ..validation import (
    check_budget,
    check_count,
    check_flag,
    check_k,
    check_number,
    check_objective,
    check_pattern,
    check_seed,
)
from ._dimension import Job
from ._workers import run_jobs, stop_pool
from .alignment import align_demonstrations, check_demonstrations, common_time
from .orientation import OrientationJob
from .preprocessing import Preprocessing
from .preprocessing import preprocess as preprocess_demo
from .several import learn_dimensions_jointly, vote_patterns
from .several_orientation import learn_orientation_jointly
from .verification import DEFAULT_THRESHOLD

if TYPE_CHECKING:
    from ..tuning.space import SearchSpace

__all__ = ["learn", "shutdown_workers"]


def _check_args(
    demo: Demonstration, budget: int, seed: int, k: Sequence[float], patterns: Any, objective: str
) -> tuple[tuple[float, float, float], dict[str, str]]:
    check_budget(budget)
    check_seed(seed)
    kk = check_k(k)
    check_objective(objective)
    forced: dict[str, str] = {}
    if patterns is not None:
        if not isinstance(patterns, Mapping):
            raise InvalidParameterError("patterns must map dimension names to a pattern")
        for name, pat in patterns.items():
            if name not in demo.names:
                raise NamesMismatchError(
                    f"patterns names unknown dimension {name!r}; valid names: {list(demo.names)}"
                )
            forced[str(name)] = check_pattern(pat, f"pattern of {name!r}").value
    return kk, forced


def learn(
    demo: Demonstration | Sequence[Demonstration],
    *,
    budget: int = 40,
    seed: int = 0,
    k: Sequence[float] = (1.0, 1.0, 1.0),
    patterns: Mapping[str, str] | None = None,
    preprocess: bool | Preprocessing = True,
    objective: str = "paper",
    threshold: float = DEFAULT_THRESHOLD,
    alpha_bounds: tuple[float, float] = (0.01, 50.0),
    nfs_bounds: tuple[int, int] = (2, 200),
    n_jobs: int | None = None,
    progress: Progress | None = None,
    verbose: bool = False,
) -> Skill:
    r"""Learn a skill from one demonstration, or from several of one task (Alg. 1 per dimension).

    With a list of recordings (same column names, durations within a factor of 2), the pattern
    of each dimension is the majority call over the recordings, the recordings are aligned
    (time normalisation if discrete, phase alignment if rhythmic), the DMP is their joint fit
    with (alpha_z, nfs) searched on epsilon summed over them, and the skill keeps one member DMP
    per recording as its spread (:meth:`~toolbox.skill.Skill.band`,
    :meth:`~toolbox.skill.Skill.sample`); see :mod:`toolbox.learning.several`. An orientation
    (qw, qx, qy, qz) is voted on likewise, aligned in time in one hemisphere, and learned from
    the recordings' mean rotation; see :mod:`toolbox.learning.several_orientation`.

    Args:
        demo: the recording, shape (T, D), or a list of recordings of the same task.
        budget: objective evaluations of the Bayesian search per dimension (at least 5).
        seed: seed of the search (the same for every dimension); same seed, same skill.
        k: weights (k1, k2, k3) of position, velocity and acceleration errors in epsilon (Eq. 9).
        patterns: force the pattern of some dimensions (name -> ``"discrete"`` | ``"rhythmic"``)
            instead of analysing it; for the paper's wrong-pattern study (Sec. IV-A).
        preprocess: ``True`` for the paper's preprocessing (:class:`Preprocessing`: zero-phase
            2nd-order Butterworth at 5 Hz, then spline to 1 kHz), ``False`` to learn on the samples
            as given, or a :class:`Preprocessing` of your own. Recorded in the skill.
        objective: ``"paper"`` (least epsilon) or ``"parsimonious"`` (see
            :func:`toolbox.tuning.optimize`).
        threshold: :math:`\text{threshold}_4` of the Eq. 13 test.
        alpha_bounds: the search box's ``(lo, hi)`` of alpha_z, ``0 < lo < hi``; default the
            paper's ``(0.01, 50)``. A discrete dimension that ends where it started is searched
            from alpha_z = 13.3 up (``lo`` permitting), so that its end reaches a new goal (see
            :mod:`toolbox.learning.goal_reach`).
        nfs_bounds: the search box's ``(lo, hi)`` of nfs, integers ``2 <= lo <= hi``; default the
            paper's ``(2, 200)``.
        n_jobs: worker processes over the dimensions (and the orientation) of one recording;
            ``None`` is one per dimension up to the number of CPUs, 1 learns in this process (no
            worker processes). A list of recordings is learned in this process whatever
            ``n_jobs`` says. The worker processes **persist**: the first call that needs them
            starts them, and every later call of this Python process with as many workers reuses
            them (starting a worker imports torch and BoTorch, a few seconds); a call with
            another number of workers replaces them. Each holds torch and the learning stack in
            memory, about 250 MB resident on Linux (most of it library pages shared with the
            other processes; about 30 MB its own), until the Python process exits, a call fails
            or is interrupted (Ctrl-C), or :func:`shutdown_workers` stops them.
        progress: called as ``progress(done, total)`` with evaluations made over all dimensions
            (:class:`toolbox.progress.Progress`); ``None`` (default) is silent.
        verbose: ``True`` writes ``learn: done/total`` to stderr at every tenth of the work (when
            no ``progress`` is given); ``False`` (default) is quiet.

    Returns:
        The :class:`~toolbox.skill.Skill`.

    Raises:
        InvalidParameterError: a bad budget, seed, k, pattern, objective, threshold or n_jobs.
        NamesMismatchError: ``patterns`` names an unknown dimension, or recordings with other
            column names.
        PatternVoteError: recordings that disagree evenly on a dimension's pattern (a minority
            that disagrees is learned by the majority, with a PatternAmbiguityWarning).
        DemonstrationError: the (preprocessed) demonstration cannot be learned (too short...).
    """
    from ..dmp.quaternion import as_quaternions, continuous, quaternion_columns

    demos = check_demonstrations(demo)
    demo = demos[0]

    q_cols = quaternion_columns(demo.names) if isinstance(demo, Demonstration) else None
    q_forced: str | None = None
    if q_cols is not None and isinstance(patterns, Mapping) and ORIENTATION_KEY in patterns:
        q_forced = check_pattern(
            patterns[ORIENTATION_KEY], f"pattern of the orientation {ORIENTATION_KEY!r}"
        ).value
        patterns = {n: p for n, p in patterns.items() if n != ORIENTATION_KEY}
    kk, forced = _check_args(demo, budget, seed, k, patterns, objective)
    for name in forced:
        if q_cols is not None and demo.index(name) in q_cols:
            raise InvalidParameterError(
                f"{name!r} is part of the orientation (qw, qx, qy, qz), learned as one group: "
                f"force its pattern with patterns={{{ORIENTATION_KEY!r}: ...}}"
            )
    raw_q = None
    if q_cols is not None:
        raw_q = continuous(as_quaternions(demo.Y[:, list(q_cols)]))
        Y = demo.Y.copy()
        Y[:, list(q_cols)] = raw_q
        demo = Demonstration(demo.t, Y, demo.names)
    check_number(threshold, "threshold", lo=0.0, hi=1.0, open_lo=True, open_hi=True)
    if n_jobs is not None:
        check_count(n_jobs, "n_jobs (None or)", minimum=1)
    report = check_progress(progress)
    if report is None and check_flag(verbose, "verbose"):
        report = stderr_progress("learn")
    if isinstance(preprocess, Preprocessing):
        settings = preprocess
    else:
        settings = Preprocessing() if preprocess else Preprocessing.off()
    from ..tuning.space import SearchSpace

    box = SearchSpace(alpha_bounds=alpha_bounds, nfs_bounds=nfs_bounds)  # checked at the door
    record = {
        "budget": int(budget),
        "seed": int(seed),
        "k": list(kk),
        "objective": objective,
        "threshold": float(threshold),
        "patterns": dict(forced),
        "alpha_bounds": list(box.alpha_bounds),
        "nfs_bounds": list(box.nfs_bounds),
    }
    if len(demos) > 1:
        return _learn_several(
            demos, q_cols, q_forced, settings, forced, record, kk, report, box,
            budget=int(budget), seed=int(seed), objective=objective, threshold=float(threshold),
        )  # fmt: skip
    data, used = preprocess_demo(demo, settings)
    scalar = [i for i in range(len(data.names)) if q_cols is None or i not in q_cols]
    jobs: list[Job | OrientationJob] = [
        Job(
            name,
            data.t,
            data.Y[:, i].copy(),
            forced.get(name),
            int(budget),
            int(seed),
            kk,
            objective,
            float(threshold),
            demo.t,
            demo.Y[:, i].copy(),
            alpha_bounds=box.alpha_bounds,
            nfs_bounds=box.nfs_bounds,
        )
        for i, name in ((i, data.names[i]) for i in scalar)
    ]
    if q_cols is not None:
        q = data.Y[:, list(q_cols)]
        jobs.append(
            OrientationJob(
                data.t,
                q / np.linalg.norm(q, axis=1, keepdims=True),
                q_forced,
                int(budget),
                int(seed),
                kk,
                objective,
                float(threshold),
                demo.t,
                raw_q,
                alpha_bounds=box.alpha_bounds,
                nfs_bounds=box.nfs_bounds,
            )
        )
    workers = min(len(jobs), os.cpu_count() or 1) if n_jobs is None else min(n_jobs, len(jobs))
    learned = run_jobs(jobs, workers, report)
    dims = [d for d in learned if isinstance(d, DimensionSkill)]
    orientation = next((o for o in learned if isinstance(o, OrientationSkill)), None)
    if q_forced is not None:
        forced[ORIENTATION_KEY] = q_forced
    return Skill(
        orientation=orientation,
        dimensions=tuple(dims),
        t=data.t,
        preprocessing=used.to_dict(),
        settings={**record, "patterns": dict(forced)},
    )


def shutdown_workers() -> bool:
    """Stop the worker processes :func:`learn` keeps, and free their memory, now.

    :func:`learn` with ``n_jobs`` other than 1 keeps its worker processes for the next call
    (see ``n_jobs`` there); they stop by themselves when the Python process exits. Call this in
    a long-running program (a server, a notebook) that is done learning. A later :func:`learn`
    starts new workers when it needs them. Jobs that are running finish first; calling it with
    no workers running does nothing.

    Example::

        from toolbox.learning import shutdown_workers

        skill = tb.learn(demo)                  # starts the workers (one per dimension)
        shutdown_workers()                      # stops them

    Returns:
        ``True`` if worker processes were stopped, ``False`` if none were running.
    """
    return stop_pool()


def _learn_several(
    demos: Sequence[Demonstration],
    q_cols: tuple[int, int, int, int] | None,
    q_forced: str | None,
    settings: Preprocessing,
    forced: dict[str, str],
    record: dict[str, Any],
    kk: tuple[float, float, float],
    report: Progress | None,
    box: SearchSpace,
    *,
    budget: int,
    seed: int,
    objective: str,
    threshold: float,
) -> Skill:
    """:func:`learn` given several recordings (checked): see :mod:`toolbox.learning.several`."""
    from ..dmp.quaternion import as_quaternions, continuous

    names = demos[0].names
    q_idx = [] if q_cols is None else list(q_cols)
    raw_q = [continuous(as_quaternions(d.Y[:, q_idx])) for d in demos] if q_idx else []
    if q_idx:  # the signs made continuous before the preprocessing filters them
        fixed = []
        for d, q in zip(demos, raw_q, strict=True):
            Y = d.Y.copy()
            Y[:, q_idx] = q
            fixed.append(Demonstration(d.t, Y, names))
        demos = fixed
    prepared = [preprocess_demo(d, settings) for d in demos]
    scalar = [n for i, n in enumerate(names) if i not in q_idx]
    t = common_time([p[0] for p in prepared])
    joint: list[DimensionSkill] = []
    if scalar:
        votes = vote_patterns([d.select(scalar) for d in demos], forced)
        aligned = align_demonstrations(
            [p[0].select(scalar) for p in prepared], {name: v[0] for name, v in votes.items()}
        )
        t = aligned.t
        joint = learn_dimensions_jointly(
            aligned,
            votes,
            budget=budget,
            seed=seed,
            k=kk,
            objective=objective,
            threshold=threshold,
            forced=forced,
            progress=report,
            alpha_bounds=box.alpha_bounds,
            nfs_bounds=box.nfs_bounds,
        )
    orientation = None
    if q_idx:
        orientation = learn_orientation_jointly(
            [(d.t, q) for d, q in zip(demos, raw_q, strict=True)],
            [(p[0].t, p[0].Y[:, q_idx]) for p in prepared],
            t,
            forced=q_forced,
            budget=budget,
            seed=seed,
            k=kk,
            objective=objective,
            threshold=threshold,
            alpha_bounds=box.alpha_bounds,
            nfs_bounds=box.nfs_bounds,
        )
        if q_forced is not None:
            forced[ORIENTATION_KEY] = q_forced
    return Skill(
        orientation=orientation,
        dimensions=tuple(joint),
        t=t,
        preprocessing=prepared[0][1].to_dict(),
        settings={**record, "patterns": dict(forced), "demonstrations": len(demos)},
    )
