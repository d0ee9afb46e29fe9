r"""One skill from several demonstrations of one task (:func:`toolbox.learn` given a list).

Per dimension:

1. **Pattern, decided from all.** Each raw recording is analysed
   (:func:`toolbox.analysis.analyze_pattern`); the dimension takes the pattern of the majority,
   and every recording's call is kept in the skill (``DimensionSkill.votes``). A recording that
   disagrees is reported with a :class:`~toolbox.exceptions.PatternAmbiguityWarning` naming it
   and the analysis' reason; a tie is refused (:class:`~toolbox.exceptions.PatternVoteError`),
   unless ``patterns=`` decides.
2. **Alignment** on one time base (:mod:`toolbox.learning.alignment`): time normalisation for a
   discrete dimension, phase alignment for a rhythmic one.
3. **Joint fit.** The aligned recordings share one start, goal and time base, and locally
   weighted regression is linear in the forcing-term target, so the joint least-squares fit of all
   of them with common (alpha_z, nfs) is the fit of their mean: the skill's DMP is fitted to the
   mean recording. (alpha_z, nfs) are searched (:func:`toolbox.tuning.optimize`) on
   :math:`\sum_i \varepsilon(\mathrm{DMP}, \text{recording}_i)`, epsilon (Eq. 9-12) summed over the
   aligned recordings (:class:`SummedObjective`).
4. **Spread.** Each aligned recording is also fitted with the chosen (alpha_z, nfs): these
   ``members`` (one DMP per recording) keep the variation, as ProMPs keep a weight distribution:
   :meth:`toolbox.skill.Skill.band` rolls them out under the same generalisation and gives the
   mean plus or minus a multiple of their standard deviation, and
   :meth:`toolbox.skill.Skill.sample` draws weight vectors from their mean and covariance, with a
   seed. The skill file stores them.
5. **Verification** (Alg. 1 lines 15-28) of the mean model on the mean recording.
"""

from __future__ import annotations

import warnings
from collections import Counter
from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from ..demonstration import Demonstration
from ..dmp import DiscreteDMP, FitObjective, RhythmicDMP
from ..dmp.cost import demo_states, epsilon_of
from ..exceptions import PatternAmbiguityWarning, PatternVoteError, ToolboxError
from ..progress import Progress
from ..skill import DimensionSkill
from .alignment import Aligned
from .goal_reach import goal_reaching_bounds
from .verification import virtual_generalization

__all__ = ["SummedObjective", "learn_dimensions_jointly", "vote_patterns"]


class SummedObjective:
    r"""epsilon summed over aligned recordings: :math:`\sum_i \varepsilon(\mathrm{DMP}_{a,n}, y_i)`.

    The DMP at (alpha_z, nfs) is the one fitted to the mean recording (the joint fit, see the
    module docstring); it is rolled out once and compared with every recording.

    Args:
        pattern: ``"discrete"`` or ``"rhythmic"``.
        t: the common time base, shape (T,) [s].
        ys: the aligned recordings of one dimension, shape (N, T).
        k: (k1, k2, k3) of Eq. 9.
    """

    def __init__(
        self,
        pattern: str,
        t: NDArray[np.float64],
        ys: NDArray[np.float64],
        k: tuple[float, float, float],
    ) -> None:
        self.mean = FitObjective(pattern, t, ys.mean(axis=0), k=k)
        self.pattern = self.mean.pattern
        self.k = k
        self._demos = [demo_states(t, y)[1] for y in ys]

    def fitted(self, alpha_z: float, nfs: int) -> DiscreteDMP | RhythmicDMP:
        """The joint model at (alpha_z, nfs): the DMP fitted to the mean recording."""
        return self.mean.fitted(alpha_z, nfs)

    def __call__(self, alpha_z: float, nfs: int) -> float:
        """Epsilon of the joint model summed over the recordings."""
        run = self.fitted(alpha_z, nfs).rollout()
        states = (run.y, run.yd, run.ydd)
        return float(sum(epsilon_of(states, demo, self.k) for demo in self._demos))


def vote_patterns(
    demos: Sequence[Demonstration], forced: Mapping[str, str]
) -> dict[str, tuple[str, tuple[str, ...]]]:
    """The pattern of each dimension by majority over the raw recordings, with every call.

    Returns:
        ``{name: (pattern, (call of recording 0, call of recording 1, ...))}``.

    Raises:
        PatternVoteError: as many recordings call a dimension discrete as rhythmic.
    """
    from ..analysis import analyze_pattern

    out: dict[str, tuple[str, tuple[str, ...]]] = {}
    for name in demos[0].names:
        analyses = []
        for d in demos:
            try:
                analyses.append(analyze_pattern(d.t, d.column(name)))
            except ToolboxError as exc:
                raise type(exc)(f"recording {len(analyses)}, dimension {name!r}: {exc}") from exc
        calls = tuple(str(a.pattern) for a in analyses)
        if name in forced:
            out[name] = (forced[name], calls)
            continue
        counts = Counter(calls).most_common()
        if len(counts) > 1 and counts[0][1] == counts[1][1]:
            raise PatternVoteError(
                f"dimension {name!r}: the recordings disagree evenly on the pattern ("
                + "; ".join(
                    f"recording {i}: {a.pattern} ({a.reason})" for i, a in enumerate(analyses)
                )
                + f"); decide with patterns={{{name!r}: 'discrete' | 'rhythmic'}} or add a "
                "recording"
            )
        pattern = counts[0][0]
        for i, a in enumerate(analyses):
            if calls[i] != pattern:
                warnings.warn(
                    f"dimension {name!r}: recording {i} looks {a.pattern} ({a.reason}); learned "
                    f"as {pattern}, the call of {counts[0][1]} of {len(calls)} recordings",
                    PatternAmbiguityWarning,
                    stacklevel=3,
                )
        out[name] = (pattern, calls)
    return out


def _member(
    dmp: DiscreteDMP | RhythmicDMP, t: NDArray[np.float64], y: NDArray[np.float64], name: str
) -> DiscreteDMP | RhythmicDMP:
    """One aligned recording fitted with the joint model's (alpha_z, nfs) (and period)."""
    if isinstance(dmp, RhythmicDMP):
        return RhythmicDMP(dmp.alpha_z, dmp.nfs, period=dmp.period_).fit(t, y, name=name)
    return DiscreteDMP(dmp.alpha_z, dmp.nfs).fit(t, y, name=name)


def learn_dimensions_jointly(
    aligned: Aligned,
    votes: Mapping[str, tuple[str, tuple[str, ...]]],
    *,
    budget: int,
    seed: int,
    k: tuple[float, float, float],
    objective: str,
    threshold: float,
    forced: Mapping[str, str],
    progress: Progress | None,
    alpha_bounds: tuple[float, float] = (0.01, 50.0),
    nfs_bounds: tuple[int, int] = (2, 200),
) -> list[DimensionSkill]:
    r"""Steps 3-5 of the module docstring for every dimension of ``aligned``.

    Args:
        aligned: the recordings on one time base.
        votes: :func:`vote_patterns`' result.
        budget: evaluations of the search per dimension.
        seed: its seed.
        k: (k1, k2, k3) of Eq. 9.
        objective: ``"paper"`` or ``"parsimonious"``.
        threshold: :math:`\text{threshold}_4` of Eq. 13.
        forced: the dimensions whose pattern the caller forced.
        progress: ``progress(done, total)`` over the search evaluations of all dimensions.
        alpha_bounds: the search box's ``(lo, hi)`` of alpha_z (checked); a discrete dimension
            that ends where it started is searched from
            :data:`~toolbox.learning.goal_reach.ALPHA_Z_FLOOR` up.
        nfs_bounds: the search box's ``(lo, hi)`` of nfs (checked).
    """
    from ..tuning import optimize

    total = budget * len(aligned.names)
    dims = []
    for j, name in enumerate(aligned.names):
        pattern = votes[name][0]
        ys = aligned.Y[:, :, j]
        target = SummedObjective(pattern, aligned.t, ys, k)
        offset = j * budget
        tick = None if progress is None else (lambda d, _n, o=offset: progress(o + d, total))
        box = alpha_bounds
        if pattern == "discrete":  # a motion back to its start needs a spring that reaches goals
            box = goal_reaching_bounds(alpha_bounds, target.fitted, name, stacklevel=4)
        res = optimize(
            target,
            budget=budget,
            seed=seed,
            objective=objective,
            alpha_bounds=box,
            nfs_bounds=nfs_bounds,
            progress=tick,
        )
        dmp = res.dmp
        mean_y = ys.mean(axis=0)
        ver = virtual_generalization(
            pattern,
            dmp,
            aligned.t,
            mean_y,
            threshold=threshold,
            demo_pattern=Counter(votes[name][1]).most_common(1)[0][0],
            forced=name in forced,
        )
        members = tuple(_member(dmp, aligned.t, y, name) for y in ys)
        h = res.history
        history = np.column_stack([h.alpha_z, h.nfs, h.epsilon]) if len(h) else np.zeros((0, 3))
        dims.append(
            DimensionSkill(
                name,
                dmp,
                cost=float(res.epsilon),
                verification=ver,
                history=history,
                polished=bool(res.polished),
                members=members,
                votes=votes[name][1],
            )
        )
    return dims
