"""toolbox.validation: one check per kind of input, the same bounds at every entry point."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

import toolbox as tb
from toolbox.exceptions import InvalidParameterError, SkillFileError
from toolbox.progress import check_progress, stderr_progress
from toolbox.validation import (
    MIN_BUDGET,
    Objective,
    Pattern,
    check_budget,
    check_count,
    check_flag,
    check_k,
    check_number,
    check_pattern,
    check_seed,
)


def test_patterns_and_objectives_are_str_enums() -> None:
    assert Pattern("discrete") is Pattern.DISCRETE and Pattern.RHYTHMIC == "rhythmic"
    assert check_pattern("rhythmic") is Pattern.RHYTHMIC
    assert Objective.PARSIMONIOUS == "parsimonious"
    with pytest.raises(InvalidParameterError, match=r"\['discrete', 'rhythmic'\].*'periodic'"):
        check_pattern("periodic")


@pytest.mark.parametrize("bad", [True, 2.0, "3", None, -1, np.float64(1.0)])
def test_seed_is_a_non_negative_integer(bad: object) -> None:
    assert check_seed(np.int64(3)) == 3
    with pytest.raises(InvalidParameterError, match="seed must be an integer >= 0"):
        check_seed(bad)


def test_one_budget_bound_for_learn_optimize_and_the_cli() -> None:
    assert check_budget(MIN_BUDGET) == MIN_BUDGET
    with pytest.raises(InvalidParameterError, match=f">= {MIN_BUDGET}.*initial design"):
        check_budget(MIN_BUDGET - 1, "--budget")
    demo = tb.Demonstration(np.linspace(0, 1, 50), np.linspace(0, 1, 50) ** 2)
    with pytest.raises(InvalidParameterError, match=f"budget must be an integer >= {MIN_BUDGET}"):
        tb.learn(demo, budget=2)
    with pytest.raises(InvalidParameterError, match="seed must be an integer >= 0"):
        tb.learn(demo, seed=-1)


def test_numbers_counts_flags_and_k() -> None:
    assert check_number(np.array(2.5), "x", lo=0.0) == 2.5  # 0-d arrays are numbers
    for bad in (math.nan, math.inf, "1", True, 10**400):
        with pytest.raises(InvalidParameterError, match="finite number"):
            check_number(bad, "x")
    with pytest.raises(InvalidParameterError, match=r"in \(0, 1\)"):
        check_number(1.0, "threshold", lo=0.0, hi=1.0, open_lo=True, open_hi=True)
    with pytest.raises(SkillFileError, match=r"<= 10"):
        check_count(11, "order", minimum=1, maximum=10, error=SkillFileError)
    assert check_flag(np.bool_(True), "verbose") is True
    with pytest.raises(InvalidParameterError, match="True or False"):
        check_flag(1, "verbose")
    assert check_k([1, 0, 2]) == (1.0, 0.0, 2.0)
    for bad in ((0, 0, 0), (1, 1), (1, -1, 1), "abc", 3):
        with pytest.raises(InvalidParameterError, match="three finite numbers"):
            check_k(bad)


def test_one_progress_protocol_and_a_quiet_default(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(InvalidParameterError, match=r"progress\(done, total\)"):
        check_progress(3)
    out = io.StringIO()
    report = stderr_progress("learn", out)
    for i in range(1, 101):
        report(i, 100)
    lines = out.getvalue().splitlines()
    assert lines[-1] == "learn: 100/100" and len(lines) <= 11
    t = np.linspace(0.0, 2.0, 61)
    demo = tb.Demonstration(t, 0.3 * (1 - np.cos(np.pi * t / 2)), ("x",))
    ticks: list[tuple[int, int]] = []
    tb.learn(demo, budget=5, n_jobs=1, progress=lambda d, n: ticks.append((d, n)))
    assert ticks[-1] == (5, 5) and all(n == 5 for _, n in ticks)
    capsys.readouterr()
    tb.learn(demo, budget=5, n_jobs=1)  # quiet by default
    assert capsys.readouterr().err == ""
    tb.learn(demo, budget=5, n_jobs=1, verbose=True)
    assert capsys.readouterr().err.splitlines()[-1] == "learn: 5/5"
