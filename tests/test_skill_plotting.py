"""plot_skill: one labelled panel per dimension with demonstration, reproduction, generalisation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import toolbox as tb
from toolbox.dmp import DiscreteDMP, RhythmicDMP
from toolbox.exceptions import FileFormatError
from toolbox.plotting import default_generalization, plot_skill, save_figure
from toolbox.skill import DimensionSkill, Verification

T = np.linspace(0.0, 4.0, 201)


@pytest.fixture(scope="module")
def skill_and_demo() -> tuple[tb.Skill, tb.Demonstration]:
    x = 0.1 + 0.3 * (10 * (T / 4) ** 3 - 15 * (T / 4) ** 4 + 6 * (T / 4) ** 5)
    y = 0.05 * np.sin(2 * np.pi * T / 0.8)
    dims = []
    for name, dmp in (
        ("x", DiscreteDMP(10.0, 30).fit(T, x)),
        ("y", RhythmicDMP(10.0, 20).fit(T, y)),
    ):
        ver = Verification((1.0,), (1.0,), 0.01, True, (dmp.pattern,), True, dmp.pattern)
        dims.append(DimensionSkill(name, dmp, cost=1.25, verification=ver))
    return tb.Skill(tuple(dims), T), tb.Demonstration(T, np.column_stack([x, y]), ("x", "y"))


def test_panels_are_labelled(skill_and_demo: tuple[tb.Skill, tb.Demonstration]) -> None:
    skill, demo = skill_and_demo
    fig = plot_skill(skill, demo)
    axes = fig.get_axes()
    assert len(axes) == 2
    assert axes[0].get_title().startswith("x: Discrete(10, 30)")
    assert "Rhythmic(10, 20), period 0.8 s" in axes[1].get_title()
    assert all("verified" in ax.get_title() for ax in axes)
    assert [len(ax.get_lines()) for ax in axes] == [3, 3]  # demo, reproduction, generalisation
    gen = axes[0].get_lines()[2].get_ydata()
    assert abs(gen[-1] - (skill["x"].goal + 0.5 * np.ptp(demo.column("x")))) < 0.01


def test_default_generalization(skill_and_demo: tuple[tb.Skill, tb.Demonstration]) -> None:
    skill, demo = skill_and_demo
    g = default_generalization(skill, demo)
    assert g["amplitude"] == {"y": 1.5}
    assert g["goal"]["x"] == pytest.approx(skill["x"].goal + 0.5 * np.ptp(demo.column("x")))


def test_save_figure_atomic(
    skill_and_demo: tuple[tb.Skill, tb.Demonstration], tmp_path: Path
) -> None:
    skill, _ = skill_and_demo
    fig = plot_skill(skill)
    save_figure(fig, tmp_path / "f.svg")
    assert (tmp_path / "f.svg").read_text().lstrip().startswith("<?xml")
    with pytest.raises(FileFormatError):
        save_figure(fig, tmp_path / "missing" / "f.png")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.svg"]
