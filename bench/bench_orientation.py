"""Orientation DMPs: dmp-toolbox's quaternion DMPs vs movement_primitives 0.9.1's CartesianDMP.

    .venv/bin/python bench/bench_orientation.py [--repeats 7]

Side by side in one run, on the same demonstrations (3 s at 1 kHz, 50 basis functions per
rotational dimension, alpha_z = 25, beta_z = alpha_z / 4 for both):

- a discrete turn: 90 degrees about z with a 17-degree wobble about x, at rest at both ends;
- speed: fit + rollout on the demo's grid, medians of interleaved rounds (movement_primitives:
  ``imitate`` + ``open_loop`` with its default Cython quaternion stepper, Euler at int_dt = 1 ms);
- reproduction: RMS and largest rotation angle between demo and rollout [deg]; the largest
  deviation of |q| from 1;
- generalisation: three new goal orientations, the angle between the rollout's last sample and
  the goal [deg];
- rhythmic: a +-20 degree wrist oscillation (movement_primitives has no periodic orientation
  DMP, so only the toolbox's figures).

movement_primitives' CartesianDMP carries a position part too; the position here is constant
and its cost is included in its timing (a few percent of it).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time
from collections.abc import Callable

import numpy as np
from movement_primitives.dmp import CartesianDMP
from scipy.spatial.transform import Rotation

from toolbox.dmp import DiscreteQuaternionDMP, RhythmicQuaternionDMP
from toolbox.dmp.quaternion import angle_between

ALPHA, NFS, RATE, DURATION = 25.0, 50, 1000.0, 3.0
GOALS = {
    "z 150 deg": Rotation.from_euler("z", 150, degrees=True),
    "xyz (40, -30, 60) deg": Rotation.from_euler("xyz", [40, -30, 60], degrees=True),
    "x -45 deg": Rotation.from_euler("x", -45, degrees=True),
}


def turn() -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, DURATION, round(DURATION * RATE) + 1)
    u = t / DURATION
    ramp = u**3 * (10 - 15 * u + 6 * u**2)
    rv = np.outer(ramp, [0.0, 0.0, math.pi / 2]) + np.outer(0.3 * np.sin(np.pi * u) ** 2, [1, 0, 0])
    return t, Rotation.from_rotvec(rv).as_quat(scalar_first=True)


def wrist() -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, 6.0, 6001)
    rv = np.outer(math.radians(20) * np.sin(2 * np.pi * t / 1.5), [1.0, 0.2, 0.0])
    rot = Rotation.from_rotvec(rv) * Rotation.from_euler("z", 30, degrees=True)
    return t, rot.as_quat(scalar_first=True)


def ours(t: np.ndarray, q: np.ndarray) -> tuple[DiscreteQuaternionDMP, np.ndarray]:
    dmp = DiscreteQuaternionDMP(ALPHA, NFS).fit(t, q)
    return dmp, dmp.rollout().y


def theirs(t: np.ndarray, q: np.ndarray) -> tuple[CartesianDMP, np.ndarray]:
    dmp = CartesianDMP(
        execution_time=float(t[-1]),
        dt=float(t[1] - t[0]),
        n_weights_per_dim=NFS,
        alpha_y=ALPHA,
        beta_y=ALPHA / 4,
    )
    y = np.hstack([np.zeros((t.size, 3)), q])  # pytransform3d quaternions are (w, x, y, z)
    dmp.imitate(t, y)
    dmp.configure(start_y=y[0], goal_y=y[-1])
    return dmp, dmp.open_loop()[1][:, 3:]


def median_ms(jobs: dict[str, Callable[[], object]], repeats: int) -> dict[str, float]:
    times: dict[str, list[float]] = {k: [] for k in jobs}
    for _ in range(repeats):
        for name, job in jobs.items():
            start = time.perf_counter()
            job()
            times[name].append(time.perf_counter() - start)
    return {k: 1e3 * statistics.median(v) for k, v in times.items()}


def report(name: str, q_demo: np.ndarray, q_out: np.ndarray) -> None:
    n = min(len(q_demo), len(q_out))
    ang = np.degrees(angle_between(q_demo[:n], q_out[:n]))
    norm = np.max(np.abs(np.linalg.norm(q_out, axis=1) - 1.0))
    print(
        f"  {name:<22} RMS {np.sqrt(np.mean(ang**2)):8.4f} deg   max {ang.max():8.4f} deg   "
        f"max | |q| - 1 | {norm:.1e}   (samples {len(q_out)} vs {len(q_demo)})"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    t, q = turn()
    print(f"load average {os.getloadavg()[0]:.1f}; T = {t.size}, nfs = {NFS}, alpha_z = {ALPHA}")
    jobs = {
        "toolbox DiscreteQuaternionDMP fit + rollout": lambda: ours(t, q),
        "movement_primitives CartesianDMP imitate + open_loop": lambda: theirs(t, q),
    }
    for job in jobs.values():
        job()
    ms = median_ms(jobs, args.repeats)
    width = max(map(len, ms))
    print(f"speed, median of {args.repeats} interleaved rounds:")
    for name, value in ms.items():
        print(f"  {name:<{width}}  {value:9.1f} ms")
    a, b = ms.values()
    print(f"  movement_primitives / toolbox = {b / a:.1f}x")

    print("reproduction of the 90-degree turn:")
    ours_dmp, ours_q = ours(t, q)
    mp_dmp, mp_q = theirs(t, q)
    report("toolbox", q, ours_q)
    report("movement_primitives", q, mp_q)
    report("toolbox, alpha_z = 10", q, DiscreteQuaternionDMP(10.0, NFS).fit(t, q).rollout().y)

    print("new goal orientations, angle of the last sample to the goal [deg]:")
    for label, rot in GOALS.items():
        g = rot.as_quat(scalar_first=True)
        end_ours = ours_dmp.rollout(goal=g).y[-1]
        mp_dmp.configure(start_y=np.r_[0, 0, 0, q[0]], goal_y=np.r_[0, 0, 0, g])
        end_mp = mp_dmp.open_loop()[1][-1, 3:]
        print(
            f"  {label:<22} toolbox {math.degrees(float(angle_between(end_ours, g))):8.4f}   "
            f"movement_primitives {math.degrees(float(angle_between(end_mp, g))):8.4f}"
        )

    tr, qr = wrist()
    start = time.perf_counter()
    rdmp = RhythmicQuaternionDMP(ALPHA, NFS).fit(tr, qr)
    out = rdmp.rollout().y
    elapsed = 1e3 * (time.perf_counter() - start)
    print(
        f"rhythmic +-20 degree wrist oscillation, T = {tr.size} (movement_primitives: none): "
        f"fit (period estimated: {rdmp.period_:.4f} s of 1.5) + rollout {elapsed:.1f} ms"
    )
    report("toolbox rhythmic", qr, out)


if __name__ == "__main__":
    main()
