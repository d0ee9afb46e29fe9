"""plot_skill: one labelled panel per dimension with demonstration, reproduction, generalisation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import toolbox as tb
from toolbox.dmp import DiscreteDMP, DiscreteQuaternionDMP, RhythmicDMP
from toolbox.exceptions import FileFormatError
from toolbox.plotting import default_generalization, plot_skill, save_figure
from toolbox.skill import DimensionSkill, Verification
from toolbox.skill.orientation_skill import OrientationSkill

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


def _turns(t: np.ndarray, tilts: tuple[float, ...]) -> list[np.ndarray]:
    """Quaternions (T, 4) of a 40 deg turn about z, each tilted as a whole about x [rad]."""
    s = t / t[-1]
    turn = Rotation.from_rotvec(np.outer(10 * s**3 - 15 * s**4 + 6 * s**5, [0.0, 0.0, 0.7]))
    return [(Rotation.from_rotvec([a, 0.0, 0.0]) * turn).as_quat(scalar_first=True) for a in tilts]


def _orientation_skill(members: int) -> tb.Skill:
    """x discrete with no members, and an orientation with ``members`` members (0: none)."""
    x = 0.1 + 0.3 * (10 * (T / 4) ** 3 - 15 * (T / 4) ** 4 + 6 * (T / 4) ** 5)
    ver = Verification((1.0,), (1.0,), 0.01, True, ("discrete",), True, "discrete")
    dim = DimensionSkill("x", DiscreteDMP(10.0, 30).fit(T, x), cost=1.25, verification=ver)
    recordings = _turns(T, (-0.1, 0.0, 0.1)[:members])
    mean = DiscreteQuaternionDMP(10.0, 15).fit(T, _turns(T, (0.0,))[0])
    fits = tuple(DiscreteQuaternionDMP(10.0, 15).fit(T, q) for q in recordings)
    o = OrientationSkill(mean, cost=0.5, verification=ver, members=fits)
    return tb.Skill((dim,), T, orientation=o)


def test_the_orientation_band_is_drawn_per_quaternion_component() -> None:
    skill = _orientation_skill(3)  # tilted by -+ 0.1 rad: the spread is about x
    axes = plot_skill(skill).get_axes()
    assert [ax.get_ylabel() for ax in axes] == ["x", "qw", "qx", "qy", "qz"]
    assert axes[1].get_title().startswith("qw: orientation (qw..qz): Discrete(10, 15)")
    assert len(axes[0].collections) == 0  # x has no members: no band
    low, high = skill.band()
    for ax, name in zip(axes[1:], ("qw", "qx", "qy", "qz"), strict=True):
        (band,) = ax.collections
        assert band.get_label() == "spread of 3 recordings (mean rotation turned by -+ 2 sd)"
        assert band.get_label() in ax.get_legend_handles_labels()[1]
        y = band.get_paths()[0].vertices[:, 1]  # the polygon: lower and upper bound
        lo, hi = low.column(name), high.column(name)
        assert abs(y.min() - min(lo.min(), hi.min())) < 1e-12
        assert abs(y.max() - max(lo.max(), hi.max())) < 1e-12
        assert len(ax.get_lines()) == 2  # reproduction, generalisation (no demonstration given)
    # the tilts about x open the band in qx: 2 sd of +-0.1 rad, as 2 sin(angle / 2) in qx
    width_qx = np.abs(high.column("qx") - low.column("qx"))
    assert 0.15 < float(np.median(width_qx)) < 0.25, np.median(width_qx)


def test_a_skill_without_members_draws_no_band_and_an_orientation_alone_plots() -> None:
    skill = _orientation_skill(0)
    axes = plot_skill(skill).get_axes()
    assert len(axes) == 5 and all(len(ax.collections) == 0 for ax in axes)
    q = skill.orientation
    assert q is not None
    alone = tb.Skill((), T, orientation=q)
    demo = tb.Demonstration(T, alone.reproduce().Y, ("qw", "qx", "qy", "qz"))
    axes = plot_skill(alone, demo).get_axes()
    assert [ax.get_ylabel() for ax in axes] == ["qw", "qx", "qy", "qz"]
    assert all(len(ax.collections) == 0 and len(ax.get_lines()) == 3 for ax in axes)
    assert "generalisation: as demonstrated" in axes[0].get_legend_handles_labels()[1]
