"""Errors of the parameter search; all below :class:`toolbox.exceptions.ToolboxError`."""

from __future__ import annotations

from ..exceptions import InvalidParameterError, ToolboxError

__all__ = ["InvalidBoundsError", "InvalidBudgetError", "ObjectiveError", "TuningError"]


class TuningError(ToolboxError):
    """The search of (alpha_z, nfs) cannot run or cannot produce a result."""


class InvalidBoundsError(TuningError, InvalidParameterError):
    """The search bounds of alpha_z or nfs are not usable."""


class InvalidBudgetError(TuningError, InvalidParameterError):
    """The evaluation budget, initial design size or tolerance are not usable."""


class ObjectiveError(TuningError, ValueError):
    """The objective is of the wrong kind or returned no usable value."""
