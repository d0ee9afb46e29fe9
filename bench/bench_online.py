"""Online stepping at 1 kHz, nfs = 200, 7 dimensions: dmp-toolbox's Executor vs movement_primitives.

    .venv/bin/python bench/bench_online.py [--repeats 7]

Time per control step (dt = 1 ms) over a whole movement of 1 s, median over repeats, in one run
so that the ratios are fair on a shared machine. Ours: ``toolbox.execution.Executor`` over seven
fitted scalar DMPs (the columns x, y, z, qw, qx, qy, qz), nominal steps, steps while a moved goal
is being filtered in, steps with phase stopping; and over three scalar DMPs (x, y, z) with a
quaternion DMP for qw..qz (``QuaternionPart``, the position + quaternion skill). Peers:
movement_primitives 0.9.1 ``DMP.step`` (7 dimensions, RK4 in Cython) and ``CartesianDMP.step``
(position + quaternion), both with 200 weights per dimension and an integration step of 1 ms.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from collections.abc import Callable

import numpy as np
from movement_primitives.dmp import DMP, CartesianDMP

from toolbox.dmp import DiscreteDMP, DiscreteQuaternionDMP
from toolbox.execution import Executor
from toolbox.execution.orientation import QuaternionPart

NFS, DT, DURATION = 200, 1e-3, 1.0
NAMES = ("x", "y", "z", "qw", "qx", "qy", "qz")


def demo() -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, DURATION, 1001)
    u = t / DURATION
    ramp = u**3 * (10 - 15 * u + 6 * u**2)
    pos = np.column_stack([0.4 + 0.2 * ramp, 0.1 * np.sin(np.pi * u), 0.3 - 0.1 * ramp])
    half = 0.5 * np.pi / 2 * ramp  # a quarter turn about z
    quat = np.column_stack([np.cos(half), 0.0 * u, 0.0 * u, np.sin(half)])
    quat[:, 1] = 0.02 * np.sin(np.pi * u)  # keep every column moving
    quat[:, 2] = 0.02 * np.sin(2 * np.pi * u)
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    return t, np.hstack([pos, quat])


def per_step(run: Callable[[], int]) -> tuple[float, float]:
    """Wall-clock and CPU time per step [us] of one ``run`` (which returns its step count)."""
    t0, c0 = time.perf_counter(), time.process_time()
    n = run()
    return (time.perf_counter() - t0) / n * 1e6, (time.process_time() - c0) / n * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    t, Y = demo()
    n_steps = round(DURATION / DT)
    models = [DiscreteDMP(25.0, NFS).fit(t, Y[:, i], name=n) for i, n in enumerate(NAMES)]

    def ours() -> int:
        ex = Executor(models)
        for _ in range(n_steps):
            ex.step(DT)
        return n_steps

    quat = DiscreteQuaternionDMP(25.0, NFS).fit(t, Y[:, 3:])

    def ours_quaternion() -> int:
        ex = Executor(models[:3], orientation=QuaternionPart(quat))
        for _ in range(n_steps):
            ex.step(DT)
        return n_steps

    def ours_goal_moving() -> int:
        ex = Executor(models, goal_gain=2.0)  # slow filter: the goal moves during all steps
        ex.set_goal({"x": 0.7, "z": 0.1})
        for _ in range(n_steps):
            ex.step(DT)
        return n_steps

    def ours_phase_stopping() -> int:
        ex = Executor(models)
        for _ in range(n_steps):
            ex.step(DT, error=0.002)
        return n_steps

    mp = DMP(n_dims=7, execution_time=DURATION, dt=DT, n_weights_per_dim=NFS, int_dt=DT)
    mp.imitate(t, Y)
    mp.configure(start_y=Y[0], goal_y=Y[-1])

    def peer() -> int:
        mp.reset()
        y, yd = Y[0].copy(), np.zeros(7)
        for _ in range(n_steps):
            y, yd = mp.step(y, yd)
        return n_steps

    cart = CartesianDMP(execution_time=DURATION, dt=DT, n_weights_per_dim=NFS, int_dt=DT)
    cart.imitate(t, Y)
    cart.configure(start_y=Y[0], goal_y=Y[-1])

    def peer_cartesian() -> int:
        cart.reset()
        y, yd = Y[0].copy(), np.zeros(6)
        for _ in range(n_steps):
            y, yd = cart.step(y, yd)
        return n_steps

    # warm-up, then interleave the contenders
    for run in (ours, ours_quaternion, peer, peer_cartesian):
        run()
    results: dict[str, list[tuple[float, float]]] = {}
    contenders = {
        "toolbox Executor, nominal": ours,
        "toolbox Executor, x y z + quaternion DMP": ours_quaternion,
        "toolbox Executor, goal moving": ours_goal_moving,
        "toolbox Executor, phase stopping": ours_phase_stopping,
        "movement_primitives DMP.step (7-D)": peer,
        "movement_primitives CartesianDMP.step": peer_cartesian,
    }
    for _ in range(args.repeats):
        for name, run in contenders.items():
            results.setdefault(name, []).append(per_step(run))
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, load average "
        f"{os.getloadavg()[0]:.1f}, Python {platform.python_version()}"
    )
    print(
        f"7 dimensions, nfs = {NFS}, dt = {DT * 1e3:g} ms, {n_steps} steps per run, "
        f"median of {args.repeats} runs (wall clock; CPU time of this process)"
    )
    ref = statistics.median(w for w, _ in results["toolbox Executor, nominal"])
    for name, values in results.items():
        wall = statistics.median(w for w, _ in values)
        cpu = statistics.median(c for _, c in values)
        print(
            f"  {name:40s} {wall:8.2f} us/step wall  {cpu:8.2f} us/step CPU   "
            f"x{wall / ref:6.2f} of ours (nominal)"
        )


if __name__ == "__main__":
    main()
