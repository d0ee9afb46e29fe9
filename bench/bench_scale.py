"""A library learned at scale: serial against 2 Dask workers, and Dask's cost per task.

``--n`` short demonstrations (default 1,000: 1 s at 30 Hz, one column, a minimum-jerk sweep or a
wipe with 1 mm noise, seeded), each learned into its own skill with ``budget`` evaluations (default
5) by :func:`toolbox.library_batch.learn_library`: once in this process (``workers=0``) and once
on a LocalCluster of 2 single-threaded workers (started before the clock, as a lab's cluster would
be). Prints both wall times, their ratio, whether the skill files are byte-identical, and, to size
a larger cluster: the scheduler's overhead per task (``--noop`` no-op tasks through the same
client), the bytes sent per recording (pickled) and the learning time per recording.

    .venv/bin/python bench/bench_scale.py [--n 1000] [--budget 5] [--noop 2000]
"""

from __future__ import annotations

import argparse
import os
import pickle
import tempfile
import time
from pathlib import Path

import numpy as np

import toolbox as tb
from toolbox.library_batch import learn_library


def demos(n: int) -> dict[str, tb.Demonstration]:
    rng = np.random.default_rng(12)
    t = np.arange(0.0, 1.0 + 1e-9, 1.0 / 30.0)
    s = t / t[-1]
    out = {}
    for i in range(n):
        if i % 2 == 0:
            y = rng.uniform(0.1, 0.4) * (10 * s**3 - 15 * s**4 + 6 * s**5)
        else:
            y = rng.uniform(0.02, 0.08) * np.sin(2 * np.pi * t / rng.uniform(0.2, 0.3))
        out[f"rec{i:05d}"] = tb.Demonstration(t, y + rng.normal(0.0, 0.001, t.size), ("x",))
    return out


def _noop(i: int) -> int:
    return i


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1000)
    parser.add_argument("--budget", type=int, default=5)
    parser.add_argument("--noop", type=int, default=2000)
    args = parser.parse_args()
    from distributed import Client, LocalCluster

    batch = demos(args.n)
    print(f"{args.n} recordings, budget {args.budget}, {os.cpu_count()} CPUs, "
          f"load average at start {os.getloadavg()[0]:.1f}", flush=True)  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        serial = learn_library(batch, Path(tmp) / "serial", workers=0, budget=args.budget)
        t_serial = time.perf_counter() - t0
        print(f"serial: {t_serial:.1f} s ({t_serial / args.n * 1e3:.0f} ms a recording), "
              f"load {os.getloadavg()[0]:.1f}", flush=True)  # fmt: skip
        with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
            with Client(cluster) as client:
                client.run(lambda: __import__("toolbox.learning"))  # warm the workers' imports
                t0 = time.perf_counter()
                dask = learn_library(batch, Path(tmp) / "dask", client=client, budget=args.budget)
                t_dask = time.perf_counter() - t0
                print(f"2 Dask workers: {t_dask:.1f} s, load {os.getloadavg()[0]:.1f}", flush=True)
                t0 = time.perf_counter()
                client.gather(client.map(_noop, range(args.noop), pure=False))
                per_task = (time.perf_counter() - t0) / args.noop
        same = all(
            (Path(tmp) / "serial" / f"{n}.json").read_bytes()
            == (Path(tmp) / "dask" / f"{n}.json").read_bytes()
            for n in batch
        )
    sent = np.mean([len(pickle.dumps(d)) for d in list(batch.values())[:50]])
    print(f"speed-up of 2 workers: {t_serial / t_dask:.2f}x; skills identical: {same}; "
          f"failed: serial {len(serial.failed)}, dask {len(dask.failed)}")  # fmt: skip
    print(f"Dask overhead per task (no-op tasks, {args.noop}): {per_task * 1e3:.2f} ms; "
          f"bytes sent per recording (pickled Demonstration): {sent:.0f}; learning per "
          f"recording (serial): {t_serial / args.n * 1e3:.0f} ms")  # fmt: skip


if __name__ == "__main__":
    main()
