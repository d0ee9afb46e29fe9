"""Skill files: exact JSON round trip and strict rejection of bad or hostile files."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from toolbox.dmp import DiscreteDMP, RhythmicDMP
from toolbox.dmp.state import MAX_NFS
from toolbox.exceptions import SkillFileError
from toolbox.skill import DimensionSkill, Skill, Verification, load_skill
from toolbox.skill.serialization import skill_to_dict


def _verification(pattern: str) -> Verification:
    return Verification(
        settings=(0.1, 0.7) if pattern == "discrete" else (0.5, 1.5),
        similarities=(0.99999123456789, 1.0000000000000002),
        threshold=0.01,
        similarity_passed=True,
        generalized_patterns=(pattern, pattern),
        pattern_kept=True,
        demo_pattern=pattern,
        forced=False,
        learned_similarities=(0.97, 0.9712345678901234),
    )


def make_skill(n_samples: int = 201, seed: int = 0) -> Skill:
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 2.0, n_samples)
    dx = DiscreteDMP.from_state(
        {"alpha_z": 3.1700000000000017, "nfs": 7, "weights": rng.normal(size=7) * 1e3, "t": t,
         "start": 0.1, "goal": 0.4, "duration": 2.0, "v0": 0.0123, "scaling": "goal",
         "range": 0.35}
    )  # fmt: skip
    x = DimensionSkill(
        name="x",
        dmp=dx,
        cost=12.345678901234567,
        verification=_verification("discrete"),
        history=np.column_stack([rng.uniform(0.01, 50, 5), rng.integers(2, 200, 5), rng.random(5)]),
        polished=True,
    )
    dy = RhythmicDMP.from_state(
        {"alpha_z": 23.98, "nfs": 5, "weights": rng.normal(size=5), "t": t, "start": 0.0,
         "anchor": 0.02, "duration": 2.0, "period": 0.5012345, "amplitude": 0.1, "v0": 0.0}
    )  # fmt: skip
    y = DimensionSkill(
        name="y",
        dmp=dy,
        cost=1.5,
        verification=_verification("rhythmic"),
        history=np.array([[1.0, 5, np.inf], [2.0, 6, 0.5]]),
    )
    return Skill(
        dimensions=(x, y),
        t=t,
        preprocessing={"enabled": False, "cutoff_hz": None, "order": 2, "rate_hz": None,
                       "applied_cutoff_hz": None},
        settings={"budget": 8, "seed": 0, "k": [1.0, 1.0, 1.0], "objective": "paper",
                  "threshold": 0.01, "patterns": {"y": "rhythmic"}},
    )  # fmt: skip


def assert_same_skill(a: Skill, b: Skill) -> None:
    assert a.names == b.names
    np.testing.assert_array_equal(a.t, b.t)
    assert dict(a.preprocessing) == dict(b.preprocessing)
    assert dict(a.settings) == dict(b.settings)
    assert a.version == b.version
    for da, db in zip(a.dimensions, b.dimensions, strict=True):
        fields = ["name", "pattern", "alpha_z", "nfs", "cost", "start", "goal", "duration"]
        fields += ["period", "anchor", "amplitude", "polished", "v0", "scaling", "range"]
        for field in fields:
            assert getattr(da, field) == getattr(db, field), field
        np.testing.assert_array_equal(da.weights, db.weights)
        np.testing.assert_array_equal(da.history, db.history)
        fields = ["settings", "similarities", "threshold", "similarity_passed"]
        fields += ["generalized_patterns", "pattern_kept", "demo_pattern", "forced"]
        fields += ["learned_similarities"]
        for field in fields:
            assert getattr(da.verification, field) == getattr(db.verification, field), field


def test_round_trip_is_exact(tmp_path: Path) -> None:
    skill = make_skill()
    path = tmp_path / "s.json"
    skill.save(path)
    back = load_skill(path)
    assert_same_skill(skill, back)
    back.save(tmp_path / "again.json")
    assert path.read_text() == (tmp_path / "again.json").read_text()


def test_round_trip_non_uniform_time(tmp_path: Path) -> None:
    skill = make_skill()
    t = np.sort(np.random.default_rng(1).uniform(0, 2, 50))
    dims = [
        DimensionSkill(
            d.name, type(d.dmp).from_state({**d.dmp.state(), "t": t}), d.cost, d.verification
        )
        for d in skill.dimensions
    ]
    odd = Skill(tuple(dims), t, skill.preprocessing, skill.settings)
    odd.save(tmp_path / "s.json")
    data = json.loads((tmp_path / "s.json").read_text())
    assert "values" in data["time"]
    assert_same_skill(odd, load_skill(tmp_path / "s.json"))


def test_file_is_plain_json_with_versions(tmp_path: Path) -> None:
    make_skill().save(tmp_path / "s.json")
    data = json.loads((tmp_path / "s.json").read_text())
    assert data["schema_version"] == 4
    assert data["format"] == "dmp-toolbox skill"
    assert data["toolbox_version"]
    assert data["time"] == {"start": 0.0, "stop": 2.0, "n_samples": 201}
    assert data["dimensions"][1]["history"]["epsilon"][0] is None  # inf stored as null


def _write(tmp_path: Path, data: Any) -> Path:
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    return path


def _mutated(change: Any) -> dict[str, Any]:
    data = copy.deepcopy(skill_to_dict(make_skill()))
    change(data)
    return data


HOSTILE = {
    "wrong version": lambda d: d.update(schema_version=5),
    "version as bool": lambda d: d.update(schema_version=True),
    "wrong format": lambda d: d.update(format="something else"),
    "extra top key": lambda d: d.update(__class__="os.system"),
    "missing dimensions": lambda d: d.pop("dimensions"),
    "no dimensions": lambda d: d.update(dimensions=[]),
    "dimensions not list": lambda d: d.update(dimensions={"x": 1}),
    "extra dimension key": lambda d: d["dimensions"][0].update(code="__import__('os')"),
    "missing weights": lambda d: d["dimensions"][0]["dmp"].pop("weights"),
    "weights wrong length": lambda d: d["dimensions"][0]["dmp"]["weights"].append(1.0),
    "weights as string": lambda d: d["dimensions"][0]["dmp"].update(weights="1,2,3"),
    "weight as string": lambda d: d["dimensions"][0]["dmp"]["weights"].__setitem__(0, "1.0"),
    "weight as bool": lambda d: d["dimensions"][0]["dmp"]["weights"].__setitem__(0, True),
    "weight nested": lambda d: d["dimensions"][0]["dmp"]["weights"].__setitem__(0, [1.0]),
    "huge nfs": lambda d: d["dimensions"][0]["dmp"].update(nfs=10**12),
    "huge weights": lambda d: d["dimensions"][0].update(
        nfs=MAX_NFS + 1, weights=[0.0] * (MAX_NFS + 1)
    ),
    "nfs float": lambda d: d["dimensions"][0]["dmp"].update(nfs=7.0),
    "nfs one": lambda d: d["dimensions"][0]["dmp"].update(nfs=1, weights=[1.0]),
    "negative alpha": lambda d: d["dimensions"][0]["dmp"].update(alpha_z=-1.0),
    "alpha string": lambda d: d["dimensions"][0]["dmp"].update(alpha_z="3"),
    "alpha huge": lambda d: d["dimensions"][0]["dmp"].update(alpha_z=1e300),
    "duration tiny": lambda d: d["dimensions"][0]["dmp"].update(duration=1e-300),
    "period huge": lambda d: d["dimensions"][1]["dmp"].update(period=1e300),
    "overflowing int": lambda d: d["dimensions"][0]["dmp"].update(alpha_z=10**400),
    "unknown pattern": lambda d: d["dimensions"][0]["dmp"].update(pattern="chaotic"),
    "rhythmic without period": lambda d: d["dimensions"][1]["dmp"].update(period=None),
    "discrete with period": lambda d: d["dimensions"][0]["dmp"].update(period=1.0),
    "dmp with t": lambda d: d["dimensions"][0]["dmp"].update(t=[0.0, 1.0]),
    "dmp not object": lambda d: d["dimensions"][0].update(dmp=[1, 2]),
    "weights 1e299": lambda d: d["dimensions"][0]["dmp"]["weights"].__setitem__(0, 1e299),
    "weights 1e13": lambda d: d["dimensions"][0]["dmp"]["weights"].__setitem__(0, 1e13),
    "amplitude zero": lambda d: d["dimensions"][1]["dmp"].update(amplitude=0.0),
    "amplitude negative": lambda d: d["dimensions"][1]["dmp"].update(amplitude=-0.1),
    "start huge": lambda d: d["dimensions"][0]["dmp"].update(start=1e200),
    "scale zero": lambda d: d["dimensions"][0]["dmp"].update(goal=0.1),
    "substeps huge": lambda d: d["dimensions"][0]["dmp"].update(substeps=10**9),
    "time base 1e5 s": lambda d: d.update(time={"start": 0.0, "stop": 1e5, "n_samples": 2001}),
    "time values 1e5 s": lambda d: d.update(time={"values": [0.0, 1.0, 1e5]}),
    "preprocessing rate huge": lambda d: d["preprocessing"].update(rate_hz=1e12),
    "preprocessing order huge": lambda d: d["preprocessing"].update(order=10**6),
    "verified without evidence": lambda d: d["dimensions"][0]["verification"].update(
        similarities=[0.5, 0.6]
    ),
    "pattern kept without evidence": lambda d: d["dimensions"][1]["verification"].update(
        generalized_patterns=["discrete", "discrete"]
    ),
    "similarity not a cosine": lambda d: d["dimensions"][0]["verification"].update(
        learned_similarities=[3.0, 1.0]
    ),
    "discrete bad scaling": lambda d: d["dimensions"][0]["dmp"].update(scaling="exec"),
    "discrete negative range": lambda d: d["dimensions"][0]["dmp"].update(range=-1.0),
    "rhythmic with scaling": lambda d: d["dimensions"][1]["dmp"].update(scaling="goal"),
    "huge samples": lambda d: d.update(time={"start": 0.0, "stop": 1.0, "n_samples": 10**12}),
    "time backwards": lambda d: d.update(time={"start": 1.0, "stop": 0.0, "n_samples": 10}),
    "time extra": lambda d: d["time"].update(step=0.1),
    "time values not increasing": lambda d: d.update(time={"values": [0.0, 0.0, 1.0]}),
    "duplicate name": lambda d: d["dimensions"][1].update(name="x"),
    "empty name": lambda d: d["dimensions"][1].update(name=""),
    "name not string": lambda d: d["dimensions"][1].update(name=3),
    "history extra": lambda d: d["dimensions"][0]["history"].update(stage=["bayes"]),
    "history huge": lambda d: d["dimensions"][0]["history"].update(
        alpha_z=[1.0] * 10_001, nfs=[2] * 10_001, epsilon=[1.0] * 10_001
    ),
    "history ragged": lambda d: d["dimensions"][0]["history"]["nfs"].pop(),
    "history nfs float": lambda d: d["dimensions"][0]["history"]["nfs"].__setitem__(0, 2.5),
    "verification extra": lambda d: d["dimensions"][0]["verification"].update(eval="1"),
    "verification pattern": lambda d: d["dimensions"][0]["verification"].update(
        generalized_patterns=["discrete"]
    ),
    "verified as string": lambda d: d["dimensions"][0]["verification"].update(pattern_kept="yes"),
    "settings nested": lambda d: d["settings"].update(deep={"a": {"b": 1}}),
    "settings long list": lambda d: d["settings"].update(k=[1.0] * 1000),
    "preprocessing not object": lambda d: d.update(preprocessing=[1, 2]),
    "top not object": lambda d: d.clear() or None,
}


@pytest.mark.parametrize("case", sorted(HOSTILE))
def test_hostile_fields_rejected(tmp_path: Path, case: str) -> None:
    data = _mutated(HOSTILE[case])
    with pytest.raises(SkillFileError):
        load_skill(_write(tmp_path, data))


@pytest.mark.parametrize(
    "text",
    [
        "",
        "{",
        "[1, 2, 3]",
        "null",
        '"a string"',
        '{"schema_version": NaN}',
        "not json at all",
        "[" * 100_000 + "]" * 100_000,
        '{"a": 1, "a": 2}',
    ],
    ids=["empty", "truncated", "list", "null", "string", "nan", "text", "deep", "duplicate"],
)
def test_malformed_text_rejected(tmp_path: Path, text: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(SkillFileError):
        load_skill(path)


def test_nan_and_infinity_rejected(tmp_path: Path) -> None:
    good = json.dumps(skill_to_dict(make_skill()))
    for bad in ("NaN", "Infinity", "-Infinity"):
        text = good.replace('"cost": 12.345678901234567', f'"cost": {bad}')
        assert text != good
        path = tmp_path / "bad.json"
        path.write_text(text)
        with pytest.raises(SkillFileError, match="finite"):
            load_skill(path)


def test_truncated_file_rejected(tmp_path: Path) -> None:
    make_skill().save(tmp_path / "s.json")
    text = (tmp_path / "s.json").read_text()
    for cut in (1, len(text) // 3, len(text) - 3):
        (tmp_path / "t.json").write_text(text[:cut])
        with pytest.raises(SkillFileError):
            load_skill(tmp_path / "t.json")


def test_binary_and_missing_files_rejected(tmp_path: Path) -> None:
    (tmp_path / "b.json").write_bytes(b"\x80\x81\xfe\xff" * 10)
    with pytest.raises(SkillFileError, match="UTF-8"):
        load_skill(tmp_path / "b.json")
    with pytest.raises(SkillFileError, match="no such file"):
        load_skill(tmp_path / "missing.json")
    with pytest.raises(SkillFileError):
        load_skill(tmp_path)  # a folder


def test_oversized_file_rejected(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from toolbox.skill import serialization

    make_skill().save(tmp_path / "s.json")
    monkeypatch.setattr(serialization, "MAX_FILE_BYTES", 100)
    with pytest.raises(SkillFileError, match="bytes"):
        load_skill(tmp_path / "s.json")


def test_pickle_is_never_loaded(tmp_path: Path) -> None:
    import pickle

    (tmp_path / "p.json").write_bytes(pickle.dumps(make_skill().to_dict()))
    with pytest.raises(SkillFileError):
        load_skill(tmp_path / "p.json")


def test_save_is_atomic(tmp_path: Path) -> None:
    from toolbox.exceptions import FileFormatError

    with pytest.raises(FileFormatError):
        make_skill().save(tmp_path / "no" / "such" / "folder.json")
    assert list(tmp_path.iterdir()) == []


DATA = Path(__file__).parent / "data"


def test_schema_1_file_still_loads_and_rolls_out_the_same() -> None:
    """A skill file written before the fitted state moved into the DMP (schema 1)."""
    from toolbox import Demonstration

    skill = load_skill(DATA / "skill_schema_v1.json")
    ref = Demonstration.from_csv(DATA / "skill_schema_v1_reproduce.csv")  # made by the old code
    assert skill.names == ("x", "y") and [d.pattern for d in skill.dimensions] == [
        "discrete",
        "rhythmic",
    ]
    # the old code's rollout to rounding: the rhythmic basis is evaluated by angle addition since
    # (measured 1.5e-14 apart; the values are up to 0.7)
    np.testing.assert_allclose(skill.reproduce().Y, ref.Y, rtol=0.0, atol=1e-12)
    assert skill.verified


V1_HOSTILE = {
    "weights 1e299": lambda d: d["dimensions"][0]["weights"].__setitem__(0, 1e299),
    "amplitude zero": lambda d: d["dimensions"][1].update(amplitude=0.0),
    "rhythmic with scaling": lambda d: d["dimensions"][1].update(scaling="goal"),
    "discrete with period": lambda d: d["dimensions"][0].update(period=1.0),
    "extra key": lambda d: d["dimensions"][0].update(dmp={}),
    "time base 1e5 s": lambda d: d.update(time={"start": 0.0, "stop": 1e5, "n_samples": 2001}),
}


@pytest.mark.parametrize("case", sorted(V1_HOSTILE))
def test_schema_1_hostile_fields_rejected(tmp_path: Path, case: str) -> None:
    data = json.loads((DATA / "skill_schema_v1.json").read_text())
    V1_HOSTILE[case](data)
    with pytest.raises(SkillFileError):
        load_skill(_write(tmp_path, data))


def test_a_long_time_base_fails_fast(tmp_path: Path) -> None:
    """A small file declaring a 1e5 s time base is refused before anything is allocated."""
    import time

    data = _mutated(lambda d: d.update(time={"start": 0.0, "stop": 1e5, "n_samples": 2001}))
    path = _write(tmp_path, data)
    assert path.stat().st_size < 20_000
    t0 = time.perf_counter()
    with pytest.raises(SkillFileError, match="one hour"):
        load_skill(path)
    assert time.perf_counter() - t0 < 1.0


def test_an_orientation_built_without_an_analysis_line_saves_and_loads(tmp_path: Path) -> None:
    """``OrientationSkill.analysis`` defaults to "": the file keeps it, the loader accepts it."""
    from scipy.spatial.transform import Rotation

    from toolbox.dmp import DiscreteQuaternionDMP
    from toolbox.skill.orientation_skill import OrientationSkill

    t = np.linspace(0.0, 2.0, 101)
    q = Rotation.from_rotvec(np.outer(t / 2.0, [0.0, 0.0, 0.6])).as_quat(scalar_first=True)
    o = OrientationSkill(
        DiscreteQuaternionDMP(10.0, 10).fit(t, q), cost=0.0, verification=_verification("discrete")
    )
    assert o.analysis == ""
    Skill((), t, orientation=o).save(tmp_path / "q.json")
    back = load_skill(tmp_path / "q.json")
    assert back.orientation is not None and back.orientation.analysis == ""
    data = json.loads((tmp_path / "q.json").read_text())
    data["orientation"]["analysis"] = "x" * 201  # a line too long is still refused
    with pytest.raises(SkillFileError, match=r"orientation\.analysis must be a string of 0 to 200"):
        load_skill(_write(tmp_path, data))
