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

Agreement between two versions of the toolbox (weights, rollouts and epsilon of discrete and
rhythmic fits, the period given and estimated, LWR and ridge, on this demonstration and five
others of other T, nfs, period and alpha_z)::

    PYTHONPATH=<old checkout> .venv/bin/python bench/bench_dmp.py --save-agreement old.npz
    .venv/bin/python bench/bench_dmp.py --check-agreement old.npz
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


def agreement_signals() -> list[tuple[str, np.ndarray, np.ndarray, int, float]]:
    """(name, t, y, nfs, alpha_z): the bench's rhythmic demonstration and five others."""
    rng = np.random.default_rng(7)
    t, _, rhythmic = demos()
    out = [("bench", t, rhythmic, NFS, ALPHA)]
    settings = [  # T, duration [s], period [s], nfs, alpha_z
        (3000, 6.0, 0.8, 50, 10.0),
        (600, 20.0, 2.7, 120, 40.0),
        (20000, 8.0, 1.1, 300, 5.0),
        (250, 8.3, 1.9, 25, 25.0),
        (5000, 12.0, 3.1, 80, 0.5),
    ]
    for i, (size, duration, period, nfs, alpha) in enumerate(settings):
        ti = np.linspace(0.0, duration, size) + 0.37
        w = 2 * np.pi / period
        yi = 0.1 + 0.3 * np.sin(w * ti) + 0.08 * np.cos(3 * w * ti + 0.2) + 0.01 * ti
        out.append((f"signal{i}", ti, yi + 0.002 * rng.standard_normal(size), nfs, alpha))
    return out


def agreement_results() -> dict[str, np.ndarray]:
    """Weights, rollouts (y, yd, ydd) and epsilon of the fits of :func:`agreement_signals`."""
    res: dict[str, np.ndarray] = {}
    for name, t, y, nfs, alpha in agreement_signals():
        period = estimate_period(t, y).period
        models: dict[str, tb.DiscreteDMP | RhythmicDMP] = {}
        for reg in ("lwr", "ridge"):
            models[f"{name}/{reg}/rhythmic, period estimated"] = RhythmicDMP(
                alpha, nfs, regression=reg
            )
            models[f"{name}/{reg}/rhythmic, period given"] = RhythmicDMP(
                alpha, nfs, period=1.01 * period, regression=reg
            )
            models[f"{name}/{reg}/discrete"] = tb.DiscreteDMP(alpha, nfs, regression=reg)
        for key, model in models.items():
            model.fit(t, y)
            out = model.rollout()
            res[f"{key}/weights"] = np.asarray(model.weights_)
            res[f"{key}/rollout"] = np.stack([out.y, out.yd, out.ydd])
            res[f"{key}/epsilon"] = np.array([tb.epsilon(model, t, y)])
            other = model.rollout(t=np.linspace(t[0], 1.3 * t[-1], 777), goal=0.5, amplitude=1.2)
            res[f"{key}/rollout, new goal and grid"] = np.stack([other.y, other.yd, other.ydd])
    return res


def check_agreement(path: str, rtol: float = 1e-9) -> None:
    """Print the largest relative difference of each quantity from those saved in ``path``."""
    saved, now = np.load(path), agreement_results()
    worst: dict[str, float] = {}
    for key in saved.files:
        a, b = saved[key], now[key]
        kind = key.rsplit("/", 1)[1]
        finite = np.isfinite(a)
        if not finite.all():
            print(
                f"  {key}: {np.count_nonzero(~finite)} saved values not finite, now "
                f"{np.count_nonzero(~np.isfinite(b))}; compared where they are"
            )
        # relative to each array's (each row's: y, yd, ydd) largest finite magnitude
        scale = np.max(np.abs(np.where(finite, a, 0.0)), axis=-1, keepdims=True)
        diff = np.where(finite, np.abs(a - b), 0.0)
        rel = float(np.max(diff / np.maximum(scale, 1e-300)))
        worst[kind] = max(worst.get(kind, 0.0), rel)
    for kind, rel in worst.items():
        print(f"  {kind:<28} largest relative difference {rel:.2e}")
    verdict = "agree" if max(worst.values()) <= rtol else "DIFFER"
    print(
        f"{len(saved.files)} arrays over {len(agreement_signals())} signals: {verdict} "
        f"(rtol {rtol:g})"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--save-agreement", metavar="FILE", help="save the results to compare")
    parser.add_argument("--check-agreement", metavar="FILE", help="compare with saved results")
    args = parser.parse_args()
    if args.save_agreement:
        np.savez(args.save_agreement, **agreement_results())
        return
    if args.check_agreement:
        check_agreement(args.check_agreement)
        return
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
