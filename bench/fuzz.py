"""A longer fuzz run of the suite's property-based tests: many more generated inputs, any seed.

Runs ``tests/test_properties.py`` and the robot-configuration property of
``tests/test_robot_config_checks.py`` with ``--examples`` inputs per property (the suite uses 25
with a fixed seed) and prints, per property, how many inputs were tried, how they ended (accepted,
or refused with which ToolboxError) and whether any raised another exception (a failure: the run
exits 1 and hypothesis prints the smallest such input). Usage::

    PYTHONPATH=. .venv/bin/python bench/fuzz.py [--examples 500] [--seed 1]
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGETS = [
    "tests/test_properties.py",
    "tests/test_robot_config_checks.py::test_mutated_configs_load_or_raise_a_toolbox_error",
]


def main() -> int:
    """Run the fuzz; returns 0 if no property found an unhandled exception."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=500, help="inputs per property (500)")
    parser.add_argument("--seed", type=int, default=1, help="hypothesis seed (1)")
    args = parser.parse_args()
    env = dict(os.environ)
    env.update(
        DMP_TOOLBOX_FUZZ_EXAMPLES=str(args.examples),
        DMP_TOOLBOX_FUZZ_RANDOM="1",
        PYTHONPATH=str(ROOT) + os.pathsep + env.get("PYTHONPATH", ""),
        MUJOCO_GL=env.get("MUJOCO_GL", "egl"),
        MPLBACKEND="Agg",
    )
    command = [
        sys.executable, "-m", "pytest", *TARGETS, "-q", "-n", "0", "-p", "no:cacheprovider",
        "--hypothesis-show-statistics", f"--hypothesis-seed={args.seed}",
        "-o", "filterwarnings=ignore",
    ]  # fmt: skip
    start = time.perf_counter()
    run = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    print(
        f"fuzz: {args.examples} examples per property, seed {args.seed}; "
        f"{platform.machine()} {platform.python_version()}, {os.cpu_count()} cores; "
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; {wall:.0f} s"
    )
    current = None
    for line in run.stdout.splitlines():
        name = re.match(r"^tests/\S+::(\S+):$", line)
        if name:
            current = name.group(1)
            print(f"\n{current}")
            continue
        counts = re.search(r"(\d+) passing, (\d+) failing, and (\d+) invalid", line)
        if counts and current:
            print(
                f"  {counts.group(1)} inputs ended in a result or a ToolboxError, "
                f"{counts.group(2)} in another exception ({counts.group(3)} invalid draws)"
            )
        event = re.match(r"^\s+\* ([\d.]+)%, (.*)$", line)
        if event and current:
            print(f"  {event.group(1):>6}%  {event.group(2)}")
    summary = [line for line in run.stdout.splitlines() if re.search(r"passed|failed", line)]
    print("\n" + (summary[-1] if summary else run.stdout[-2000:]))
    if run.returncode not in (0,):
        print(run.stdout[-6000:], run.stderr[-2000:], sep="\n")
    return 0 if run.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
