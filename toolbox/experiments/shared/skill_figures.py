"""Figures of learned skills for the experiments' reports: signals over time, the search's progress.

Matplotlib figures made without a display (:class:`matplotlib.figure.Figure`, no pyplot state).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ...demonstration import Demonstration
from ...skill import Skill

__all__ = ["CONVERGENCE_TITLE", "new_figure", "plot_convergence", "plot_learning"]

#: the title of the search's progress figure
CONVERGENCE_TITLE = "Bayesian optimisation of (alpha_z, nfs) per dimension: the best cost so far"


def new_figure(width: float, height: float) -> Any:
    """A constrained-layout figure of ``width`` x ``height`` [inch], no display needed."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def plot_learning(
    skill: Skill,
    demo: Demonstration,
    generalized: Demonstration,
    *,
    title: str,
    asked: Mapping[str, str] | None = None,
    extra: tuple[str, Demonstration] | None = None,
) -> Any:
    """Demonstration, reproduction and generalisation of every dimension over time.

    Args:
        skill: the learned skill.
        demo: its demonstration.
        generalized: the generalised path.
        title: the figure's title.
        asked: per dimension, what the generalisation was asked for, in words (e.g.
            ``"start 0.22 m, goal 0.52 m"``); shown in each panel's legend.
        extra: optionally ``(label, path)`` of one more path to draw, dotted (e.g. the desired
            path beside a wrong-pattern generalisation).
    """
    rep = skill.reproduce()
    n = len(skill.dimensions)
    fig = new_figure(8.0, 2.4 * n + 0.4)
    axes = fig.subplots(n, 1, squeeze=False)[:, 0]
    for ax, d in zip(axes, skill.dimensions, strict=True):
        ax.plot(demo.t, demo.column(d.name), color="0.6", lw=2.5, label="demonstration")
        ax.plot(rep.t, rep.column(d.name), color="C0", lw=1.2, label="reproduction")
        wish = (asked or {}).get(d.name)
        ax.plot(
            generalized.t,
            generalized.column(d.name),
            "C1--",
            lw=1.2,
            label=f"generalisation: {wish}" if wish else "generalisation",
        )
        if extra is not None:
            ax.plot(extra[1].t, extra[1].column(d.name), "C3:", lw=1.4, label=extra[0])
        ax.set_title(
            f"{d.name}: {d.pattern}, alpha_z = {d.alpha_z:.3g}, nfs = {d.nfs}, "
            f"epsilon = {d.cost:.3g} (Eq. 9); {'verified' if d.verified else 'NOT verified'}",
            fontsize=9,
        )
        ax.set_ylabel(f"{d.name} [m]")
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=7)
    axes[-1].set_xlabel("time t [s]")
    fig.suptitle(title, fontsize=10)
    return fig


def plot_convergence(skills: Mapping[str, Skill], *, title: str) -> Any:
    """Best epsilon so far against the evaluations of the Bayesian search, per dimension.

    Args:
        skills: label -> skill; every dimension's BO history is drawn (log scale).
        title: the figure's title.
    """
    fig = new_figure(8.0, 3.6)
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
    ax.set_xlabel("evaluations of the Bayesian search (alpha_z, nfs)")
    ax.set_ylabel("best epsilon so far (Eq. 9, log scale)")
    ax.grid(alpha=0.3, which="both")
    if ax.lines:
        ax.legend(fontsize=7, ncol=2)
    ax.set_title(title, fontsize=10)
    return fig
