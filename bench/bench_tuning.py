"""Optimiser quality: BO at budget 40 against a dense grid and random search.

On 20 seeded demonstrations (10 discrete, 10 rhythmic; smooth, 1 kHz, 1.2-3 s), for the paper's
epsilon (Eq. 9-12, k = 1) in the paper's bounds:

* grid: the optimum over all 199 nfs x 60 log-spaced alpha_z in [0.01, 50] (11,940 evaluations);
* BO: ``toolbox.tuning.optimize`` with budget 40, seed 0 -- its best after the 40 search
  evaluations, and its result after the alpha_z scan and gradient polish;
* random: uniform in log alpha_z and in nfs, seeded, with 40 evaluations and with as many
  evaluations as BO used in total (search + scan + polish).

Prints one row per demonstration and a summary; ``--quick`` runs 4 demonstrations with a coarse
grid (a smoke test); ``--camera`` takes raw-recording-like signals instead
(``toolbox.datasets.pattern_family`` at 30 Hz with 1 mm noise, preprocessed as ``learn`` does).
``--peers`` instead compares, on the same demonstrations and at the same number of objective
calls as the toolbox's whole run (search, scans and polish), the toolbox's search with Optuna's TPE
(``TPESampler(seed=0)``, log alpha_z, integer nfs) and scikit-optimize's ``gp_minimize``
(log-uniform alpha_z, integer nfs, ``random_state=0``): quality against the dense grid, wall time
split into time inside the objective and the search's own overhead, the toolbox run first, then
Optuna, then scikit-optimize, per demonstration (``--grid-from`` reuses the grid optima).
``--parsimonious TOL [TOL ...]`` instead compares, on the same demonstrations, the paper's choice
with ``objective="parsimonious"`` at each tolerance (no grid); ``--speed`` times one call on a
10 s demonstration at 1 kHz per pattern. Usage::

    .venv/bin/python bench/bench_tuning.py [--quick] [--n 20] [--camera] [--out results.json]
    .venv/bin/python bench/bench_tuning.py --peers --grid-from results.json [--n 20]
    .venv/bin/python bench/bench_tuning.py --parsimonious 0.05 0.5
    .venv/bin/python bench/bench_tuning.py --speed
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import torch

from toolbox.dmp import FitObjective
from toolbox.tuning import optimize


def discrete_demo(rng: np.random.Generator, rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    duration = rng.uniform(1.2, 3.0)
    t = np.arange(0.0, duration + 0.5 / rate_hz, 1.0 / rate_hz)
    u = t / t[-1]
    start, goal = rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)
    ramp = u**3 * (10 - 15 * u + 6 * u**2)
    bump = rng.uniform(-0.1, 0.1) * np.sin(np.pi * u) ** 2 * np.sin(rng.integers(1, 4) * np.pi * u)
    return t, start + (goal - start) * ramp + bump


def rhythmic_demo(rng: np.random.Generator, rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    period = rng.uniform(0.4, 1.0)
    duration = rng.uniform(2.5, 4.0) * period
    t = np.arange(0.0, duration + 0.5 / rate_hz, 1.0 / rate_hz)
    w = 2 * np.pi / period
    a1, a2 = rng.uniform(0.03, 0.15), rng.uniform(0.0, 0.3)
    y = rng.uniform(-0.2, 0.2) + a1 * (np.sin(w * t) + a2 * np.sin(2 * w * t + rng.uniform(0, 6)))
    return t, y


def random_search(obj: FitObjective, n: int, seed: int) -> float:
    rng = np.random.default_rng(seed)
    alphas = np.exp(rng.uniform(np.log(0.01), np.log(50.0), n))
    nfs = rng.integers(2, 201, n)
    return min(obj(float(a), int(k)) for a, k in zip(alphas, nfs, strict=True))


def grid_optimum(obj: FitObjective, n_alpha: int, nfs_step: int) -> tuple[float, float, int]:
    best = (np.inf, 0.0, 0)
    for n in range(2, 201, nfs_step):
        for a in np.geomspace(0.01, 50.0, n_alpha):
            e = obj(float(a), n)
            if e < best[0]:
                best = (e, float(a), n)
    return best


def demonstrations(n: int, rate_hz: float) -> list[tuple[str, np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(2026)
    out = []
    for i in range(n):
        pattern = "discrete" if i % 2 == 0 else "rhythmic"
        t, y = (discrete_demo if pattern == "discrete" else rhythmic_demo)(rng, rate_hz)
        out.append((pattern, t, y))
    return out


def camera_demonstrations(n: int) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """Raw-recording-like signals: toolbox.datasets.pattern_family at 30 Hz with 1 mm noise,
    preprocessed as learn() does by default (Butterworth, spline to 1 kHz); true pattern."""
    from toolbox.datasets import pattern_family
    from toolbox.demonstration import Demonstration
    from toolbox.learning.preprocessing import Preprocessing, preprocess

    out = []
    # min_cycles=2.2: the signals of the documented runs (the family's default became 4 periods)
    for sig in pattern_family(n, seed=7, rate_hz=30.0, noise_m=0.001, min_cycles=2.2):
        demo, _ = preprocess(Demonstration(sig.t, sig.y), Preprocessing())
        out.append((sig.pattern, demo.t, demo.Y[:, 0]))
    return out


def parsimony(n_demo: int, rate_hz: float, tolerances: list[float]) -> None:
    print(f"{'demo':>4} {'pattern':>9} {'paper nfs':>9} " + " ".join(
        f"{'nfs@' + format(tol, 'g'):>8} {'eps ratio':>9} {'+evals':>6} {'cpu s':>5}"
        for tol in tolerances
    ))  # fmt: skip
    chosen: dict[float, list[int]] = {tol: [] for tol in tolerances}
    for i, (pattern, t, y) in enumerate(demonstrations(n_demo, rate_hz)):
        obj = FitObjective(pattern, t, y)
        paper = optimize(obj, budget=40, seed=0)
        cells = []
        for tol in tolerances:
            cpu = time.process_time()
            r = optimize(obj, budget=40, seed=0, objective="parsimonious", tolerance=tol)
            cpu = time.process_time() - cpu
            chosen[tol].append(r.nfs)
            cells.append(
                f"{r.nfs:>8} {r.epsilon / r.best_epsilon:>9.4f} "
                f"{r.n_evaluations - paper.n_evaluations:>6} {cpu:>5.2f}"
            )
        print(f"{i:>4} {pattern:>9} {paper.nfs:>9} " + " ".join(cells), flush=True)
    for tol, values in chosen.items():
        print(
            f"tolerance {tol:g}: median nfs {np.median(values):.0f} "
            f"(range {min(values)}-{max(values)})"
        )


class TimedObjective:
    """Counts the calls of an objective and the wall time spent inside it."""

    def __init__(self, obj: FitObjective) -> None:
        self.obj, self.calls, self.seconds, self.best = obj, 0, 0.0, np.inf

    def __call__(self, alpha_z: float, nfs: int) -> float:
        t0 = time.perf_counter()
        value = float(self.obj(float(alpha_z), int(nfs)))
        self.seconds += time.perf_counter() - t0
        self.calls += 1
        self.best = min(self.best, value)
        return value


def run_optuna(obj: FitObjective, n_calls: int, seed: int) -> TimedObjective:
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    timed = TimedObjective(obj)
    study = optuna.create_study(sampler=optuna.samplers.TPESampler(seed=seed))
    study.optimize(
        lambda trial: min(
            timed(
                trial.suggest_float("alpha_z", 0.01, 50.0, log=True),
                trial.suggest_int("nfs", 2, 200),
            ),
            1e300,
        ),
        n_trials=n_calls,
    )
    return timed


def run_skopt(obj: FitObjective, n_calls: int, seed: int) -> TimedObjective:
    import warnings

    from skopt import gp_minimize
    from skopt.space import Integer, Real

    timed = TimedObjective(obj)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "The objective has been evaluated at point ... before"
        gp_minimize(
            lambda x: min(timed(x[0], x[1]), 1e300),
            [Real(0.01, 50.0, prior="log-uniform"), Integer(2, 200)],
            n_calls=n_calls,
            random_state=seed,
        )
    return timed


def peers(n_demo: int, grid_from: str | None, coarse: bool, skopt_n: int | None) -> None:
    cached = {}
    if grid_from:
        with open(grid_from, encoding="utf-8") as fh:
            cached = {r["demo"]: r for r in json.load(fh)}
    print(
        f"{'demo':>4} {'pattern':>9} {'calls':>5} {'grid eps':>10} | {'toolbox':>8} {'optuna':>8} "
        f"{'skopt':>8} (epsilon / grid) | wall s = objective + overhead: "
        f"{'toolbox':>17} {'optuna':>17} {'skopt':>17}"
    )
    rows = []
    for i, (pattern, t, y) in enumerate(demonstrations(n_demo, 1000.0)):
        obj = FitObjective(pattern, t, y)
        w0 = time.perf_counter()
        r = optimize(obj, budget=40, seed=0)
        tb_wall = time.perf_counter() - w0
        assert r.timings is not None
        tb_obj = r.timings.search.objective_seconds + r.timings.polish.objective_seconds
        calls = r.n_evaluations
        walls, objs, bests = [tb_wall], [tb_obj], [r.epsilon]
        for runner in (run_optuna, run_skopt):
            if runner is run_skopt and skopt_n is not None and i >= skopt_n:
                walls.append(np.nan), objs.append(np.nan), bests.append(np.nan)
                continue
            w0 = time.perf_counter()
            timed = runner(obj, calls, 0)
            walls.append(time.perf_counter() - w0)
            objs.append(timed.seconds)
            bests.append(timed.best)
        old = cached.get(i)
        if old is not None and old["T"] == len(t) and old["pattern"] == pattern:
            grid = float(old["grid"])
        else:
            grid = grid_optimum(obj, *((12, 8) if coarse else (60, 1)))[0]
        ratios = [b / grid for b in bests]
        rows.append({"demo": i, "pattern": pattern, "calls": calls, "grid": grid,
                     "ratios": ratios, "walls": walls, "objective": objs,
                     "search": [r.timings.search._asdict(), r.timings.polish._asdict()],
                     "gp_fits": r.timings.gp_fits})  # fmt: skip
        pairs = zip(walls, objs, strict=True)
        cells = " ".join(f"{w:6.2f} = {o:4.2f} + {w - o:4.2f}" for w, o in pairs)
        print(
            f"{i:>4} {pattern:>9} {calls:>5} {grid:>10.4g} | "
            + " ".join(f"{x:>8.4f}" for x in ratios)
            + f"                  | {cells}",
            flush=True,
        )
    names = ("toolbox", "optuna TPE", "skopt gp_minimize")
    ratio = np.array([r["ratios"] for r in rows])
    walls = np.array([r["walls"] for r in rows])
    objs = np.array([r["objective"] for r in rows])
    for j, name in enumerate(names):
        ran = ~np.isnan(ratio[:, j])
        if not ran.any():
            continue
        ratio_j, walls_j, objs_j = ratio[ran, j], walls[ran, j], objs[ran, j]
        print(
            f"{name:>18}: within 1% of the grid {int((ratio_j <= 1.01).sum())}/{len(ratio_j)}, "
            f"median ratio {np.median(ratio_j):.4f}, worst {ratio_j.max():.4f}; wall "
            f"median {np.median(walls_j):.2f} s (objective {np.median(objs_j):.2f} s, "
            f"overhead {np.median(walls_j - objs_j):.2f} s)"
        )
    for j in (1, 2):
        ran = ~np.isnan(ratio[:, j])
        if not ran.any():
            continue
        not_worse = int((ratio[ran, 0] <= ratio[ran, j] + 1e-9).sum())
        print(
            f"toolbox vs {names[j]}: not worse on {not_worse}/{int(ran.sum())}; wall-time ratio "
            f"toolbox / peer (median of per-demo ratios) "
            f"{np.median(walls[ran, 0] / walls[ran, j]):.2f}"
        )


def speed() -> None:
    t = np.linspace(0.0, 10.0, 10001)
    signals = {
        "discrete": 0.3 * np.tanh(t - 5) + 0.02 * np.sin(2 * t),
        "rhythmic": 0.1 * np.sin(2 * np.pi * t / 1.3) + 0.02 * np.sin(4 * np.pi * t / 1.3 + 1),
    }
    for pattern, y in signals.items():
        obj = FitObjective(pattern, t, y)
        stamps: list[tuple[float, float]] = []
        w0, c0 = time.perf_counter(), time.process_time()
        r = optimize(
            obj,
            budget=40,
            seed=0,
            progress=lambda i, n, s=stamps: s.append((time.perf_counter(), time.process_time())),
        )
        w1, c1 = time.perf_counter(), time.process_time()
        ws, cs = stamps[-1]
        print(
            f"{pattern}: total wall {w1 - w0:.2f} s cpu {c1 - c0:.2f} s; search (40 evaluations) "
            f"wall {ws - w0:.2f} cpu {cs - c0:.2f}; polish wall {w1 - ws:.2f} cpu {c1 - cs:.2f} "
            f"({r.polish.n_evaluations} evaluations); {r.summary()}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="4 demos, coarse grid")
    parser.add_argument("--n", type=int, default=20, help="number of demonstrations")
    parser.add_argument("--rate", type=float, default=1000.0, help="sampling rate [Hz]")
    parser.add_argument("--out", default=None, help="write the rows as JSON here")
    parser.add_argument("--parsimonious", type=float, nargs="+", default=None, metavar="TOL")
    parser.add_argument(
        "--camera", action="store_true", help="datasets.pattern_family at 30 Hz, preprocessed"
    )
    parser.add_argument("--speed", action="store_true", help="time optimize on 10 s at 1 kHz")
    parser.add_argument("--peers", action="store_true", help="against Optuna TPE and skopt")
    parser.add_argument(
        "--skopt-n", type=int, default=None, help="--peers: run skopt on the first N demos only"
    )
    parser.add_argument(
        "--grid-from", default=None, help="reuse the grid optima of an --out file of a former run"
    )
    args = parser.parse_args()
    torch.set_num_threads(1)
    if args.speed:
        speed()
        return
    if args.peers:
        peers(4 if args.quick else args.n, args.grid_from, args.quick, args.skopt_n)
        return
    if args.parsimonious:
        parsimony(args.n, args.rate, args.parsimonious)
        return
    n_demo, n_alpha, nfs_step = (4, 12, 8) if args.quick else (args.n, 60, 1)
    rows = []
    cached = {}
    if args.grid_from:
        with open(args.grid_from, encoding="utf-8") as fh:
            cached = {r["demo"]: r for r in json.load(fh)}
    header = (
        f"{'demo':>4} {'pattern':>9} {'T':>5} {'grid eps':>10} {'(a, nfs)':>14} "
        f"{'BO40/grid':>9} {'BO/grid':>8} {'(a, nfs)':>14} {'evals':>5} "
        f"{'RS40/grid':>9} {'RSn/grid':>8} {'BO s':>5} {'cpu s':>5}"
    )
    print(header)
    demos = camera_demonstrations(n_demo) if args.camera else demonstrations(n_demo, args.rate)
    for i, (pattern, t, y) in enumerate(demos):
        obj = FitObjective(pattern, t, y)
        wall, cpu = time.perf_counter(), time.process_time()
        r = optimize(obj, budget=40, seed=0)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        search = np.isin(r.history.stage, ["initial", "bayes"])
        bo40 = float(r.history.epsilon[search].min())
        old = cached.get(i)
        if old is not None and old["T"] == len(t) and old["pattern"] == pattern:
            g_eps, g_a, g_n = old["grid"], old["grid_alpha"], old["grid_nfs"]
        else:
            g_eps, g_a, g_n = grid_optimum(obj, n_alpha, nfs_step)
        rs40 = random_search(obj, 40, seed=i)
        rsn = random_search(obj, r.n_evaluations, seed=i)
        row = {
            "demo": i, "pattern": pattern, "T": len(t), "grid": g_eps, "grid_alpha": g_a,
            "grid_nfs": g_n, "bo40": bo40, "bo": r.epsilon, "bo_alpha": r.alpha_z,
            "bo_nfs": r.nfs, "evals": r.n_evaluations, "rs40": rs40, "rsn": rsn,
            "wall": wall, "cpu": cpu,
        }  # fmt: skip
        rows.append(row)
        print(
            f"{i:>4} {pattern:>9} {len(t):>5} {g_eps:>10.4g} ({g_a:>6.3g}, {g_n:>3}) "
            f"{bo40 / g_eps:>9.4f} {r.epsilon / g_eps:>8.4f} ({r.alpha_z:>6.3g}, {r.nfs:>3}) "
            f"{r.n_evaluations:>5} {rs40 / g_eps:>9.4f} {rsn / g_eps:>8.4f} "
            f"{wall:>5.2f} {cpu:>5.2f}",
            flush=True,
        )
    ratio = np.array([r["bo"] / r["grid"] for r in rows])
    ratio40 = np.array([r["bo40"] / r["grid"] for r in rows])
    rs40 = np.array([r["rs40"] / r["grid"] for r in rows])
    rsn = np.array([r["rsn"] / r["grid"] for r in rows])
    print(
        f"\nwithin 1% of the grid optimum: BO (final) {int((ratio <= 1.01).sum())}/{len(rows)}, "
        f"BO (40 search evaluations) {int((ratio40 <= 1.01).sum())}/{len(rows)}, "
        f"random 40 {int((rs40 <= 1.01).sum())}/{len(rows)}, "
        f"random same evaluations {int((rsn <= 1.01).sum())}/{len(rows)}"
    )
    print(
        f"median ratio to grid: BO final {np.median(ratio):.4f}, BO 40 {np.median(ratio40):.4f}, "
        f"random 40 {np.median(rs40):.4f}, random same evaluations {np.median(rsn):.4f}; "
        f"BO better than random-same-evaluations on {int((ratio < rsn).sum())}/{len(rows)}"
    )
    walls = np.array([r["wall"] for r in rows])
    cpus = np.array([r["cpu"] for r in rows])
    print(f"BO time per demo: median wall {np.median(walls):.2f} s, cpu {np.median(cpus):.2f} s")
    if args.out:
        with open(args.out, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()
