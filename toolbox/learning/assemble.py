"""A skill from DMPs the user fitted (the scikit-learn route beside :func:`toolbox.learn`)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..demonstration import Demonstration
from ..dmp import DiscreteDMP, RhythmicDMP, epsilon
from ..exceptions import InvalidParameterError, NamesMismatchError
from ..skill import DimensionSkill, Skill
from .verification import DEFAULT_THRESHOLD, virtual_generalization

__all__ = ["skill_from_dmps"]


def skill_from_dmps(
    demo: Demonstration,
    dmps: Mapping[str, DiscreteDMP | RhythmicDMP],
    *,
    k: tuple[float, float, float] = (1.0, 1.0, 1.0),
    threshold: float = DEFAULT_THRESHOLD,
) -> Skill:
    r"""Assemble a :class:`~toolbox.skill.Skill` from fitted DMPs, with the evidence of ``learn``.

    Each DMP must have been fitted on its column of ``demo``
    (``dmp.fit(demo.t, demo.column(name))``); its epsilon (Eq. 9-12) on that column and its
    virtual generalisation (Alg. 1 lines 15-28) are computed here, so ``skill.verified`` means
    what it means for a learned skill.

    Args:
        demo: the demonstration the models were fitted on, shape (T, D).
        dmps: one fitted model per column name (every column of ``demo``, in any order).
        k: (k1, k2, k3) of epsilon.
        threshold: :math:`\text{threshold}_4` of the Eq. 13 test, in (0, 1).

    Returns:
        The skill, its dimensions in the demonstration's column order.

    Raises:
        NamesMismatchError: ``dmps`` does not name exactly the demonstration's columns.
        InvalidParameterError: a model that is not a fitted DMP, or fitted on another time base.
        NotFittedError: a model that is not fitted.
    """
    if not isinstance(demo, Demonstration):
        raise InvalidParameterError(f"demo must be a Demonstration, got {type(demo).__name__}")
    if not isinstance(dmps, Mapping) or set(dmps) != set(demo.names):
        got = sorted(dmps) if isinstance(dmps, Mapping) else type(dmps).__name__
        raise NamesMismatchError(
            f"dmps must map every column of the demonstration to its model: columns "
            f"{list(demo.names)}, got {got}"
        )
    dims = []
    for name in demo.names:
        dmp = dmps[name]
        if not isinstance(dmp, DiscreteDMP | RhythmicDMP):
            raise InvalidParameterError(
                f"dmps[{name!r}] must be a DiscreteDMP or RhythmicDMP, got {type(dmp).__name__}"
            )
        y = demo.column(name)
        if dmp.t_ is None or not np.array_equal(dmp.t_, demo.t):
            raise InvalidParameterError(
                f"dmps[{name!r}] was not fitted on the demonstration's time base; fit it with "
                f"dmp.fit(demo.t, demo.column({name!r}))"
            )
        ver = virtual_generalization(dmp.pattern, dmp, demo.t, y, threshold=threshold)
        cost = epsilon(dmp, demo.t, y, k=k)
        dims.append(DimensionSkill(name, dmp, cost=cost, verification=ver))
    return Skill(
        dimensions=tuple(dims),
        t=demo.t,
        preprocessing={"enabled": False},
        settings={"k": list(k), "threshold": float(threshold), "fitted_by": "user"},
    )
