"""Checks of user input, written once: numbers, counts, seeds, budgets, patterns, objectives.

The public entry points (:func:`toolbox.learn`, :func:`toolbox.optimize`, the DMP constructors,
:meth:`toolbox.skill.Skill.generalize`, the command line) call these; each raises a
:class:`~toolbox.exceptions.ToolboxError` subclass (also a ``ValueError``) whose message names the
argument, what was given and what is accepted. The constants shared between entry points are
defined here and nowhere else.
"""

from __future__ import annotations

import math
from enum import StrEnum
from typing import Any

import numpy as np

from .exceptions import InvalidParameterError, ToolboxError

__all__ = [
    "MIN_BUDGET",
    "OBJECTIVES",
    "PATTERNS",
    "Objective",
    "Pattern",
    "check_budget",
    "check_count",
    "check_flag",
    "check_k",
    "check_number",
    "check_objective",
    "check_pattern",
    "check_seed",
]


class Pattern(StrEnum):
    """The two kinds of movement (paper Sec. II): point-to-point or periodic."""

    DISCRETE = "discrete"
    RHYTHMIC = "rhythmic"


class Objective(StrEnum):
    """What the parameter search chooses (see :func:`toolbox.tuning.optimize`)."""

    #: least epsilon (Eq. 9), the paper's choice
    PAPER = "paper"
    #: the smallest nfs within a tolerance of the least epsilon
    PARSIMONIOUS = "parsimonious"


#: The accepted pattern names.
PATTERNS: tuple[str, ...] = tuple(p.value for p in Pattern)
#: The accepted objective names.
OBJECTIVES: tuple[str, ...] = tuple(o.value for o in Objective)
#: The smallest budget of a search: the initial design of :func:`toolbox.tuning.optimize` is at
#: least this many evaluations.
MIN_BUDGET = 5
#: Largest seed: torch and numpy seed generators from 32-bit integers.
MAX_SEED = 2**32 - 1


def _is_integer(value: Any) -> bool:
    return not isinstance(value, bool) and isinstance(value, int | np.integer)


def check_count(
    value: Any,
    what: str,
    *,
    minimum: int = 0,
    maximum: int | None = None,
    error: type[ToolboxError] = InvalidParameterError,
    why: str = "",
) -> int:
    """An integer in ``[minimum, maximum]`` (bools refused).

    Args:
        value: the input.
        what: its name in the message (an argument or a CLI flag).
        minimum: the smallest accepted value.
        maximum: the largest accepted value, or ``None``.
        error: the class raised (a subclass of InvalidParameterError).
        why: a reason appended to the message, in parentheses.

    Raises:
        InvalidParameterError: (or ``error``) not an integer, or out of range.
    """
    hi = "" if maximum is None else f" and <= {maximum}"
    ok = _is_integer(value) and minimum <= value and (maximum is None or value <= maximum)
    if not ok:
        reason = f" ({why})" if why else ""
        raise error(f"{what} must be an integer >= {minimum}{hi}{reason}, got {value!r:.60}")
    return int(value)


def check_seed(value: Any, what: str = "seed") -> int:
    """A seed: an integer in [0, :data:`MAX_SEED`] (what torch's and numpy's generators take).

    Raises:
        InvalidParameterError: anything else.
    """
    return check_count(value, what, minimum=0, maximum=MAX_SEED)


def check_budget(
    value: Any, what: str = "budget", *, error: type[ToolboxError] = InvalidParameterError
) -> int:
    """A search budget: an integer >= :data:`MIN_BUDGET` (the initial design alone takes that many).

    Raises:
        InvalidParameterError: (or ``error``) anything else.
    """
    why = f"the search's initial design alone takes {MIN_BUDGET} evaluations"
    return check_count(value, what, minimum=MIN_BUDGET, error=error, why=why)


def check_number(
    value: Any,
    what: str,
    *,
    lo: float = -math.inf,
    hi: float = math.inf,
    open_lo: bool = False,
    open_hi: bool = False,
    error: type[ToolboxError] = InvalidParameterError,
) -> float:
    """A finite real number within ``lo .. hi`` (each end open or closed; bools refused).

    Raises:
        InvalidParameterError: (or ``error``) not a number, not finite, or out of range.
    """
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value.item()  # a 0-d array, as indexing or reductions give
    number = not isinstance(value, bool) and isinstance(
        value, int | float | np.integer | np.floating
    )
    try:
        v = float(value) if number else math.nan
    except OverflowError:  # an int of hundreds of digits
        v = math.inf
    inside = (v > lo if open_lo else v >= lo) and (v < hi if open_hi else v <= hi)
    if not (number and math.isfinite(v) and inside):
        left = "(" if open_lo else "["
        right = ")" if open_hi else "]"
        where = "" if (lo, hi) == (-math.inf, math.inf) else f" in {left}{lo:g}, {hi:g}{right}"
        raise error(f"{what} must be a finite number{where}, got {value!r:.60}")
    return v


def check_flag(value: Any, what: str) -> bool:
    """A bool (``True`` / ``False``; 0 and 1 refused, so a misplaced argument is caught).

    Raises:
        InvalidParameterError: anything else.
    """
    if not isinstance(value, bool | np.bool_):
        raise InvalidParameterError(f"{what} must be True or False, got {value!r:.60}")
    return bool(value)


def check_pattern(value: Any, what: str = "pattern") -> Pattern:
    """A pattern name (or :class:`Pattern`).

    Raises:
        InvalidParameterError: anything but ``"discrete"`` or ``"rhythmic"``.
    """
    try:
        return Pattern(value)
    except ValueError:
        raise InvalidParameterError(
            f"{what} must be one of {list(PATTERNS)}, got {value!r:.60}"
        ) from None


def check_objective(value: Any, what: str = "objective") -> Objective:
    """An objective name (or :class:`Objective`).

    Raises:
        InvalidParameterError: anything but ``"paper"`` or ``"parsimonious"``.
    """
    try:
        return Objective(value)
    except ValueError:
        raise InvalidParameterError(
            f"{what} must be one of {list(OBJECTIVES)}, got {value!r:.60}"
        ) from None


def check_k(value: Any, what: str = "k") -> tuple[float, float, float]:
    """The weights (k1, k2, k3) of Eq. 9: three finite numbers >= 0, not all 0.

    Raises:
        InvalidParameterError: anything else.
    """
    try:
        kk = tuple(check_number(v, what, lo=0.0) for v in value)
    except (TypeError, InvalidParameterError):
        kk = ()
    if len(kk) != 3 or not any(kk):
        raise InvalidParameterError(
            f"{what} must be three finite numbers >= 0 (k1, k2, k3), not all 0, got {value!r:.60}"
        )
    return kk[0], kk[1], kk[2]
