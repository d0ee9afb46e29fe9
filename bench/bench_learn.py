"""Speed of ``learn`` on a 3-D, 10 s demonstration recorded at 30 Hz.

The demonstration is resampled to 1 kHz by the default preprocessing (5 Hz Butterworth, spline), so
each dimension is learned on 10,001 samples with the default budget of 40 evaluations. Runs the
same job in worker processes (``n_jobs=None``, the default) and in this process (``n_jobs=1``),
interleaved, and prints the median wall times and their ratio.

    .venv/bin/python bench/bench_learn.py [--repeats 3] [--budget 40]

With ``--study`` it measures instead the virtual generalisation on the 10 whiteboard
demonstrations (paper Sec. IV-A): each dimension with its right pattern and forced to the wrong
one, at fixed (alpha_z, nfs) = (10, 50), default preprocessing, the generalisations re-analysed
as recordings (``recording=``, as ``learn`` does). It prints Eq. 13 against the
reproduction's refit (the verdict), Eq. 13 against the learned weights (the paper's literal
reading) and the pattern re-analysis of the generalised trajectories.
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


def _model(pattern: str, t: np.ndarray, y: np.ndarray) -> object:
    from toolbox.dmp import DiscreteDMP, RhythmicDMP

    if pattern == "discrete":
        return DiscreteDMP(alpha_z=10.0, nfs=50).fit(t, y)
    try:
        return RhythmicDMP(alpha_z=10.0, nfs=50).fit(t, y)
    except tb.ToolboxError:  # forced on a motion without a period: one cycle, as learn() does
        return RhythmicDMP(alpha_z=10.0, nfs=50, period=float(t[-1] - t[0])).fit(t, y)


def study() -> None:
    from toolbox.datasets import whiteboard_demo
    from toolbox.learning import Preprocessing, preprocess, virtual_generalization

    truth = {1: {"x": "discrete", "y": "rhythmic"}, 2: {"x": "rhythmic", "y": "discrete"}}
    flip = {"discrete": "rhythmic", "rhythmic": "discrete"}
    head = "mode index dim | model     | min r (verdict) | min r (learned w) | generalised as"
    print(head + " | verified")
    counts = {True: [0, 0], False: [0, 0]}
    for mode in (1, 2):
        for index in range(5):
            raw = whiteboard_demo(mode, index)
            data = preprocess(raw, Preprocessing())[0]
            for name in ("x", "y"):
                y = data.column(name)
                rec = (raw.t, raw.column(name))
                for right in (True, False):
                    pattern = truth[mode][name] if right else flip[truth[mode][name]]
                    model = _model(pattern, data.t, y)
                    ver = virtual_generalization(pattern, model, data.t, y, recording=rec)
                    counts[right][0] += ver.verified
                    counts[right][1] += 1
                    seen = "/".join(sorted(set(ver.generalized_patterns)))
                    r_v, r_l = min(ver.similarities), min(ver.learned_similarities)
                    print(f"{mode:4d} {index:5d} {name:>3s} | {pattern:9s} | {r_v:15.9f} | "
                          f"{r_l:17.6f} | {seen:14s} | {ver.verified}")  # fmt: skip
    print(f"right pattern verified: {counts[True][0]}/{counts[True][1]}; "
          f"wrong pattern verified: {counts[False][0]}/{counts[False][1]}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--budget", type=int, default=40)
    parser.add_argument("--study", action="store_true", help="the wrong-pattern study instead")
    args = parser.parse_args()
    if args.study:
        study()
        return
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
