r"""One skill from several demonstrations in an experiment: learned, measured, tabulated, drawn.

Beside the paper's per-demonstration tables, the whiteboard and stacking experiments learn one
skill from all the recordings of a task (:func:`toolbox.learn` given a list: pattern by majority
vote, recordings aligned, joint fit, the spread kept as member DMPs). Its success criterion: per
dimension, the reproduction is closer to the mean recording than the recordings are to each other,

.. math::

    \mathrm{RMS}(\hat y, \bar y) < \frac{2}{N(N-1)} \sum_{i<j} \mathrm{RMS}(y_i, y_j),

with :math:`y_i` the preprocessed recordings aligned on the skill's time base (time normalisation
for a discrete dimension, phase alignment for a rhythmic one, as the learning aligns them),
:math:`\bar y` their mean and :math:`\hat y` the skill's reproduction.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...demonstration import Demonstration
from ...exceptions import PatternAmbiguityWarning, PatternVoteError
from ...learning import learn
from ...learning.alignment import Aligned, align_demonstrations
from ...learning.preprocessing import Preprocessing, preprocess
from ...skill import Skill
from ..exceptions import ExperimentError
from .report_folder import Report

__all__ = [
    "SeveralOutcome",
    "learn_several",
    "plot_several",
    "several_criterion",
    "several_markdown",
    "several_note",
]


@dataclass(frozen=True, eq=False)
class SeveralOutcome:
    """One skill learned from several demonstrations of one task, and how close it came.

    Attributes:
        group: the mode (whiteboard) or 0 (stacking).
        numbers: the demonstrations' numbers (from 1), in the order learned.
        skill: the skill, or ``None`` if the recordings were refused (``refused`` says why).
        aligned: the preprocessed recordings on the skill's time base, ``None`` if refused.
        rows: one per dimension (see :func:`learn_several`).
        warnings: the pattern-vote warnings raised while learning (a recording outvoted).
        refused: why no skill was learned (an even pattern vote), else ``""``.
    """

    group: int
    numbers: tuple[int, ...]
    skill: Skill | None
    aligned: Aligned | None
    rows: tuple[dict[str, Any], ...]
    warnings: tuple[str, ...] = ()
    refused: str = ""

    @property
    def closer(self) -> bool:
        """Every dimension's reproduction nearer the mean recording than recordings each other."""
        return self.skill is not None and all(r["closer"] for r in self.rows)

    @property
    def mean_recording(self) -> Demonstration | None:
        """The mean of the aligned recordings, shape (T, D) [m], ``None`` if refused."""
        return None if self.aligned is None else self.aligned.mean


def learn_several(
    group: int,
    demos: Mapping[int, Demonstration],
    *,
    budget: int,
    seed: int,
    expected: Mapping[str, str],
) -> SeveralOutcome:
    """Learn one skill from ``demos`` and measure it against the recordings' spread.

    Args:
        group: the mode (whiteboard) or 0 (stacking), copied into the rows.
        demos: demonstration number -> recording (at least two; the same column names).
        budget: evaluations of the Bayesian search per dimension.
        seed: the search's seed.
        expected: dimension name -> the demonstrated pattern.

    Returns:
        The :class:`SeveralOutcome`; its rows have the keys ``mode, dimension, recordings,
        expected, pattern, votes, alpha_z, nfs, epsilon, verified, rms to mean [mm],
        rms between [mm], rms to mean after the first period [mm], closer``: ``votes`` is each
        recording's pattern call, ``rms to mean`` the reproduction's RMS distance to the mean
        aligned recording, ``rms between`` the mean RMS distance between two aligned recordings,
        ``closer`` the criterion; the RMS after the first period (rhythmic dimensions only, else
        ``None``) leaves out the ramp-in from rest, which a rhythmic DMP (one amplitude from the
        start) does not model.
    """
    numbers = tuple(sorted(demos))
    recordings = [demos[n] for n in numbers]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PatternAmbiguityWarning)
        try:
            skill = learn(recordings, budget=budget, seed=seed, n_jobs=1)
        except PatternVoteError as exc:
            return SeveralOutcome(group, numbers, None, None, (), refused=str(exc))
    said = tuple(str(w.message) for w in caught if issubclass(w.category, PatternAmbiguityWarning))
    for w in caught:  # pass every other warning on unchanged
        if not issubclass(w.category, PatternAmbiguityWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    prepared = [preprocess(d, Preprocessing())[0] for d in recordings]
    aligned = align_demonstrations(prepared, {d.name: d.pattern for d in skill.dimensions})
    rep = skill.reproduce()
    Y = aligned.Y
    n = len(Y)
    rows = []
    for j, d in enumerate(skill.dimensions):
        mine = rep.column(d.name)
        T = min(len(mine), Y.shape[1])  # the same time base; guard a one-sample difference
        mean = Y[:, :T, j].mean(axis=0)
        to_mean = float(np.sqrt(np.mean((mine[:T] - mean) ** 2)))
        pairs = [
            float(np.sqrt(np.mean((Y[a, :T, j] - Y[b, :T, j]) ** 2)))
            for a in range(n)
            for b in range(a)
        ]
        between = float(np.mean(pairs))
        periods = aligned.periods[j]
        steady = None
        if d.pattern == "rhythmic" and periods:
            late = aligned.t[:T] >= aligned.t[0] + float(np.mean(periods))  # past the ramp-in
            steady = 1e3 * float(np.sqrt(np.mean((mine[:T][late] - mean[late]) ** 2)))
        rows.append(
            {
                "mode": group,
                "dimension": d.name,
                "recordings": n,
                "expected": expected.get(d.name, ""),
                "pattern": d.pattern,
                "votes": ", ".join(d.votes),
                "alpha_z": round(float(d.alpha_z), 4),
                "nfs": int(d.nfs),
                "epsilon": float(d.cost),
                "verified": bool(d.verified),
                "rms to mean [mm]": 1e3 * to_mean,
                "rms between [mm]": 1e3 * between,
                "rms to mean after the first period [mm]": steady,
                "closer": to_mean < between,
            }
        )
    return SeveralOutcome(group, numbers, skill, aligned, tuple(rows), said)


def _votes_cell(row: Mapping[str, Any]) -> str:
    calls = [c.strip() for c in str(row["votes"]).split(",") if c.strip()]
    agree = sum(1 for c in calls if c == row["pattern"])
    return f"{agree}/{len(calls)}"


def _mm(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f}"


def several_markdown(
    outcomes: Sequence[SeveralOutcome],
    group_title: str = "Mode",
    labels: Mapping[int, str] | None = None,
) -> str:
    """The several-demonstration table: per group and dimension, the voted pattern and the fit.

    Args:
        outcomes: one per group (mode, or the one stacking skill).
        group_title: the first column's title (``"Mode"``, ``"Skill"``).
        labels: group -> what the first column says; default the group's number.

    Returns:
        A Markdown table; a group whose recordings were refused gets one line saying why.
    """
    lines = [
        f"| {group_title} | dimension | pattern (votes) | alpha_z | nfs | epsilon | verified "
        "| RMS to mean recording [mm] | mean RMS between recordings [mm] | closer "
        "| RMS to mean after the first period [mm] |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for o in outcomes:
        label = (labels or {}).get(o.group, str(o.group))
        if o.skill is None:
            lines.append(f"| {label} | - | refused: {o.refused} | | | | | | | | |")
            continue
        for r in o.rows:
            wrong = "" if not r["expected"] or r["pattern"] == r["expected"] else " **(wrong)**"
            lines.append(
                f"| {label} | {r['dimension']} | {r['pattern'].capitalize()}{wrong} "
                f"({_votes_cell(r)}) | {r['alpha_z']:.2f} | {r['nfs']} | {r['epsilon']:.4g} | "
                f"{'yes' if r['verified'] else 'no'} | {r['rms to mean [mm]']:.2f} | "
                f"{r['rms between [mm]']:.2f} | {'yes' if r['closer'] else '**no**'} | "
                f"{_mm(r['rms to mean after the first period [mm]'])} |"
            )
    return "\n".join(lines)


def several_criterion(outcome: SeveralOutcome, what: str) -> dict[str, Any]:
    """The success-criteria row of one several-demonstration skill (``what``: whose skill)."""
    if outcome.skill is None:
        measured = f"refused: {outcome.refused[:60]}"
    else:
        measured = ", ".join(
            f"{r['dimension']} {r['rms to mean [mm]']:.1f} vs {r['rms between [mm]']:.1f} mm"
            for r in outcome.rows
        )
    return {
        "criterion": f"{what}: one skill from {len(outcome.numbers)} demonstrations, its "
        "reproduction closer to the mean recording than the recordings to each other (RMS)",
        "measured": measured,
        "required": "every dimension: RMS to mean < mean RMS between recordings",
        "met": outcome.closer,
    }


def several_note(outcomes: Sequence[SeveralOutcome]) -> str:
    """A sentence on the dimensions that miss the criterion, with the likely cause; else ``""``."""
    missed = [(o.group, r) for o in outcomes for r in o.rows if not r["closer"]]
    if not missed:
        return ""
    parts = []
    for group, r in missed:
        after = r["rms to mean after the first period [mm]"]
        tail = "" if after is None else f", {after:.1f} mm after the first period"
        parts.append(
            f"{group} {r['dimension']} ({r['rms to mean [mm]']:.1f} mm against "
            f"{r['rms between [mm]']:.1f} mm{tail})"
        )
    rhythmic = any(r["pattern"] == "rhythmic" for _, r in missed)
    why = (
        " A rhythmic DMP oscillates with one amplitude from the start, while the recordings "
        "ramp in from rest: most of the distance is in the first period."
        if rhythmic
        else ""
    )
    return "**Criterion missed by** " + "; ".join(parts) + "." + why


def plot_several(outcome: SeveralOutcome) -> Any:
    """The skill from several demonstrations (:func:`toolbox.plotting.plot_skill`, with its band).

    Drawn against the mean of the aligned recordings (grey, so labelled), the reproduction, the
    band (mean plus or minus two standard deviations of the members) and a generalisation.

    Raises:
        ExperimentError: the outcome has no skill (its recordings were refused).
    """
    from ...plotting import plot_skill

    if outcome.skill is None:
        raise ExperimentError(f"no skill to draw, the recordings were refused: {outcome.refused}")
    fig = plot_skill(outcome.skill, outcome.mean_recording)
    for ax in fig.axes:
        for line in ax.get_lines():
            if line.get_label() == "demonstration":
                line.set_label(f"mean of the {len(outcome.numbers)} aligned recordings")
        ax.legend(loc="best", fontsize=8)
    return fig


def write_several_criteria(report: Report, rows: Sequence[Mapping[str, Any]]) -> bool:
    """The criterion of the skills from several demonstrations: a table and a verdict line.

    Kept apart from the experiment's success criteria (the paper's), which it does not change.

    Args:
        report: the report page.
        rows: :func:`several_criterion` rows.

    Returns:
        Whether every row's criterion is met.
    """
    met = bool(rows) and all(bool(r["met"]) for r in rows)
    report.table(
        "several_criteria",
        [{k: r[k] for k in ("criterion", "measured", "required", "met")} for r in rows],
        caption="the criterion of the skills from several demonstrations",
    )
    report.text(
        "**Every skill from several demonstrations is closer to its mean recording than the "
        "recordings are to each other.**"
        if met
        else "**Not every skill from several demonstrations is closer to its mean recording "
        "than the recordings are to each other** (see the table)."
    )
    return met
