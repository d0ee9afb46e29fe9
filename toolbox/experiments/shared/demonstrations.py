"""The demonstrations of the experiments: the project's synthetic recordings (toolbox.datasets).

The paper's recordings are not public; :mod:`toolbox.datasets` makes demonstration sets that behave
like them (human-like motion at 30 Hz with millimetre noise). These helpers return them as
:class:`~toolbox.demonstration.Demonstration` objects with the dimension names the experiments use.
"""

from __future__ import annotations

from typing import Any

from ...demonstration import Demonstration
from ..exceptions import ExperimentError

__all__ = ["stacking_demonstration", "whiteboard_demonstration"]


def _as_demo(value: Any, names: tuple[str, ...], what: str) -> Demonstration:
    demo = value if isinstance(value, Demonstration) else getattr(value, "demonstration", value)
    if not isinstance(demo, Demonstration):
        raise ExperimentError(f"{what} did not return a Demonstration (got {type(value).__name__})")
    return demo.select(names)


def _dataset(name: str) -> Any:
    from ... import datasets

    fn = getattr(datasets, name, None)
    if fn is None:
        raise ExperimentError(
            f"toolbox.datasets.{name} is not available: the experiment's demonstrations are missing"
        )
    return fn


def whiteboard_demonstration(mode: int, index: int) -> Demonstration:
    """Demonstration ``index`` (0-4) of wiping mode ``mode`` (1 or 2): dimensions ``x, y`` [m]."""
    return _as_demo(_dataset("whiteboard_demo")(mode, index), ("x", "y"), "whiteboard_demo")


def stacking_demonstration(index: int) -> Demonstration:
    """Demonstration ``index`` (0-7) of moving a box onto another: ``x, y, z`` of its centre [m]."""
    return _as_demo(_dataset("stacking_demo")(index), ("x", "y", "z"), "stacking_demo")
