"""Figures of the experiments' reports (matplotlib, no display needed)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..demonstration import Demonstration
from ..skill import Skill
from .wiping import WordsArea

__all__ = ["plot_board", "plot_convergence", "plot_learning", "plot_stack"]

BOARD = (0.0, 0.0, 0.6, 0.45)


def _figure(width: float, height: float) -> Any:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def plot_learning(
    skill: Skill,
    demo: Demonstration,
    generalized: Demonstration,
    *,
    title: str,
    extra: tuple[str, Demonstration] | None = None,
) -> Any:
    """Demonstration, reproduction and generalisation of every dimension over time.

    Args:
        skill: the learned skill.
        demo: its demonstration.
        generalized: the generalised path.
        title: the figure's title.
        extra: optionally ``(label, path)`` of one more path to draw, dotted (e.g. the desired
            path beside a wrong-pattern generalisation).
    """
    rep = skill.reproduce()
    n = len(skill.dimensions)
    fig = _figure(8.0, 2.4 * n + 0.4)
    axes = fig.subplots(n, 1, squeeze=False)[:, 0]
    for ax, d in zip(axes, skill.dimensions, strict=True):
        ax.plot(demo.t, demo.column(d.name), color="0.6", lw=2.5, label="demonstration")
        ax.plot(rep.t, rep.column(d.name), color="C0", lw=1.2, label="reproduction")
        ax.plot(generalized.t, generalized.column(d.name), "C1--", lw=1.2, label="generalisation")
        if extra is not None:
            ax.plot(extra[1].t, extra[1].column(d.name), "C3:", lw=1.4, label=extra[0])
        ax.set_title(
            f"{d.name}: {d.pattern.capitalize()}({d.alpha_z:.3g}, {d.nfs}), "
            f"epsilon {d.cost:.3g}, {'verified' if d.verified else 'NOT verified'}",
            fontsize=9,
        )
        ax.set_ylabel(f"{d.name} [m]")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    axes[0].legend(loc="best", fontsize=7)
    fig.suptitle(title, fontsize=10)
    return fig


def plot_convergence(skills: Mapping[str, Skill], *, title: str) -> Any:
    """Best epsilon so far against the evaluations of the Bayesian search, per dimension.

    Args:
        skills: label -> skill; every dimension's BO history is drawn (log scale).
        title: the figure's title.
    """
    fig = _figure(8.0, 3.6)
    ax = fig.subplots()
    many = sum(len(s.dimensions) for s in skills.values()) > 8
    seen: set[str] = set()
    for label, skill in skills.items():
        for d in skill.dimensions:
            h = np.asarray(d.history)
            if h.shape[0] == 0:
                continue
            eps = np.where(np.isfinite(h[:, 2]), h[:, 2], np.nan)
            best = np.fmin.accumulate(eps)
            x = np.arange(1, best.size + 1)
            if many:  # one colour per pattern, one legend entry per pattern
                name = d.pattern if d.pattern not in seen else None
                seen.add(d.pattern)
                color = "C0" if d.pattern == "discrete" else "C1"
                ax.plot(x, best, lw=0.9, color=color, alpha=0.8, label=name)
            else:
                ax.plot(x, best, lw=1.0, label=f"{label} {d.name} ({d.pattern})")
    ax.set_yscale("log")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("best epsilon so far")
    ax.grid(alpha=0.3, which="both")
    if ax.lines:
        ax.legend(fontsize=7, ncol=2)
    ax.set_title(title, fontsize=10)
    return fig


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

    fig = _figure(7.0, 5.6)
    ax = fig.subplots()
    ax.add_patch(Rectangle(BOARD[:2], BOARD[2], BOARD[3], fill=False, ec="0.3", lw=1.5))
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
    fig = _figure(10.0, 4.2)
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
