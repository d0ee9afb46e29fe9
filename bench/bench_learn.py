"""Speed of ``learn`` on a 3-D, 10 s demonstration recorded at 30 Hz.

The demonstration is resampled to 1 kHz by the default preprocessing (5 Hz Butterworth, spline), so
each dimension is learned on 10,001 samples with the default budget of 40 evaluations. Runs the
same job in worker processes (``n_jobs=None``, the default) and in this process (``n_jobs=1``),
interleaved, and prints the median wall times and their ratio.

    .venv/bin/python bench/bench_learn.py [--repeats 3] [--budget 40]

With ``--against DIR`` it compares instead this checkout with another one (e.g. the code before
the search was made faster: ``git worktree add /tmp/base 2e64be6``): each measurement is one
fresh process (``PYTHONPATH`` set to the checkout) that learns the demonstration once to warm up
and then times one ``learn`` with ``n_jobs`` as given (``--n-jobs 0``: the default, one worker
per dimension); the two checkouts alternate, and the medians and their ratio are printed, with
each checkout's skill.

    .venv/bin/python bench/bench_learn.py --against /tmp/base --repeats 5 [--n-jobs 1]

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


def child(n_jobs: int | None, budget: int) -> None:
    """One timed learn() after a warm-up; prints the wall time and the skill (for --against)."""
    demo = camera_demo()
    tb.learn(demo, budget=budget, n_jobs=n_jobs)
    t0 = time.perf_counter()
    skill = tb.learn(demo, budget=budget, n_jobs=n_jobs)
    print(f"{time.perf_counter() - t0:.6f}")
    print(skill.describe())


def against(other: str, repeats: int, n_jobs: int, budget: int) -> None:
    import subprocess
    import sys
    from pathlib import Path

    here = str(Path(__file__).resolve().parent.parent)
    checkouts = {"this checkout": here, "other": str(Path(other).resolve())}
    times: dict[str, list[float]] = {k: [] for k in checkouts}
    skills: dict[str, str] = {}
    for _ in range(repeats):
        for label, root in checkouts.items():
            env = dict(os.environ, PYTHONPATH=root)
            out = subprocess.run(
                [sys.executable, __file__, "--child", "--n-jobs", str(n_jobs),
                 "--budget", str(budget)],
                env=env, capture_output=True, text=True, check=True, cwd=root,
            ).stdout.splitlines()  # fmt: skip
            times[label].append(float(out[0]))
            skills[label] = "\n".join(out[1:])
            print(f"{label:14s} {float(out[0]):6.2f} s", flush=True)
    for label, root in checkouts.items():
        med = statistics.median(times[label])
        runs = ", ".join(f"{x:.2f}" for x in times[label])
        print(f"{label} ({root}): median {med:.2f} s (runs: {runs})\n{skills[label]}")
    ratio = statistics.median(times["other"]) / statistics.median(times["this checkout"])
    print(f"speed-up of this checkout over the other: {ratio:.2f}x (n_jobs={n_jobs or None})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--budget", type=int, default=40)
    parser.add_argument("--study", action="store_true", help="the wrong-pattern study instead")
    parser.add_argument("--against", default=None, help="compare with the checkout in this dir")
    parser.add_argument("--n-jobs", type=int, default=0, help="--against: n_jobs (0: default)")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args.n_jobs or None, args.budget)
        return
    if args.against:
        against(args.against, args.repeats, args.n_jobs, args.budget)
        return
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
