"""Figures of a learned skill (matplotlib, Agg backend: no display needed).

:func:`plot_skill` draws one panel per dimension: the demonstration, the skill's reproduction and a
generalisation (discrete: a new goal half the demonstrated range above the old one; rhythmic: 1.5
times the amplitude), titled with the pattern and parameters in the paper's ``Pattern(alpha_z,
nfs)`` form and the verification result.
"""

from __future__ import annotations

import io
import os
from typing import Any

import numpy as np

from ._files import atomic_write
from .demonstration import Demonstration
from .skill import Skill

__all__ = ["default_generalization", "figure_bytes", "plot_skill", "save_figure"]


def default_generalization(skill: Skill, demo: Demonstration | None = None) -> dict[str, Any]:
    """The new situation the figure shows: keyword arguments of :meth:`Skill.generalize`.

    Discrete dimensions get a goal raised by half their demonstrated range (the range of
    ``demo`` if given, else of the reproduction); rhythmic ones an amplitude factor of 1.5.
    """
    ref = demo if demo is not None else skill.reproduce()
    goals: dict[str, float] = {}
    amps: dict[str, float] = {}
    for d in skill.dimensions:
        if d.pattern == "discrete":
            span = float(np.ptp(ref.column(d.name))) if d.name in ref.names else 0.0
            goals[d.name] = d.goal + 0.5 * (span if span > 0 else 1.0)
        else:
            amps[d.name] = 1.5
    return {"goal": goals, "amplitude": amps}


def plot_skill(
    skill: Skill,
    demo: Demonstration | None = None,
    *,
    generalization: dict[str, Any] | None = None,
) -> Any:
    """Draw demonstration, reproduction and a generalisation of every dimension.

    A skill learned from several recordings also shows its spread (:meth:`Skill.band`, the mean
    plus or minus two standard deviations of the members) around the reproduction.

    Args:
        skill: the learned skill.
        demo: the demonstration it was learned from (drawn if given; dimensions matched by name).
        generalization: keyword arguments of :meth:`Skill.generalize` for the third curve;
            :func:`default_generalization` if ``None``.

    Returns:
        The :class:`matplotlib.figure.Figure` (one row per dimension).
    """
    from matplotlib.figure import Figure

    rep = skill.reproduce()
    asked = generalization or default_generalization(skill, demo)
    gen = skill.generalize(**asked)
    several = any(d.members for d in skill.dimensions)
    low, high = skill.band() if several else (rep, rep)
    n = len(skill.dimensions)
    fig = Figure(figsize=(8.0, 2.6 * n), layout="constrained")
    axes = fig.subplots(n, 1, squeeze=False)[:, 0]
    for ax, d in zip(axes, skill.dimensions, strict=True):
        if demo is not None and d.name in demo.names:
            ax.plot(demo.t, demo.column(d.name), color="0.6", lw=2.5, label="demonstration")
        if d.members:
            n_rec = len(d.members)
            ax.fill_between(
                low.t,
                low.column(d.name),
                high.column(d.name),
                color="C0",
                alpha=0.2,
                lw=0,
                label=f"spread of {n_rec} recordings (mean +- 2 sd)",
            )
        ax.plot(rep.t, rep.column(d.name), color="C0", lw=1.2, label="reproduction")
        ax.plot(
            gen.t,
            gen.column(d.name),
            color="C1",
            lw=1.2,
            ls="--",
            label=f"generalisation: {_asked(asked, d.name)}",
        )
        mark = "verified" if d.verified else "NOT verified"
        period = f", period {d.period:.3g} s" if d.period is not None else ""
        ax.set_title(
            f"{d.name}: {d.pattern.capitalize()}({d.alpha_z:.3g}, {d.nfs}){period}; "
            f"epsilon {d.cost:.3g}; r = {d.similarity:.4f}, {mark}",
            fontsize=9,
        )
        ax.set_ylabel(d.name)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("time t [s]")
    return fig


def _asked(generalization: dict[str, Any], name: str) -> str:
    """What :meth:`Skill.generalize` was asked for dimension ``name``, in words."""
    parts = []
    for key, word in (("start", "start"), ("goal", "goal"), ("amplitude", "amplitude x")):
        value = (generalization.get(key) or {}).get(name)
        if value is not None:
            parts.append(f"{word} {value:.3g}" if word != "amplitude x" else f"{word}{value:.3g}")
    if generalization.get("duration") is not None:
        parts.append(f"duration {generalization['duration']:.3g} s")
    return ", ".join(parts) if parts else "as demonstrated"


def figure_bytes(fig: Any, fmt: str = "png", *, dpi: int = 120) -> bytes:
    """Render ``fig`` in memory as ``fmt`` (``"png"``, ``"pdf"``, ``"svg"``)."""
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=dpi)
    return buf.getvalue()


def save_figure(fig: Any, path: str | os.PathLike[str], *, dpi: int = 120) -> None:
    """Render ``fig`` in memory, then write it to ``path`` atomically (format from the suffix).

    Raises:
        FileFormatError: the folder does not exist or cannot be written.
        ValueError: matplotlib does not know the file suffix.
    """
    name = os.fspath(path)
    fmt = name.rsplit(".", 1)[-1].lower() if "." in name else "png"
    data = figure_bytes(fig, fmt, dpi=dpi)
    with atomic_write(path, "wb") as fh:
        fh.write(data)
