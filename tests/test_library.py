"""SkillLibrary: a folder of skills; recognition of a new demonstration by Eq. 13."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import toolbox as tb
from toolbox.datasets import whiteboard_demo
from toolbox.dmp import DiscreteDMP, RhythmicDMP
from toolbox.exceptions import InvalidParameterError, SkillFileError
from toolbox.learning import Preprocessing, preprocess
from toolbox.skill import DimensionSkill, Verification

#: SkillMatch compares weights, and the forcing target of a slow discrete motion is tau^2 times the
#: acceleration: camera noise dominates it unless the cutoff is low. 1 Hz, spline to 100 Hz (speed).
FAST = Preprocessing(cutoff_hz=1.0, rate_hz=100.0)


def lift_demo(seed: int, scale: float = 1.0) -> tb.Demonstration:
    """x reaches over, y lifts and places higher: both discrete, 10 s at 30 Hz."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 10.0 + 1e-9, 1 / 30)
    s = t / 10
    x = scale * 0.3 * (10 * s**3 - 15 * s**4 + 6 * s**5)
    y = scale * (0.2 * np.sin(np.pi * s) ** 2 + 0.05 * s)
    return tb.Demonstration(
        t, np.column_stack([x, y]) + rng.normal(0, 0.001, (t.size, 2)), ("x", "y")
    )


def fixed_skill(demo: tb.Demonstration, patterns: dict[str, str]) -> tb.Skill:
    """A skill with fixed (alpha_z, nfs) = (10, 40): fast and deterministic."""
    data = preprocess(demo, FAST)[0]
    dims = []
    for name in data.names:
        y = data.column(name)
        cls = DiscreteDMP if patterns[name] == "discrete" else RhythmicDMP
        dmp = cls(alpha_z=10.0, nfs=40).fit(data.t, y)
        ver = Verification((1.0,), (1.0,), 0.01, True, (patterns[name],), True, patterns[name])
        dims.append(DimensionSkill(name, dmp, cost=0.0, verification=ver))
    return tb.Skill(tuple(dims), data.t, preprocessing=FAST.to_dict())


@pytest.fixture(scope="module")
def skills() -> dict[str, tb.Skill]:
    return {
        "wipe-mode1": fixed_skill(whiteboard_demo(1, 0), {"x": "discrete", "y": "rhythmic"}),
        "wipe-mode2": fixed_skill(whiteboard_demo(2, 0), {"x": "rhythmic", "y": "discrete"}),
        "lift": fixed_skill(lift_demo(0), {"x": "discrete", "y": "discrete"}),
    }


@pytest.fixture
def library(tmp_path: Path, skills: dict[str, tb.Skill]) -> tb.SkillLibrary:
    lib = tb.SkillLibrary(tmp_path / "lib")
    for name, skill in skills.items():
        lib.add(name, skill)
    return lib


def test_add_get_list(library: tb.SkillLibrary, skills: dict[str, tb.Skill]) -> None:
    assert library.list() == ["lift", "wipe-mode1", "wipe-mode2"]
    assert len(library) == 3 and "lift" in library and "nope" not in library
    got = library.get("wipe-mode1")
    np.testing.assert_array_equal(got["y"].weights, skills["wipe-mode1"]["y"].weights)
    assert (library.folder / "lift.json").is_file()


def test_add_refuses_to_overwrite(library: tb.SkillLibrary, skills: dict[str, tb.Skill]) -> None:
    with pytest.raises(InvalidParameterError, match="overwrite"):
        library.add("lift", skills["wipe-mode1"])
    library.add("lift", skills["wipe-mode1"], overwrite=True)
    assert library.get("lift")["y"].pattern == "rhythmic"


@pytest.mark.parametrize("name", ["", ".hidden", "a/b", "../up", "x" * 101, "sp ace", 3])
def test_bad_names(library: tb.SkillLibrary, skills: dict[str, tb.Skill], name: object) -> None:
    with pytest.raises(InvalidParameterError, match="not accepted"):
        library.add(name, skills["lift"])  # type: ignore[arg-type]


def test_get_unknown_lists_stored(library: tb.SkillLibrary) -> None:
    with pytest.raises(InvalidParameterError, match=r"\['lift', 'wipe-mode1', 'wipe-mode2'\]"):
        library.get("stack")


def test_damaged_file_is_an_error(library: tb.SkillLibrary) -> None:
    (library.folder / "lift.json").write_text('{"schema_version": 1')
    with pytest.raises(SkillFileError):
        library.get("lift")


def test_folder_that_is_a_file(tmp_path: Path) -> None:
    (tmp_path / "f").write_text("x")
    with pytest.raises(SkillFileError, match="not a folder"):
        tb.SkillLibrary(tmp_path / "f")


@pytest.mark.parametrize(
    ("demo", "expected"),
    [
        (lambda: whiteboard_demo(1, 1), "wipe-mode1"),
        (lambda: whiteboard_demo(2, 1), "wipe-mode2"),
        (lambda: lift_demo(7, scale=1.3), "lift"),
    ],
    ids=["mode1", "mode2", "lift"],
)
def test_recognize_ranks_the_right_skill_first(
    library: tb.SkillLibrary, demo: object, expected: str
) -> None:
    ranking = library.recognize(demo())  # type: ignore[operator]
    assert ranking[0].name == expected, ranking
    assert len(ranking) == 3
    best, second = ranking[0], ranking[1]
    assert best.similarity > 0.5, ranking
    assert best.similarity - second.similarity > 0.1, ranking
    assert set(best.similarities) == {"x", "y"}


def test_recognize_skips_skills_with_missing_dimensions(library: tb.SkillLibrary) -> None:
    one = whiteboard_demo(1, 1).select(["x"])
    assert library.recognize(one) == []
    with pytest.raises(InvalidParameterError, match="Demonstration"):
        library.recognize("demo.csv")  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "settings",
    [
        {"rate_hz": 1e7},  # 10^8 samples to resample: refused, not minutes of work
        {"rate_hz": 1e300},
        {"cutoff_hz": 1e-300, "rate_hz": None},  # a singular filter
        {"order": 10**6},
    ],
)
def test_recognize_survives_one_extreme_stored_skill(
    library: tb.SkillLibrary, settings: dict[str, object]
) -> None:
    import json
    import time

    path = library.folder / "lift.json"
    raw = json.loads(path.read_text())
    raw["preprocessing"].update(settings)
    path.write_text(json.dumps(raw))
    start = time.perf_counter()
    with pytest.warns(tb.exceptions.ToolboxWarning, match="'lift' left out of the ranking"):
        ranking = library.recognize(whiteboard_demo(1, 1))
    assert time.perf_counter() - start < 30.0
    assert ranking[0].name == "wipe-mode1"
    assert "lift" not in [r.name for r in ranking]
    library.folder.joinpath("broken.json").write_text("[" * 10_000)  # a damaged file too
    with pytest.warns(tb.exceptions.ToolboxWarning) as caught:
        assert library.recognize(whiteboard_demo(1, 1))[0].name == "wipe-mode1"
    left_out = sorted(str(w.message).split("'")[1] for w in caught)
    assert left_out == ["broken", "lift"]
