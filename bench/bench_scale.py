"""A library learned at scale: serial against 2 Dask workers, each from a fresh process.

``--n`` short demonstrations (default 1,000: 1 s at 30 Hz, one column, a minimum-jerk sweep or a
wipe with 1 mm noise, seeded), each learned into its own skill with ``budget`` evaluations (default
5) by :func:`toolbox.library_batch.learn_library`. Each side runs in a fresh Python process, timed
from its launch to its exit, so start-up is counted on both sides: the serial side imports the
toolbox and learns in its process (``workers=0``); the Dask side imports the toolbox, starts its
own LocalCluster of 2 single-threaded workers (``workers=2``, as ``dmp-toolbox library learn
--workers 2`` does), learns and shuts the cluster down. Same recordings, same seeds; the skill
files are compared byte for byte.

Prints both wall times, their ratio, each side's own breakdown (imports, cluster start-up, batch,
shut-down) and its CPU time (with its workers'), and, to size a larger cluster: Dask's overhead
per task (``--noop`` no-op tasks on a fresh 2-worker cluster), the bytes sent per recording and
per learned skill, and what an idle 2-worker cluster costs in CPU with Dask's defaults and with
the batch's settings (``LOCAL_CLUSTER_CONFIG``).

    .venv/bin/python bench/bench_scale.py [--n 1000] [--budget 5] [--noop 2000] [--idle 20]
"""

from __future__ import annotations

import argparse
import json
import os
import pickle
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def demos(n: int) -> dict[str, object]:
    """``n`` seeded recordings, name -> Demonstration (half sweeps, half wipes)."""
    import toolbox as tb

    rng = np.random.default_rng(12)
    t = np.arange(0.0, 1.0 + 1e-9, 1.0 / 30.0)
    s = t / t[-1]
    out: dict[str, object] = {}
    for i in range(n):
        if i % 2 == 0:
            y = rng.uniform(0.1, 0.4) * (10 * s**3 - 15 * s**4 + 6 * s**5)
        else:
            y = rng.uniform(0.02, 0.08) * np.sin(2 * np.pi * t / rng.uniform(0.2, 0.3))
        out[f"rec{i:05d}"] = tb.Demonstration(t, y + rng.normal(0.0, 0.001, t.size), ("x",))
    return out


def side(n: int, budget: int, workers: int, folder: str) -> None:
    """One side of the comparison, in this (fresh) process; prints its breakdown as JSON."""

    t_start = time.perf_counter()
    from toolbox.library_batch import learn_library

    batch = demos(n)
    t_ready = time.perf_counter()
    result = learn_library(batch, folder, workers=workers, budget=budget)
    t_end = time.perf_counter()
    print(json.dumps({
        "imports_and_recordings": t_ready - t_start,
        "learn_library": t_end - t_ready,
        "batch": result.seconds,
        "cpu": time.process_time(),
        "failed": len(result.failed),
    }))  # fmt: skip


def _noop(i: int) -> int:
    return i


def noop_overhead(count: int) -> float:
    """Seconds per no-op task through a fresh 2-worker LocalCluster (the batch's settings)."""
    import dask
    from distributed import Client, LocalCluster

    from toolbox.library_batch import LOCAL_CLUSTER_CONFIG

    with dask.config.set(LOCAL_CLUSTER_CONFIG):
        with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
            with Client(cluster) as client:
                client.gather(client.map(_noop, range(50), pure=False))
                t0 = time.perf_counter()
                client.gather(client.map(_noop, range(count), pure=False))
                return (time.perf_counter() - t0) / count


def _cpu_now() -> float:
    use = resource.getrusage(resource.RUSAGE_SELF)
    return use.ru_utime + use.ru_stime


def idle_cost(seconds: float, config: dict[str, object]) -> tuple[float, float]:
    """Share of a core [-] an idle 2-worker LocalCluster takes: (client process, both workers)."""
    import dask
    from distributed import Client, LocalCluster

    with dask.config.set(config):
        with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
            with Client(cluster) as client:
                time.sleep(2.0)  # past the start-up
                c0, w0 = time.process_time(), client.run(_cpu_now)
                time.sleep(seconds)
                c1, w1 = time.process_time(), client.run(_cpu_now)
    return (c1 - c0) / seconds, sum(w1[k] - w0[k] for k in w1) / seconds


def run_side(n: int, budget: int, workers: int, folder: Path) -> tuple[float, dict[str, float]]:
    """Wall time of one side in a fresh process [s], and the breakdown it printed."""
    cmd = [sys.executable, __file__, "--side", str(workers), "--n", str(n),
           "--budget", str(budget), "--folder", str(folder)]  # fmt: skip
    before = _children_cpu()
    t0 = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stderr[-3000:]}")
    parts = json.loads(done.stdout.strip().splitlines()[-1])
    parts["cpu_all"] = _children_cpu() - before  # the process and its workers
    return wall, parts


def _children_cpu() -> float:
    """CPU time [s] (user + system) of the finished child processes, their own children too."""
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--n", type=int, default=1000)
    parser.add_argument("--budget", type=int, default=5)
    parser.add_argument("--noop", type=int, default=2000)
    parser.add_argument("--idle", type=float, default=20.0, help="seconds of the idle-cost probe")
    parser.add_argument("--side", type=int, default=None, help=argparse.SUPPRESS)
    parser.add_argument("--folder", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.side is not None:
        side(args.n, args.budget, args.side, args.folder)
        return

    print(f"{args.n} recordings, budget {args.budget}, {os.cpu_count()} CPUs, "
          f"load average at start {os.getloadavg()[0]:.1f}", flush=True)  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        walls, parts = {}, {}
        for label, workers in (("serial", 0), ("2 Dask workers", 2)):
            walls[label], parts[label] = run_side(args.n, args.budget, workers, Path(tmp) / label)
            p = parts[label]
            per = walls[label] / args.n * 1e3
            print(f"{label}: {walls[label]:.1f} s from launch to exit ({per:.0f} ms a "
                  f"recording): imports and recordings {p['imports_and_recordings']:.1f} s, "
                  f"learn_library {p['learn_library']:.1f} s (of which the batch "
                  f"{p['batch']:.1f} s), CPU {p['cpu_all']:.1f} s (of which this process "
                  f"{p['cpu']:.1f} s), failed "
                  f"{p['failed']:.0f}; load {os.getloadavg()[0]:.1f}", flush=True)  # fmt: skip
        a, b = (Path(tmp) / k for k in walls)
        names = sorted(q.name for q in a.glob("*.json"))
        same = names == sorted(q.name for q in b.glob("*.json")) and all(
            (a / q).read_bytes() == (b / q).read_bytes() for q in names
        )
        sample = sorted(a.glob("*.json"))[:50]
        text_bytes = np.mean([len(q.read_bytes()) for q in sample])
    per_task = noop_overhead(args.noop)
    from toolbox.library_batch import LOCAL_CLUSTER_CONFIG

    idle = {
        k: idle_cost(args.idle, c) for k, c in (("defaults", {}), ("batch", LOCAL_CLUSTER_CONFIG))
    }
    batch = list(demos(50).values())
    sent = np.mean([len(pickle.dumps(d)) for d in batch])
    ratio = walls["serial"] / walls["2 Dask workers"]
    cpu = parts["serial"]["cpu_all"] / parts["2 Dask workers"]["cpu_all"]
    print(f"speed-up of 2 workers: {ratio:.2f}x; skills identical: {same} ({len(names)} files); "
          f"CPU serial / CPU Dask: {cpu:.2f} (2x that is the speed-up on 2 idle cores without "
          "waiting)")  # fmt: skip
    print(f"Dask overhead per task (no-op tasks, {args.noop}): {per_task * 1e3:.2f} ms; "
          f"bytes sent per recording (pickled Demonstration): {sent:.0f}; bytes back per "
          f"skill (its file's text): {text_bytes:.0f}")  # fmt: skip
    for k, (c, w) in idle.items():
        print(f"idle 2-worker cluster over {args.idle:g} s, Dask's {k} settings: client process "
              f"{c * 100:.1f} % of a core, the two workers {w * 100:.1f} %")  # fmt: skip


if __name__ == "__main__":
    main()
