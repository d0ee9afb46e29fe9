"""Speed of ``learn`` on a 3-D, 10 s demonstration recorded at 30 Hz (issue 3's speed benchmark).

The demonstration is resampled to 1 kHz by the default preprocessing (5 Hz Butterworth, spline), so
each dimension is learned on 10,001 samples with the default budget of 40 evaluations. Runs the
same job in worker processes (``n_jobs=None``, the default) and in this process (``n_jobs=1``),
interleaved, and prints the median wall times and their ratio.

    .venv/bin/python bench/bench_learn.py [--repeats 3] [--budget 40]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

import toolbox as tb


def camera_demo(seed: int = 0) -> tb.Demonstration:
    """x: a sweep (discrete), y: a wipe with 6 strokes (rhythmic), z: a lift (discrete); 30 Hz."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 10.0 + 1e-9, 1.0 / 30.0)
    s = t / 10.0
    x = 0.2 + 0.4 * (10 * s**3 - 15 * s**4 + 6 * s**5)
    y = 0.5 + 0.08 * np.sin(2 * np.pi * t / 1.6) * np.clip(t / 0.8, 0.0, 1.0)
    z = 0.1 + 0.15 * np.sin(np.pi * s) ** 2 + 0.05 * s
    Y = np.column_stack([x, y, z]) + rng.normal(0.0, 0.001, (t.size, 3))  # 1 mm camera noise
    return tb.Demonstration(t, Y, ("x", "y", "z"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--budget", type=int, default=40)
    args = parser.parse_args()
    demo = camera_demo()
    print(f"demo: {demo}; budget {args.budget}; {os.cpu_count()} CPUs")
    tb.learn(demo, budget=5, n_jobs=1)  # warm-up: imports, JIT-free but caches
    times: dict[str, list[float]] = {"parallel (n_jobs=None)": [], "serial (n_jobs=1)": []}
    skill = None
    for _ in range(args.repeats):
        for label, n_jobs in (("parallel (n_jobs=None)", None), ("serial (n_jobs=1)", 1)):
            t0 = time.perf_counter()
            skill = tb.learn(demo, budget=args.budget, seed=0, n_jobs=n_jobs)
            times[label].append(time.perf_counter() - t0)
    assert skill is not None
    print(skill.describe())
    med = {k: statistics.median(v) for k, v in times.items()}
    for label, v in times.items():
        print(f"{label:24s} median {med[label]:6.2f} s  (runs: {', '.join(f'{x:.2f}' for x in v)})")
    par, ser = med["parallel (n_jobs=None)"], med["serial (n_jobs=1)"]
    print(f"speed-up of the worker processes: {ser / par:.2f}x; target 10 s: "
          f"{'met' if par <= 10.0 else 'NOT met'} ({par / 10.0:.2f} of the target)")  # fmt: skip


if __name__ == "__main__":
    main()
