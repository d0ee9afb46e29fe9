"""The worker processes of learn(): started once, reused by later calls, progress per call."""

from __future__ import annotations

import os

import numpy as np
import pytest

import toolbox as tb
from toolbox.learning import Preprocessing, _workers, shutdown_workers

FAST = Preprocessing(cutoff_hz=5.0, rate_hz=100.0)
BUDGET = 5


def _demo() -> tb.Demonstration:
    t = np.linspace(0.0, 2.0, 61)
    s = t / t[-1]
    ramp = 10 * s**3 - 15 * s**4 + 6 * s**5
    return tb.Demonstration(t, np.column_stack([0.1 + 0.2 * ramp, 0.3 - 0.1 * ramp]), ("x", "z"))


def _pids() -> set[int]:
    return set(_workers.pool_pids())


def _running(pid: int) -> bool:
    """Whether process ``pid`` exists and has not exited (a zombie counts as exited)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_the_workers_are_reused_and_each_call_counts_its_own_progress() -> None:
    demo = _demo()
    shutdown_workers()
    assert _workers._POOL is None
    seen: list[list[tuple[int, int]]] = [[], []]
    skills = []
    for calls in seen:
        progress = lambda i, n, calls=calls: calls.append((i, n))  # noqa: E731
        skills.append(tb.learn(demo, budget=BUDGET, preprocess=FAST, n_jobs=2, progress=progress))
        if calls is seen[0]:
            first = _pids()
    assert len(first) == 2 and os.getpid() not in first
    assert _pids() == first  # the second call ran in the same two processes
    total = 2 * BUDGET
    for calls in seen:
        done = [i for i, _ in calls]
        assert done == sorted(done) and calls[-1] == (total, total)
        assert {n for _, n in calls} == {total}
    for a, b in zip(*(s.dimensions for s in skills), strict=True):
        assert (a.pattern, a.nfs) == (b.pattern, b.nfs)
        assert a.alpha_z == pytest.approx(b.alpha_z, rel=1e-12)
    serial = tb.learn(demo, budget=BUDGET, preprocess=FAST, n_jobs=1)
    for a, b in zip(skills[0].dimensions, serial.dimensions, strict=True):
        np.testing.assert_allclose(a.weights, b.weights, rtol=1e-9, atol=1e-12)
    shutdown_workers()
    assert _workers._POOL is None


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="reads /proc")
def test_shutdown_workers_stops_them_and_learn_starts_new_ones() -> None:
    demo = _demo()
    tb.learn(demo, budget=BUDGET, preprocess=FAST, n_jobs=2)
    first = _pids()
    assert len(first) == 2 and all(_running(p) for p in first)  # they outlive the call
    assert shutdown_workers() is True
    assert _pids() == set() and not any(_running(p) for p in first)
    assert shutdown_workers() is False  # none running: nothing to do
    tb.learn(demo, budget=BUDGET, preprocess=FAST, n_jobs=2)
    again = _pids()
    assert len(again) == 2 and not again & first and all(_running(p) for p in again)
    assert shutdown_workers() is True
    assert not any(_running(p) for p in again)
