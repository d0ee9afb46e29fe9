"""Errors of online execution (all below :class:`~toolbox.exceptions.ToolboxError`)."""

from __future__ import annotations

from ..exceptions import InvalidParameterError, ToolboxError

__all__ = ["CouplingError", "ExecutionError", "InvalidStepError"]


class ExecutionError(ToolboxError, ValueError):
    """An executor cannot be built or stepped as asked."""


class InvalidStepError(ExecutionError, InvalidParameterError):
    """A time step that is zero, negative or not finite, or a bad tracking error."""


class CouplingError(ExecutionError):
    """A coupling term raised, or returned something other than finite values of shape (D,)."""
