"""The experiments' skills from several demonstrations: the criterion, the table, a refused vote."""

from __future__ import annotations

import numpy as np
import pytest

from toolbox.experiments.exceptions import ExperimentError
from toolbox.experiments.shared.board_geometry import MODES
from toolbox.experiments.shared.demonstrations import whiteboard_demonstration
from toolbox.experiments.shared.several import (
    learn_several,
    plot_several,
    several_criterion,
    several_markdown,
)


def test_whiteboard_mode1_skill_from_five_is_closer_to_the_mean_than_the_recordings() -> None:
    """The success criterion on the five mode-1 recordings (budget 6: a small search)."""
    demos = {i + 1: whiteboard_demonstration(1, i) for i in range(5)}
    o = learn_several(1, demos, budget=6, seed=0, expected=MODES[1])
    assert o.skill is not None and o.aligned is not None and not o.refused
    assert [(r["dimension"], r["pattern"]) for r in o.rows] == [
        ("x", "discrete"),  # moves across the board
        ("y", "rhythmic"),  # wipes
    ]
    assert [r["votes"] for r in o.rows] == [
        "discrete, " * 4 + "discrete",
        "rhythmic, " * 4 + "rhythmic",
    ]
    # the table's numbers, recomputed here from the aligned recordings [mm]
    Y, rep = o.aligned.Y, o.skill.reproduce().Y
    assert rep.shape == Y.shape[1:]
    to_mean = 1e3 * np.sqrt(np.mean((rep - Y.mean(axis=0)) ** 2, axis=0))
    pairs = [np.sqrt(np.mean((Y[i] - Y[j]) ** 2, axis=0)) for i in range(5) for j in range(i)]
    between = 1e3 * np.mean(pairs, axis=0)
    for j, r in enumerate(o.rows):
        assert r["rms to mean [mm]"] == pytest.approx(to_mean[j], rel=1e-9)
        assert r["rms between [mm]"] == pytest.approx(between[j], rel=1e-9)
    assert np.all(to_mean < between), (to_mean, between)  # the criterion
    assert o.closer and all(r["closer"] for r in o.rows)
    assert to_mean[0] < 0.1 * between[0]  # the discrete reach: within a tenth of the spread
    assert between[0] > 10.0 and between[1] > 10.0  # the recordings differ by centimetres
    table = several_markdown([o])
    assert "| 1 | x | Discrete (5/5) |" in table and "| 1 | y | Rhythmic (5/5) |" in table
    assert several_criterion(o, "mode 1")["met"] is True
    fig = plot_several(o)  # one panel per dimension, the band shaded
    assert len(fig.axes) == 2 and all(ax.collections for ax in fig.axes)
    assert "mean of the 5 aligned recordings" in [ln.get_label() for ln in fig.axes[0].get_lines()]
    low, high = o.skill.band()  # the spread is kept: the band has a width of centimetres
    assert np.all(high.Y >= low.Y) and np.all((high.Y - low.Y).mean(axis=0) > 0.01)


def test_an_even_pattern_vote_is_reported_not_learned() -> None:
    """A mode-1 and a mode-2 recording disagree on both dimensions: no skill, the reason kept."""
    demos = {1: whiteboard_demonstration(1, 0), 2: whiteboard_demonstration(2, 0)}
    o = learn_several(1, demos, budget=5, seed=0, expected=MODES[1])
    assert o.skill is None and not o.closer and o.rows == ()
    assert "disagree evenly" in o.refused and "patterns=" in o.refused
    assert "refused: " in several_markdown([o])
    row = several_criterion(o, "mode 1")
    assert row["met"] is False and row["measured"].startswith("refused")
    with pytest.raises(ExperimentError, match="refused"):
        plot_several(o)
