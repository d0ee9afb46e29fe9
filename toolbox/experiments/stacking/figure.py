"""The stacking figure: the carried boxes' paths from above and over time, where they ended."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..shared.skill_figures import new_figure

__all__ = ["plot_stack"]


def plot_stack(
    paths: Sequence[tuple[str, NDArray[np.float64]]],
    boxes: Mapping[str, NDArray[np.float64]],
    targets: Mapping[str, NDArray[np.float64]],
    *,
    title: str,
) -> Any:
    """Top view and height of the carried boxes' paths, final and target box positions.

    Args:
        paths: ``(label, P (N, 3))`` box-centre paths in the table frame [m].
        boxes: final box centres [m].
        targets: where the stack wanted them [m].
        title: the figure's title.
    """
    fig = new_figure(10.0, 4.2)
    top, side = fig.subplots(1, 2)
    for i, (label, P) in enumerate(paths):
        top.plot(P[:, 0], P[:, 1], color=f"C{i}", lw=1.2, label=label)
        side.plot(np.linspace(0.0, 1.0, P.shape[0]), P[:, 2], color=f"C{i}", lw=1.2, label=label)
    for name, p in boxes.items():
        top.plot(p[0], p[1], "ks", ms=7, mfc="none")
        top.annotate(name, (p[0], p[1]), fontsize=7, xytext=(4, 4), textcoords="offset points")
    for p in targets.values():
        top.plot(p[0], p[1], "r+", ms=10)
    top.set_aspect("equal")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.grid(alpha=0.3)
    top.set_title("top view (squares: final boxes, +: targets)", fontsize=9)
    side.set_xlabel("normalised time of the move")
    side.set_ylabel("z of the box centre [m]")
    side.grid(alpha=0.3)
    side.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    return fig
