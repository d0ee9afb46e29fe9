"""Fit + rollout (+ epsilon) for T = 10,000 samples and nfs = 200: dmp-toolbox vs pydmps 0.2 and
movement_primitives 0.9.1, discrete and rhythmic, interleaved in one run; medians of repeats.

    .venv/bin/python bench/bench_dmp.py [--repeats 9]

The peers come with the ``bench`` extra (``bash scripts/setup.sh dev``). movement_primitives has no
rhythmic DMP: on the rhythmic demonstration it runs its discrete DMP (the only one it has).

The rhythmic fit is timed twice: with the period given, and with the period estimated from the
demonstration by :func:`toolbox.dmp.period.estimate_period` (what :class:`RhythmicDMP` does by
default, and what a user gets); neither peer estimates a period (pydmps takes the whole
demonstration as one period). ``estimate_period`` is also timed alone. The period-estimated fit
and the two peers are then timed again in more interleaved rounds, in wall and in CPU time, and
the ratio (faster peer over toolbox) is given per round: its median, lowest and highest.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np
import pydmps.dmp_discrete
import pydmps.dmp_rhythmic
from movement_primitives.dmp import DMP

import toolbox as tb
from toolbox.dmp import FitObjective, RhythmicDMP
from toolbox.dmp.period import estimate_period

T, NFS, ALPHA = 10_000, 200, 25.0
PERIOD = 1.25


def demos() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.linspace(0.0, 10.0, T)
    u = t / t[-1]
    discrete = (
        0.1
        + 0.4 * u**3 * (10 - 15 * u + 6 * u**2)
        + 0.05 * np.sin(3 * np.pi * u) * np.sin(np.pi * u)
    )
    w = 2 * np.pi / PERIOD
    rhythmic = 0.3 + 0.2 * np.sin(w * t) + 0.05 * np.sin(2 * w * t + 0.4)
    return t, discrete, rhythmic


def ours_discrete(t: np.ndarray, y: np.ndarray) -> float:
    return tb.epsilon(tb.DiscreteDMP(ALPHA, NFS).fit(t, y), t, y)


def ours_rhythmic(t: np.ndarray, y: np.ndarray) -> float:
    return tb.epsilon(RhythmicDMP(ALPHA, NFS, period=PERIOD).fit(t, y), t, y)


def ours_rhythmic_estimated(t: np.ndarray, y: np.ndarray) -> float:
    return tb.epsilon(RhythmicDMP(ALPHA, NFS).fit(t, y), t, y)


def pydmps_discrete(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    dmp = pydmps.dmp_discrete.DMPs_discrete(n_dmps=1, n_bfs=NFS, dt=1.0 / T, ay=np.array([ALPHA]))
    dmp.imitate_path(y_des=y[None, :])
    return dmp.rollout()[0]


def pydmps_rhythmic(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    dmp = pydmps.dmp_rhythmic.DMPs_rhythmic(
        n_dmps=1, n_bfs=NFS, dt=2 * np.pi / T, ay=np.array([ALPHA])
    )
    dmp.imitate_path(y_des=y[None, :])
    return dmp.rollout()[0]


def mp_discrete(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    dmp = DMP(
        n_dims=1,
        execution_time=float(t[-1]),
        dt=float(t[1] - t[0]),
        n_weights_per_dim=NFS,
        alpha_y=ALPHA,
        beta_y=ALPHA / 4,
    )
    dmp.imitate(t, y[:, None])
    return dmp.open_loop()[1]


def timed_rounds(
    jobs: dict[str, Callable[[], object]],
    repeats: int,
    clock: Callable[[], float] = time.perf_counter,
) -> dict[str, list[float]]:
    """Each job's time [ms] in each of ``repeats`` rounds; a round runs every job once."""
    times: dict[str, list[float]] = {k: [] for k in jobs}
    for _ in range(repeats):  # interleaved: every library once per round
        for name, job in jobs.items():
            start = clock()
            job()
            times[name].append(1e3 * (clock() - start))
    return times


def median_ms(
    jobs: dict[str, Callable[[], object]],
    repeats: int,
    clock: Callable[[], float] = time.perf_counter,
) -> dict[str, float]:
    """Each job's median time over ``repeats`` interleaved rounds [ms]."""
    return {k: statistics.median(v) for k, v in timed_rounds(jobs, repeats, clock).items()}


def round_ratios(times: dict[str, list[float]], peers: tuple[str, str], ours: str) -> list[float]:
    """Per round, the faster peer's time over ours (the load changes less within a round)."""
    a, b, o = times[peers[0]], times[peers[1]], times[ours]
    return [min(x, y) / z for x, y, z in zip(a, b, o, strict=True)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9)
    args = parser.parse_args()
    t, yd, yr = demos()
    obj_d, obj_r = FitObjective("discrete", t, yd), FitObjective("rhythmic", t, yr, period=PERIOD)
    obj_r(ALPHA, NFS)  # fills the per-nfs cache, as the BO's repeated calls do
    grid = np.geomspace(0.01, 50, 32)
    rng = np.random.default_rng(0)
    jobs = {
        "toolbox discrete (fit+rollout+epsilon)": lambda: ours_discrete(t, yd),
        "pydmps discrete (imitate+rollout)": lambda: pydmps_discrete(t, yd),
        "movement_primitives discrete (imitate+open_loop)": lambda: mp_discrete(t, yd),
        "toolbox rhythmic (fit+rollout+epsilon)": lambda: ours_rhythmic(t, yr),
        "pydmps rhythmic (imitate+rollout)": lambda: pydmps_rhythmic(t, yr),
        "movement_primitives on the rhythmic demo (imitate+open_loop)": lambda: mp_discrete(t, yr),
        "toolbox rhythmic, period estimated (fit+rollout+epsilon)": lambda: ours_rhythmic_estimated(
            t, yr
        ),
        "toolbox estimate_period alone": lambda: estimate_period(t, yr),
        "toolbox FitObjective discrete, one call": lambda: obj_d(float(rng.choice(grid)), NFS),
        "toolbox FitObjective rhythmic, one call": lambda: obj_r(float(rng.choice(grid)), NFS),
    }
    for job in jobs.values():  # warm up imports and caches
        job()
    ms = median_ms(jobs, args.repeats)
    width = max(map(len, ms))
    print(f"T = {T}, nfs = {NFS}, alpha_z = {ALPHA}; median of {args.repeats} interleaved rounds")
    for name, value in ms.items():
        print(f"  {name:<{width}}  {value:9.2f} ms")
    best_d = min(
        ms["pydmps discrete (imitate+rollout)"],
        ms["movement_primitives discrete (imitate+open_loop)"],
    )
    ours_d = ms["toolbox discrete (fit+rollout+epsilon)"]
    ours_r = ms["toolbox rhythmic (fit+rollout+epsilon)"]
    print(f"discrete: faster of the other two / toolbox = {best_d / ours_d:.1f}x")
    print(f"rhythmic: pydmps / toolbox = {ms['pydmps rhythmic (imitate+rollout)'] / ours_r:.1f}x")
    best_r = min(
        ms["pydmps rhythmic (imitate+rollout)"],
        ms["movement_primitives on the rhythmic demo (imitate+open_loop)"],
    )
    ours_e = ms["toolbox rhythmic, period estimated (fit+rollout+epsilon)"]
    print(f"rhythmic, period estimated: faster of the other two / toolbox = {best_r / ours_e:.1f}x")
    # the same comparison in CPU time (a loaded machine inflates short wall times the most), and
    # per round: the faster peer over the toolbox in each round, then the median of those ratios
    peers = (
        "pydmps rhythmic (imitate+rollout)",
        "movement_primitives on the rhythmic demo (imitate+open_loop)",
    )
    ours_name = "toolbox rhythmic, period estimated (fit+rollout+epsilon)"
    rhythmic_jobs = {k: jobs[k] for k in (*peers, ours_name)}
    for label, clock in (("wall", time.perf_counter), ("CPU", time.process_time)):
        times = timed_rounds(rhythmic_jobs, args.repeats, clock)
        ratios = round_ratios(times, peers, ours_name)
        med = {k: statistics.median(v) for k, v in times.items()}
        listed = ", ".join(f"{k.split(' (')[0]} {med[k]:.1f} ms" for k in rhythmic_jobs)
        print(
            f"rhythmic, period estimated, {label} time, {args.repeats} more rounds: {listed}; "
            f"faster peer / toolbox per round: median {statistics.median(ratios):.1f}x, "
            f"lowest {min(ratios):.1f}x, highest {max(ratios):.1f}x"
        )
    period = estimate_period(t, yr).period
    cpu = time.process_time()
    for _ in range(20):
        estimate_period(t, yr)
    cpu_ms = (time.process_time() - cpu) / 20 * 1e3
    print(
        f"estimate_period: {period:.6f} s (true {PERIOD} s), "
        f"{ms['toolbox estimate_period alone']:.2f} ms wall (median), "
        f"{cpu_ms:.2f} ms CPU (mean of 20)"
    )


if __name__ == "__main__":
    main()
