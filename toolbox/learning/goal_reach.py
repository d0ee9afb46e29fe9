r"""A discrete motion that returns to its start must still reach a new goal: the alpha_z floor.

A discrete DMP whose demonstration ends (almost) where it started learns its forcing term with
the demonstrated range as its scale (``"range"`` scaling, see :class:`toolbox.dmp.DiscreteDMP`):
a hand that rises, points and comes back, a jump, a knee that bends and straightens. A new goal
then leaves the forcing term as it is, and only the spring moves the end. The transformation
system (Eq. 1-2) is linear, so the generalised run minus the reproduction obeys the spring alone,

.. math::
    \tau^2 \ddot\Delta + \alpha_z \tau \dot\Delta + \tfrac{\alpha_z^2}{4} (\Delta - \delta g) = 0,
    \quad \Delta(0) = \dot\Delta(0) = 0,

critically damped with rate :math:`\alpha_z / (2\tau)`. At the end of the movement (:math:`t =
\tau`) the share of the goal change :math:`\delta g` still missing is

.. math::
    m(\alpha_z) = (1 + \alpha_z / 2)\, e^{-\alpha_z / 2},

whatever the demonstration. The paper's search box goes down to alpha_z = 0.01, where m = 0.99999:
the search, which sees only how well the model repeats the demonstration (epsilon, Eq. 9), is free
to pick a spring too weak to move, and the skill then ignores every new goal (and every new
start) while Eq. 13 and the pattern re-analysis still pass. On the real recordings of
``data/real`` (hand positions tracked in video, Wiimote pick-ups, motion capture, handwriting)
it picked alpha_z from 0.01 to 4.3 on four such dimensions, and their generalised ends stayed
36 % to 100 % of the goal change short of the new goal.

So for a dimension learned with ``"range"`` scaling the lower bound of alpha_z is raised to
:data:`ALPHA_Z_FLOOR`, where m = :data:`END_MISS` (1 %). With ``"goal"`` scaling (the paper's
Eq. 3, a motion from one place to another) a new goal rescales the whole run, which ends at the
new goal for every alpha_z, and the box is left as given. When the caller's box lies wholly
below the floor it is kept, with a warning that says how much of a goal change the skill will
miss.

**The orientation** (:class:`toolbox.dmp.DiscreteQuaternionDMP`) has the same spring. Its state
is the log error :math:`e = \mathrm{Log}(g \bar q)` [rad] to the goal, its transformation system
is linear in e, and a turn that ends where it started (the angle from the start to the goal,
:math:`|\mathrm{Log}(g \bar q_0)|`, below ``GOAL_TOLERANCE`` = 0.1 of the demonstrated angular
range, the largest peak-to-peak of a component of e: the quaternion DMP's own ``"range"`` rule)
has the forcing term :math:`\mathrm{range}\; M = \mathrm{range}\, I`, whatever the goal. A new
goal changes only :math:`e(0)`, so the end's angle to the new goal is m(alpha_z) times the goal
change, the same share as above: 1.4 % to 6.4 % of a 30 degree change on turns out and back
where the search picked alpha_z 8.9 to 12.4 (``tests/test_orientation_goal_reach.py``). Such a
turn is searched from the same floor, with the same warning.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from typing import Any

from scipy.special import lambertw

from ..exceptions import ToolboxWarning

__all__ = ["ALPHA_Z_FLOOR", "END_MISS", "end_miss", "goal_reaching_bounds"]

#: The share of a goal change a ``"range"``-scaled discrete skill may miss at its end.
END_MISS = 0.01
#: The least alpha_z with ``end_miss(alpha_z) == END_MISS``: (1 + a/2) exp(-a/2) = m is
#: u exp(u) = -m / e with u = -(1 + a/2), solved by the lower branch of Lambert's W (13.28).
ALPHA_Z_FLOOR = float(2.0 * (-1.0 - lambertw(-END_MISS / math.e, -1).real))


def end_miss(alpha_z: float) -> float:
    r"""The share of a goal change a ``"range"``-scaled discrete DMP misses at its end.

    Args:
        alpha_z: the spring gain, > 0.

    Returns:
        :math:`(1 + \alpha_z / 2) e^{-\alpha_z / 2}`, in (0, 1).
    """
    half = 0.5 * float(alpha_z)
    return (1.0 + half) * math.exp(-half)


def goal_reaching_bounds(
    alpha_bounds: tuple[float, float],
    fitted: Callable[[float, int], Any],
    name: str,
    *,
    stacklevel: int = 2,
    subject: str | None = None,
) -> tuple[float, float]:
    """The alpha_z box to search for a discrete dimension (see the module docstring).

    Args:
        alpha_bounds: the caller's ``(lo, hi)`` of alpha_z (checked).
        fitted: ``fitted(alpha_z, nfs)`` -> the discrete DMP fitted to the dimension (e.g.
            :meth:`toolbox.dmp.FitObjective.fitted`); called once, with nfs = 2, to read the
            scale rule the fit picks (``scaling_``).
        name: the dimension's name, for the warning.
        stacklevel: of the warning.
        subject: what the warning calls the motion (default ``dimension 'name'``), e.g. ``the
            orientation (qw, qx, qy, qz)``.

    Returns:
        ``(max(lo, ALPHA_Z_FLOOR), hi)`` for a ``"range"``-scaled dimension when ``hi`` is above
        the floor; otherwise ``alpha_bounds`` unchanged.

    Warns:
        ToolboxWarning: a ``"range"``-scaled dimension whose box lies wholly below the floor.
    """
    lo, hi = (float(v) for v in alpha_bounds)
    if lo >= ALPHA_Z_FLOOR:
        return lo, hi
    if getattr(fitted(hi, 2), "scaling_", "goal") != "range":
        return lo, hi
    if hi <= ALPHA_Z_FLOOR:
        warnings.warn(
            f"{subject or f'dimension {name!r}'} ends where it started, so only the spring "
            f"moves its end to a new goal: with alpha_z at most {hi:g} (--alpha-max, "
            f"alpha_bounds) the skill's end will miss at least {end_miss(hi):.0%} of a goal "
            f"change; alpha_z of "
            f"{ALPHA_Z_FLOOR:.3g} or more misses {END_MISS:.0%} of it",
            ToolboxWarning,
            stacklevel=stacklevel,
        )
        return lo, hi
    return ALPHA_Z_FLOOR, hi
