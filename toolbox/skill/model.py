"""Rebuild the fitted DMP of a :class:`DimensionSkill` and roll it out (no refitting).

A skill file stores what :meth:`DiscreteDMP.fit` / :meth:`RhythmicDMP.fit` learned (weights, start,
goal, scale rule, period...). :func:`build_dmp` puts those numbers back on a new model object so
that its ``rollout`` is exactly the rollout of the model that was fitted; ``tests/test_skill.py``
checks this equality, which guards against the two drifting apart.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..demonstration import Demonstration
from ..exceptions import InvalidParameterError, ToolboxError
from .dimension_skill import DimensionSkill, Verification

__all__ = ["build_dmp", "dimension_from_dmp", "fitted_state", "rollout_dimension"]


def fitted_state(dmp: Any) -> dict[str, Any]:
    """The fitted numbers a rollout needs beyond weights, start, goal, period, anchor, amplitude.

    Returns:
        ``{"v0": tau * y'(0)}``, plus ``"scaling"`` (``"goal"`` | ``"range"``) and ``"range"``
        (peak-to-peak) for a discrete model.
    """
    state: dict[str, Any] = {"v0": float(dmp.v0_)}
    if dmp.pattern == "discrete":
        state["scaling"] = str(dmp.scaling_)
        state["range"] = float(dmp.range_)
    return state


def dimension_from_dmp(
    name: str,
    dmp: Any,
    *,
    cost: float,
    verification: Verification,
    history: NDArray[np.float64] | None = None,
    polished: bool = False,
) -> DimensionSkill:
    """The :class:`DimensionSkill` of a fitted DMP (the inverse of :func:`build_dmp`).

    Args:
        name: the dimension's name.
        dmp: a fitted :class:`~toolbox.dmp.DiscreteDMP` or :class:`~toolbox.dmp.RhythmicDMP`.
        cost: its epsilon on the demonstration.
        verification: the virtual-generalisation evidence.
        history: the BO history, shape (n, 3) (alpha_z, nfs, epsilon); empty if ``None``.
        polished: whether alpha_z was polished by a gradient method.
    """
    rhythmic = dmp.pattern == "rhythmic"
    return DimensionSkill(
        name=name,
        pattern=dmp.pattern,
        alpha_z=float(dmp.alpha_z),
        nfs=int(dmp.nfs),
        weights=np.asarray(dmp.weights_, dtype=np.float64),
        cost=float(cost),
        start=float(dmp.start_),
        goal=float(dmp.anchor_ if rhythmic else dmp.goal_),
        duration=float(dmp.duration_),
        period=float(dmp.period_) if rhythmic else None,
        anchor=float(dmp.anchor_) if rhythmic else None,
        amplitude=float(dmp.amplitude_) if rhythmic else None,
        history=np.zeros((0, 3)) if history is None else history,
        polished=bool(polished),
        verification=verification,
        **fitted_state(dmp),
    )


def build_dmp(d: DimensionSkill, t: NDArray[np.float64]) -> Any:
    """A fitted DMP equal to the one ``d`` was learned as, on the time base ``t`` (T,) [s].

    The skill's numbers become the model's :meth:`~toolbox.dmp.DiscreteDMP.state` and the model
    is rebuilt with :meth:`~toolbox.dmp.DiscreteDMP.from_state`.
    """
    from ..dmp import DiscreteDMP, RhythmicDMP
    from ..dmp.canonical import tau_of_period

    state: dict[str, Any] = {
        "start": d.start,
        "duration": d.duration,
        "v0": d.v0,
        "name": d.name,
        "weights": d.weights,
        "t": t,
    }
    if d.pattern == "discrete":
        scaling = d.scaling or "goal"
        rng = float(d.range if d.range is not None else 0.0)
        scale = d.goal - d.start if scaling == "goal" else rng
        state.update(goal=d.goal, range=rng, scaling=scaling, scale=scale)
        return DiscreteDMP.from_state(state, alpha_z=d.alpha_z, nfs=d.nfs)
    period = float(d.period)  # type: ignore[arg-type]
    state.update(period=period, anchor=d.anchor, amplitude=d.amplitude, tau=tau_of_period(period))
    return RhythmicDMP.from_state(state, alpha_z=d.alpha_z, nfs=d.nfs, period=period)


def rollout_dimension(
    d: DimensionSkill,
    t: NDArray[np.float64],
    *,
    goal: float | None = None,
    start: float | None = None,
    amplitude: float | None = None,
    duration: float | None = None,
) -> Demonstration:
    """Roll one dimension out (see :meth:`toolbox.skill.Skill.generalize`); shape (T', 1).

    Raises:
        InvalidParameterError: the numbers overflow (a new goal or duration far out of scale).
    """
    dmp = build_dmp(d, t)
    try:
        with np.errstate(all="ignore"):
            return dmp.rollout(goal=goal, start=start, amplitude=amplitude, duration=duration)
    except (ArithmeticError, ValueError) as exc:
        if isinstance(exc, ToolboxError):
            raise
        raise InvalidParameterError(
            f"cannot roll out dimension {d.name!r}: the numbers overflow ({exc}); check the "
            "goal, start, amplitude and duration against the demonstrated ones"
        ) from exc
