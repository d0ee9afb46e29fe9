"""Property-based tests (hypothesis): every input ends in a result or a ToolboxError, never another
exception; what is accepted holds finite numbers. Seeded (``derandomize=True``) and bounded so the
suite stays fast; ``bench/fuzz.py`` runs the same properties with many more examples.
"""

from __future__ import annotations

import json
import math
import os
import stat
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import toolbox as tb
from toolbox.exceptions import ToolboxError

#: The suite's budget per property; bench/fuzz.py raises it (DMP_TOOLBOX_FUZZ_EXAMPLES) and draws
#: from a given seed (``--hypothesis-seed``, DMP_TOOLBOX_FUZZ_RANDOM=1) instead of the fixed one.
EXAMPLES = int(os.environ.get("DMP_TOOLBOX_FUZZ_EXAMPLES", "25"))
FAST = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=os.environ.get("DMP_TOOLBOX_FUZZ_RANDOM") != "1",
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

# --- strategies ---
_any_float = st.floats(allow_nan=True, allow_infinity=True, width=64)
_wild = st.one_of(
    _any_float,
    st.integers(min_value=-(10**400), max_value=10**400),
    st.booleans(),
    st.none(),
    st.text(max_size=4),
    st.lists(st.floats(width=64), max_size=3),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


@st.composite
def time_bases(draw: Any, min_size: int = 2, max_size: int = 120) -> np.ndarray:
    """Time stamps: mostly increasing steps of any scale, sometimes an outlier or a repeat."""
    n = draw(st.integers(min_size, max_size))
    scale = draw(st.sampled_from([1e-9, 1e-6, 1e-3, 1 / 30, 1 / 30, 1 / 30, 0.1, 1.0, 33.3, 1e5]))
    steps = np.array(draw(st.lists(st.floats(0.2, 5.0), min_size=n - 1, max_size=n - 1)))
    t = np.concatenate([[draw(st.sampled_from([0.0, 1.7e9, -3.0]))], steps * scale]).cumsum()
    if n > 2 and draw(st.integers(0, 3)) == 0:
        k = draw(st.integers(1, n - 1))
        t[k] = draw(st.sampled_from([t[k - 1], 1e6, np.nan, -1.0, 1e300]))
    return t


@st.composite
def signals(draw: Any, n: int) -> np.ndarray:
    """Signals: sine + ramp + noise of any amplitude, or constants, or arbitrary floats."""
    kind = draw(st.sampled_from(["sine", "sine", "ramp", "ramp", "constant", "floats"]))
    s = np.linspace(0.0, 1.0, n)
    amp = draw(st.sampled_from([1e-300, 1e-9, 0.1, 1.0, 1.0, 1e9, 1e300]))
    if kind == "sine":
        cycles = draw(st.floats(0.3, 12.0))
        y = np.sin(2 * np.pi * cycles * s) + draw(st.floats(-1, 1)) * s
    elif kind == "ramp":
        y = s**2
    elif kind == "constant":
        y = np.zeros(n)
    else:
        y = np.array(draw(st.lists(_any_float, min_size=n, max_size=n)))
    with np.errstate(all="ignore"):
        return amp * y


def _quiet(fn: Any, *args: Any, **kwargs: Any) -> Any:
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        return fn(*args, **kwargs)


# --- the signal processing API ---
@FAST
@given(data=st.data())
def test_analyze_pattern_returns_a_pattern_or_a_toolbox_error(data: Any) -> None:
    t = data.draw(time_bases(min_size=2, max_size=150))
    y = data.draw(signals(t.size))
    try:
        pa = _quiet(tb.analyze_pattern, t, y)
    except ToolboxError as exc:
        event(f"refused: {type(exc).__name__}")
        return
    event(f"accepted: {pa.pattern}")
    assert str(pa.pattern) in ("discrete", "rhythmic")
    assert pa.period is None or (math.isfinite(pa.period) and pa.period > 0)


@FAST
@given(
    data=st.data(),
    rhythmic=st.booleans(),
    alpha_z=st.one_of(
        *[st.floats(0.01, 60.0)] * 4, st.sampled_from([1e-300, 1e-4, 1e4, 1e300]), _wild
    ),
    nfs=st.one_of(*[st.integers(2, 60)] * 4, st.sampled_from([-1, 10**6, 10**18]), _wild),
)
def test_dmp_fit_rollout_epsilon_finish_or_raise_a_toolbox_error(
    data: Any, rhythmic: bool, alpha_z: Any, nfs: Any
) -> None:
    t = data.draw(time_bases(min_size=2, max_size=80))
    y = data.draw(signals(t.size))
    model = tb.RhythmicDMP if rhythmic else tb.DiscreteDMP
    rollout_args = data.draw(
        st.fixed_dictionaries(
            {},
            optional={
                "goal": st.one_of(st.floats(-2, 2), _wild),
                "start": st.one_of(st.floats(-2, 2), _wild),
                "amplitude": st.one_of(st.floats(0, 3), _wild),
                "duration": st.one_of(
                    st.floats(0.1, 30), st.sampled_from([1e-300, 1e-3, 1e5, 1e300]), _wild
                ),
            },
        )
    )
    try:
        dmp = _quiet(model(alpha_z=alpha_z, nfs=nfs).fit, t, y)
        out = _quiet(dmp.rollout, **rollout_args)
        eps = _quiet(tb.epsilon, dmp, t, y)
    except ToolboxError as exc:
        event(f"refused: {type(exc).__name__}")
        return
    event("accepted")
    assert np.isfinite(out.y).all() and out.y.shape == out.t.shape
    assert math.isfinite(eps) and eps >= 0


@FAST
@given(
    n=st.integers(20, 90),
    rate=st.sampled_from([30.0, 100.0, 1000.0]),
    cycles=st.floats(1.6, 6.0),
    ramp=st.floats(-1.0, 1.0),
    amp=st.sampled_from([1e-3, 1.0, 100.0]),
    alpha_z=st.floats(0.01, 50.0),
    nfs=st.integers(2, 60),
    rhythmic=st.booleans(),
    duration=st.one_of(st.none(), st.floats(0.1, 30.0)),
)
def test_dmp_on_valid_inputs_gives_finite_rollouts_and_costs(
    n: int,
    rate: float,
    cycles: float,
    ramp: float,
    amp: float,
    alpha_z: float,
    nfs: int,
    rhythmic: bool,
    duration: float | None,
) -> None:
    t = np.arange(n) / rate
    y = amp * (np.sin(2 * np.pi * cycles * t / t[-1]) + ramp * t / t[-1])
    model = tb.RhythmicDMP if rhythmic else tb.DiscreteDMP
    try:
        dmp = _quiet(model(alpha_z=alpha_z, nfs=nfs).fit, t, y)
    except ToolboxError as exc:  # e.g. no period found in a short rhythmic signal
        event(f"refused: {type(exc).__name__}")
        return
    out = _quiet(dmp.rollout, duration=duration)
    eps = _quiet(tb.epsilon, dmp, t, y)
    event("accepted")
    assert np.isfinite(out.y).all() and np.isfinite(out.yd).all() and len(out) == n
    assert math.isfinite(eps) and eps >= 0
    if duration is not None:
        assert out.duration == pytest.approx(duration, rel=1e-9)


@FAST
@given(
    data=st.data(),
    names=st.one_of(st.none(), st.lists(st.text(max_size=6), min_size=1, max_size=3).map(tuple)),
    dims=st.integers(0, 3),
)
def test_demonstration_is_valid_or_a_toolbox_error(
    tmp_path: Path, data: Any, names: Any, dims: int
) -> None:
    t = data.draw(time_bases(min_size=1, max_size=40))
    Y = np.column_stack([data.draw(signals(t.size)) for _ in range(dims)]) if dims else t[:0]
    try:
        demo = _quiet(tb.Demonstration, t, Y, names=names)
        Yd, Ydd = demo.Yd, demo.Ydd
    except ToolboxError as exc:
        event(f"refused: {type(exc).__name__}")
        return
    event("accepted")
    assert np.isfinite(demo.Y).all() and np.all(np.diff(demo.t) > 0)
    assert Yd.shape == Ydd.shape == demo.Y.shape
    path = tmp_path / "d.csv"
    demo.to_csv(path)
    back = tb.Demonstration.from_csv(path)
    np.testing.assert_array_equal(back.Y, demo.Y)
    assert back.names == demo.names


# --- files ---
def _skill_text() -> str:
    t = np.linspace(0.0, 2.0, 61)
    x = tb.DiscreteDMP(alpha_z=10.0, nfs=8).fit(t, 0.3 * t**2)
    y = tb.RhythmicDMP(alpha_z=10.0, nfs=8).fit(t, 0.1 * np.sin(2 * np.pi * t))
    from toolbox.skill import DimensionSkill, Skill, Verification

    dims = []
    for name, dmp, pattern in (("x", x, "discrete"), ("y", y, "rhythmic")):
        ver = Verification((1.0,), (1.0,), 0.01, True, (pattern,), True, pattern)
        dims.append(DimensionSkill(name, dmp, cost=0.0, verification=ver))
    return json.dumps(Skill(tuple(dims), t).to_dict())


SKILL_TEXT = _skill_text()


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list) and len(node) <= 8:
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


SKILL_PATHS = _paths(json.loads(SKILL_TEXT))


@FAST
@given(
    place=st.sampled_from(SKILL_PATHS),
    value=st.one_of(
        _wild,
        st.sampled_from([1e299, -1e299, 1e5, 1e-300, 0, -1, 0.5, 2.0, "rhythmic", "discrete"]),
    ),
    cut=st.one_of(st.none(), st.none(), st.none(), st.integers(0, len(SKILL_TEXT))),
)
def test_mutated_skill_files_load_or_raise_a_toolbox_error(
    tmp_path: Path, place: tuple[Any, ...], value: Any, cut: int | None
) -> None:
    raw = json.loads(SKILL_TEXT)
    node = raw
    for key in place[:-1]:
        node = node[key]
    node[place[-1]] = value
    text = json.dumps(raw)
    if cut is not None:
        text = text[:cut]
    path = tmp_path / "skill.json"
    path.write_text(text)
    try:
        skill = _quiet(tb.load_skill, path)
        out = _quiet(skill.generalize)
    except ToolboxError as exc:
        event(f"refused: {type(exc).__name__}")
        return
    event("accepted")
    assert np.isfinite(out.Y).all()


@FAST
@given(
    key=st.sampled_from(["fx", "fy", "cx", "cy", "dist", "width", "height"]),
    value=st.one_of(_wild, st.floats(1, 1000), st.integers(1, 2000)),
    yaml_rows=st.one_of(st.just(3), st.integers(-2, 10**6)),
    yaml_cols=st.one_of(st.just(3), st.integers(-2, 10**6)),
)
def test_camera_files_load_or_raise_a_toolbox_error(
    tmp_path: Path, key: str, value: Any, yaml_rows: int, yaml_cols: int
) -> None:
    from toolbox.capture import load_camera

    raw: dict[str, Any] = {"fx": 600.0, "fy": 600.0, "cx": 320.0, "cy": 240.0, "dist": []}
    raw[key] = value
    path = tmp_path / "cam.json"
    path.write_text(json.dumps(raw))
    yaml = tmp_path / "cam.yml"
    yaml.write_text(
        f"%YAML:1.0\ncamera_matrix: !!opencv-matrix\n   rows: {yaml_rows}\n   cols: {yaml_cols}\n"
        "   dt: d\n   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]\n"
    )
    for p in (path, yaml):
        try:
            camera = load_camera(p)
        except ToolboxError as exc:
            event(f"{p.suffix} refused: {type(exc).__name__}")
            continue
        event(f"{p.suffix} accepted")
        assert camera.fx > 0 and camera.fy > 0 and np.isfinite(camera.matrix).all()


# --- the CLI's output policy ---
_KINDS = ["input", "hard link", "fifo", "symlink", "folder", "user folder", "device", "missing dir"]


@FAST
@given(kind=st.sampled_from(_KINDS), command=st.sampled_from(["learn", "generalize", "to-joints"]))
def test_outputs_that_would_destroy_something_are_refused(
    tmp_path: Path, kind: str, command: str
) -> None:
    from toolbox.cli import main

    work = tmp_path / f"{kind}-{command}".replace(" ", "_")
    work.mkdir(exist_ok=True)
    src = work / "in.csv"
    t = np.linspace(0.0, 1.0, 31)
    tb.Demonstration(t, np.column_stack([t, t**2, 0 * t + 0.1]), ("x", "y", "z")).to_csv(src)
    src.chmod(0o600)
    before = src.read_bytes()
    out = {
        "input": src,
        "hard link": work / "hard.csv",
        "fifo": work / "pipe.csv",
        "symlink": work / "link.csv",
        "folder": work,
        "user folder": work / "mine",
        "device": Path("/dev/null"),
        "missing dir": work / "nope" / "o.csv",
    }[kind]
    if kind == "hard link" and not out.exists():
        os.link(src, out)
    if kind == "fifo" and not out.exists():
        os.mkfifo(out)
    if kind == "symlink" and not out.is_symlink():
        out.symlink_to(src)
    if kind == "user folder":
        out.mkdir(exist_ok=True)
    argv = [command, str(src), "-o", str(out)]
    assert _quiet(main, argv) == 2
    event(f"refused: {kind}")
    assert src.read_bytes() == before and stat.S_IMODE(src.stat().st_mode) == 0o600
    assert not [p for p in work.iterdir() if p.name.startswith(".")]  # nothing staged left
    if kind == "fifo":
        assert stat.S_ISFIFO(out.lstat().st_mode)


# --- cases in code another part of the toolbox owns (skill loading) ---
def test_a_verified_flag_that_contradicts_its_evidence_is_refused(tmp_path: Path) -> None:
    raw = json.loads(SKILL_TEXT)
    ver = raw["dimensions"][0]["verification"]
    ver["similarities"] = [0.0] * len(ver["similarities"])  # every similarity fails
    path = tmp_path / "skill.json"
    path.write_text(json.dumps(raw))
    with pytest.raises(ToolboxError, match="verif"):
        tb.load_skill(path)


def test_load_skill_refuses_a_fifo_before_reading(tmp_path: Path) -> None:
    import threading
    import time

    fifo = tmp_path / "skill.json"
    os.mkfifo(fifo)

    def writer() -> None:  # unblocks the reader after 1 s, so the test always ends
        time.sleep(1.0)
        with open(fifo, "w") as fh:
            fh.write("{}")

    threading.Thread(target=writer, daemon=True).start()
    start = time.perf_counter()
    with pytest.raises(ToolboxError, match="FIFO"):
        tb.load_skill(fifo)
    assert time.perf_counter() - start < 0.5


def test_a_list_as_the_stored_pattern_is_a_skill_file_error(tmp_path: Path) -> None:
    raw = json.loads(SKILL_TEXT)
    raw["dimensions"][1]["dmp"]["pattern"] = []
    path = tmp_path / "skill.json"
    path.write_text(json.dumps(raw))
    with pytest.raises(ToolboxError):
        tb.load_skill(path)
