"""Run the paper's experiments at their full settings, one after the other, and time them.

    MUJOCO_GL=egl .venv/bin/python bench/bench_experiments.py [OUT_DIR] [--budget 40]

For each experiment (``dmp-toolbox demo capture|whiteboard|stack|wrong-pattern``) it prints the
wall-clock time, its ratio to the 5-minute limit of ``scripts/run.sh`` and the numbers of the
experiment's success criteria, and writes the report folders into OUT_DIR (default
``out/bench_experiments``). The figures are on docs/benchmarks/experiments.rst.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

from toolbox.experiments import (
    ExperimentSettings,
    run_capture,
    run_stacking,
    run_whiteboard,
    run_wrong_patterns,
)

LIMIT_S = 300.0  # the time limit of scripts/run.sh (demo capture) [s]


def main() -> None:
    """Run, time and summarise every experiment."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("out", nargs="?", default="out/bench_experiments")
    parser.add_argument("--budget", type=int, default=40)
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name, fn in (
        ("capture (bundled video)", run_capture),
        ("whiteboard", run_whiteboard),
        ("stack", run_stacking),
        ("wrong-pattern", run_wrong_patterns),
    ):
        start = time.perf_counter()
        result = fn(out / name.split()[0], ExperimentSettings(budget=args.budget, seed=0))
        wall = time.perf_counter() - start
        if name.startswith("capture"):
            o = result.outcome
            measured = f"coverage {100 * o.coverage:.1f}%, MuJoCo {o.run.verdict()}"
        elif name == "whiteboard":
            cov = ", ".join(f"mode {m} {100 * c:.1f}%" for m, c in result.coverages.items())
            measured = f"patterns {result.patterns_right}/{result.n_dimensions}, coverage {cov}"
        elif name == "stack":
            worst = max((max(e) for e in result.errors.values()), default=float("nan"))
            measured = (
                f"discrete {result.discrete}/{len(result.rows)}, stacked {result.stacked}, "
                f"worst box error {1e3 * worst:.1f} mm"
            )
        else:
            measured = "; ".join(
                f"mode {m}: coverage right {100 * c.right.coverage:.0f}% / wrong "
                f"{100 * c.wrong.coverage:.0f}%"
                for m, c in result.cases.items()
            )
        line = (
            f"{name:20s} {wall:7.1f} s  ({wall / LIMIT_S:.2f} of 5 min)  "
            f"success criteria {'met' if result.passed else 'NOT met'}: {measured}"
        )
        print(line, flush=True)
    print(f"load average at the end: {os.getloadavg()[0]:.1f} (2 cores)")


if __name__ == "__main__":
    main()
