"""Figures of a learned skill (matplotlib, Agg backend: no display needed).

:func:`plot_skill` draws one panel per dimension: the demonstration, the skill's reproduction and a
generalisation (discrete: a new goal half the demonstrated range above the old one; rhythmic: 1.5
times the amplitude), titled with the pattern and parameters in the paper's ``Pattern(alpha_z,
nfs)`` form and the verification result; an orientation adds one panel per quaternion component
(qw, qx, qy, qz). A skill learned from several recordings shades its spread
(:meth:`~toolbox.skill.Skill.band`), the orientation's too.
"""

from __future__ import annotations

import io
import os
from typing import Any

import numpy as np

from ._files import atomic_write
from .demonstration import Demonstration
from .skill import DimensionSkill, Skill
from .skill.orientation_skill import ORIENTATION_KEY, OrientationSkill

__all__ = ["default_generalization", "figure_bytes", "plot_skill", "save_figure"]


def default_generalization(skill: Skill, demo: Demonstration | None = None) -> dict[str, Any]:
    """The new situation the figure shows: keyword arguments of :meth:`Skill.generalize`.

    Discrete dimensions get a goal raised by half their demonstrated range (the range of
    ``demo`` if given, else of the reproduction); rhythmic ones an amplitude factor of 1.5, and
    so does a rhythmic orientation (key ``"q"``); a discrete orientation keeps its goal.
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
    if skill.orientation is not None and skill.orientation.pattern == "rhythmic":
        amps[ORIENTATION_KEY] = 1.5
    return {"goal": goals, "amplitude": amps}


def plot_skill(
    skill: Skill,
    demo: Demonstration | None = None,
    *,
    generalization: dict[str, Any] | None = None,
) -> Any:
    """Draw demonstration, reproduction and a generalisation of every dimension.

    A skill learned from several recordings also shows its spread (:meth:`Skill.band`, the mean
    plus or minus two standard deviations of the members) around the reproduction. A skill with
    an orientation gets one panel per quaternion component qw, qx, qy, qz after the dimensions',
    drawn alike; with orientation members (:attr:`OrientationSkill.members`) each shades the
    components of the orientation's band: the members' chordal mean rotation turned by minus and
    plus two per-axis standard deviations of their rotation vectors about it.

    Args:
        skill: the learned skill.
        demo: the demonstration it was learned from (drawn if given; dimensions matched by name).
        generalization: keyword arguments of :meth:`Skill.generalize` for the third curve;
            :func:`default_generalization` if ``None``.

    Returns:
        The :class:`matplotlib.figure.Figure` (one row per dimension, then per quaternion
        component).
    """
    from matplotlib.figure import Figure

    rep = skill.reproduce()
    asked = generalization or default_generalization(skill, demo)
    gen = skill.generalize(**asked)
    o = skill.orientation
    several = any(d.members for d in skill.dimensions) or (o is not None and bool(o.members))
    low, high = skill.band() if several else (rep, rep)
    rows = [(d.name, d.name, len(d.members), _title(d)) for d in skill.dimensions]
    if o is not None:
        rows += [
            (c, ORIENTATION_KEY, len(o.members), _title(o) if c == "qw" else f"{c}: orientation")
            for c in o.names
        ]
    fig = Figure(figsize=(8.0, 2.6 * len(rows)), layout="constrained")
    axes = fig.subplots(len(rows), 1, squeeze=False)[:, 0]
    for ax, (column, key, n_rec, title) in zip(axes, rows, strict=True):
        if demo is not None and column in demo.names:
            ax.plot(demo.t, demo.column(column), color="0.6", lw=2.5, label="demonstration")
        if n_rec:
            how = "mean +- 2 sd" if key != ORIENTATION_KEY else "mean rotation turned by -+ 2 sd"
            ax.fill_between(
                low.t,
                low.column(column),
                high.column(column),
                color="C0",
                alpha=0.2,
                lw=0,
                label=f"spread of {n_rec} recordings ({how})",
            )
        ax.plot(rep.t, rep.column(column), color="C0", lw=1.2, label="reproduction")
        ax.plot(
            gen.t,
            gen.column(column),
            color="C1",
            lw=1.2,
            ls="--",
            label=f"generalisation: {_asked(asked, key)}",
        )
        ax.set_title(title, fontsize=9)
        ax.set_ylabel(column)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("time t [s]")
    return fig


def _title(d: DimensionSkill | OrientationSkill) -> str:
    """A panel's title: the paper's ``Pattern(alpha_z, nfs)``, epsilon and the verification."""
    name = d.name if isinstance(d, DimensionSkill) else "qw: orientation (qw..qz)"
    mark = "verified" if d.verified else "NOT verified"
    period = f", period {d.period:.3g} s" if d.period is not None else ""
    return (
        f"{name}: {d.pattern.capitalize()}({d.alpha_z:.3g}, {d.nfs}){period}; "
        f"epsilon {d.cost:.3g}; r = {d.similarity:.4f}, {mark}"
    )


def _asked(generalization: dict[str, Any], name: str) -> str:
    """What :meth:`Skill.generalize` was asked for dimension ``name`` (``"q"``: orientation)."""
    parts = []
    for key, word in (("start", "start"), ("goal", "goal"), ("amplitude", "amplitude x")):
        value = (generalization.get(key) or {}).get(name)
        if value is None:
            continue
        if name == ORIENTATION_KEY and key != "amplitude":
            parts.append(f"new {word} orientation")
        else:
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
