"""The worker processes of learn(): started once, reused by later calls, progress per call."""

from __future__ import annotations

import os

import numpy as np
import pytest

import toolbox as tb
from toolbox.learning import Preprocessing, _workers

FAST = Preprocessing(cutoff_hz=5.0, rate_hz=100.0)
BUDGET = 5


def _demo() -> tb.Demonstration:
    t = np.linspace(0.0, 2.0, 61)
    s = t / t[-1]
    ramp = 10 * s**3 - 15 * s**4 + 6 * s**5
    return tb.Demonstration(t, np.column_stack([0.1 + 0.2 * ramp, 0.3 - 0.1 * ramp]), ("x", "z"))


def _pids() -> set[int]:
    pool = _workers._POOL
    assert pool is not None
    return {p.pid for p in (pool.executor._processes or {}).values()}


def test_the_workers_are_reused_and_each_call_counts_its_own_progress() -> None:
    demo = _demo()
    _workers.shutdown_workers()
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
    _workers.shutdown_workers()
    assert _workers._POOL is None
