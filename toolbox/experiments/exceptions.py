"""Errors of the experiments."""

from __future__ import annotations

from ..exceptions import ToolboxError

__all__ = ["ExperimentError"]


class ExperimentError(ToolboxError):
    """An experiment cannot run as asked (missing data, an impossible setting)."""
