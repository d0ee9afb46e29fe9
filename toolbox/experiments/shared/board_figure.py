"""A wiping run on the board: the words area, its wiped and missed cells, the eraser paths."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...demonstration import Demonstration
from .board_geometry import BOARD_AREA, WordsArea
from .skill_figures import new_figure

__all__ = ["plot_board"]


def _shade(
    ax: Any, area: WordsArea, cells: NDArray[np.bool_], *, cmap: str, vmax: float, alpha: float
) -> None:
    """Colour the ``cells`` (ny, nx) of ``area``'s grid with ``cmap`` at 1 / ``vmax``."""
    ax.imshow(
        np.where(cells, 1.0, np.nan),
        extent=(area.x_min, area.x_max, area.y_min, area.y_max),
        origin="lower",
        cmap=cmap,
        vmin=0.0,
        vmax=vmax,
        alpha=alpha,
        aspect="auto",
    )


def plot_board(
    area: WordsArea,
    runs: Sequence[tuple[str, NDArray[np.float64], NDArray[np.bool_] | None]],
    *,
    title: str,
    mask: NDArray[np.bool_] | None = None,
    demo: Demonstration | None = None,
) -> Any:
    """The task-space path on the board: the words area, the wiped cells and the eraser paths.

    Args:
        area: the words area (dashed rectangle).
        runs: ``(label, xy (N, 2), touching (N,) or None)`` of each path to draw.
        title: the figure's title.
        mask: wiped cells of the area (ny, nx) to shade, e.g. :attr:`BoardRun.mask`.
        demo: the demonstration's path (grey), if given.
    """
    from matplotlib.patches import Rectangle

    fig = new_figure(7.0, 5.6)
    ax = fig.subplots()
    bx0, by0, bx1, by1 = BOARD_AREA
    ax.add_patch(Rectangle((bx0, by0), bx1 - bx0, by1 - by0, fill=False, ec="0.3", lw=1.5))
    if mask is not None:
        _shade(ax, area, mask, cmap="Blues", vmax=2.0, alpha=0.6)  # wiped: light blue
        missed = ~mask
        if missed.any():
            _shade(ax, area, missed, cmap="Reds", vmax=1.0, alpha=0.8)  # missed: red
    x0, y0, x1, y1 = area.rectangle
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec="k", ls="--", lw=1.2))
    if demo is not None:
        ax.plot(demo.column("x"), demo.column("y"), color="0.65", lw=1.0, label="demonstration")
    for i, (label, xy, touching) in enumerate(runs):
        pts = np.asarray(xy, dtype=float)
        if touching is not None:
            pts = np.where(np.asarray(touching)[:, None], pts, np.nan)
        ax.plot(pts[:, 0], pts[:, 1], color=f"C{i + 1}", lw=0.9, label=label)
    ax.set_xlim(-0.1, 0.7)
    ax.set_ylim(-0.1, 0.55)
    ax.set_aspect("equal")
    ax.set_xlabel("x on the board [m]")
    ax.set_ylabel("y on the board [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(title, fontsize=10)
    return fig
