"""Time stamps of real logs: jittered, rounded, dropped-frame and repeated stamps all learn."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import toolbox as tb
from toolbox.cli import main
from toolbox.demonstration import (
    NonUniformSamplingError,
    TimeStampWarning,
    merge_repeated_stamps,
)
from toolbox.exceptions import PatternAmbiguityWarning, TimeNotIncreasingError
from toolbox.learning.preprocessing import Preprocessing, preprocess

RATE = 30.0


def _wipe(t: np.ndarray) -> np.ndarray:
    """A rhythmic x (period 1.25 s) and a discrete y (a 0.3 m reach) at the stamps t."""
    u = np.clip(t / t[-1], 0.0, 1.0)
    x = 0.4 + 0.1 * np.sin(2 * np.pi * t / 1.25)
    y = 0.1 + 0.3 * u**3 * (10 - 15 * u + 6 * u**2)
    return np.column_stack([x, y])


def _stamps(kind: str, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 6.0, 1.0 / RATE)
    if kind == "jittered":  # ROS / camera logs: +-2 ms
        return t + rng.uniform(-0.002, 0.002, t.size)
    if kind == "rounded":  # millisecond stamps
        return np.round(t, 3)
    if kind == "dropped":  # 10 % of the frames lost
        keep = np.r_[True, rng.random(t.size - 2) > 0.1, True]
        return t[keep]
    return t


@pytest.mark.parametrize("kind", ["jittered", "rounded", "dropped"])
def test_preprocessing_accepts_real_stamps(kind: str) -> None:
    t = _stamps(kind)
    demo = tb.Demonstration(t, _wipe(t), names=("x", "y"))
    assert not demo.is_uniform
    out, used = preprocess(demo, Preprocessing())
    steps = np.diff(out.t)
    assert out.is_uniform
    assert np.ptp(steps) < 1e-9 and steps[0] == pytest.approx(1e-3, rel=1e-9)
    assert out.t[0] == t[0] and t[-1] - 1e-3 < out.t[-1] <= t[-1]
    assert used.applied_cutoff_hz == 5.0
    # the filtered path stays within 2 mm of the clean motion (5 Hz cutoff, 0.8 Hz motion)
    assert np.max(np.abs(out.Y - _wipe(out.t))[200:-200]) < 2e-3


def test_resample_grid_is_uniform_by_construction() -> None:
    t = np.array([0.0, 0.033, 0.067, 0.1, 0.134, 0.2005])
    demo = tb.Demonstration(t, np.sin(t))
    fine = demo.resample(100.0)
    assert fine.n_samples == 21  # 0 .. 0.2 s; the last partial step is left out
    assert np.allclose(np.diff(fine.t), 0.01, rtol=0, atol=1e-12)
    assert fine.is_uniform


def test_repeated_stamps_merged_into_their_mean() -> None:
    t = np.array([0.0, 0.1, 0.1, 0.2, 0.3, 0.3, 0.3, 0.4])
    Y = np.arange(16.0).reshape(8, 2)
    tm, Ym, repeated = merge_repeated_stamps(t, Y)
    assert tm.tolist() == [0.0, 0.1, 0.2, 0.3, 0.4]
    assert Ym[1].tolist() == [3.0, 4.0] and Ym[3].tolist() == [10.0, 11.0]
    assert repeated.tolist() == [2, 5, 6]


def test_constructor_refuses_repeated_stamps_and_says_what_to_do() -> None:
    with pytest.raises(TimeNotIncreasingError, match=r"repeat: t\[1\] = t\[2\] = 0.1 s"):
        tb.Demonstration([0.0, 0.1, 0.1, 0.2], [1.0, 2.0, 3.0, 4.0])


def test_from_csv_merges_repeated_stamps_with_a_warning(tmp_path: Path) -> None:
    path = tmp_path / "log.csv"
    path.write_text("t,x\n0.0,1\n0.1,2\n0.1,4\n0.2,5\n0.3,6\n")
    with pytest.warns(TimeStampWarning, match=r"1 row\(s\) repeat .*line\(s\) 4\b"):
        demo = tb.Demonstration.from_csv(path)
    assert demo.t.tolist() == [0.0, 0.1, 0.2, 0.3]
    assert demo.Y[:, 0].tolist() == [1.0, 3.0, 5.0, 6.0]


def test_from_csv_still_refuses_time_going_back(tmp_path: Path) -> None:
    path = tmp_path / "log.csv"
    path.write_text("t,x\n0.0,1\n0.2,2\n0.1,4\n")
    with pytest.raises(TimeNotIncreasingError, match="increase strictly"):
        tb.Demonstration.from_csv(path)


def test_non_uniform_error_names_python_arguments_and_cli_flags() -> None:
    t = _stamps("jittered")
    demo = tb.Demonstration(t, _wipe(t)[:, 0])
    with pytest.raises(NonUniformSamplingError, match="rate_hz") as info:
        preprocess(demo, Preprocessing(rate_hz=None))
    assert "--no-preprocess" in info.value.cli_message
    assert "rate_hz" not in info.value.cli_message


def test_cli_prints_the_flag_message(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import toolbox.learning

    def refuse(*args: object, **kwargs: object) -> None:
        raise NonUniformSamplingError("python words: rate_hz", "cli words: --no-preprocess")

    monkeypatch.setattr(toolbox.learning, "learn", refuse)
    t = _stamps("plain")
    tb.Demonstration(t, _wipe(t), names=("x", "y")).to_csv(tmp_path / "demo.csv")
    code = main(["learn", str(tmp_path / "demo.csv"), "-o", str(tmp_path / "s.json"), "--quiet"])
    assert code == 2
    err = capsys.readouterr().err
    assert "cli words: --no-preprocess" in err and "rate_hz" not in err


def test_cli_learns_a_jittered_log_with_repeated_stamps(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    t = _stamps("jittered", seed=3)
    t[10] = t[9]  # a logger wrote two samples with one stamp
    rows = zip(t.tolist(), _wipe(t).tolist(), strict=True)
    lines = ["t,x,y"] + [f"{tk!r},{a!r},{b!r}" for tk, (a, b) in rows]
    (tmp_path / "log.csv").write_text("\n".join(lines) + "\n")
    out = tmp_path / "skill.json"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PatternAmbiguityWarning)
        code = main(["learn", str(tmp_path / "log.csv"), "-o", str(out), "--budget", "6",
                     "--jobs", "1", "--quiet"])  # fmt: skip
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "warning: " in captured.err and "repeat the time stamp" in captured.err
    skill = tb.load_skill(out)
    assert [d.pattern for d in skill.dimensions] == ["rhythmic", "discrete"]
    assert skill.dimensions[0].period == pytest.approx(1.25, rel=0.02)
