"""Pattern analysis and period estimation against simpler baselines, on seeded synthetic families.

Pattern (``toolbox.analysis.analyze_pattern``) against a literal reading of Algorithm 1 ("naive"):
the repeat test with y_i == y_j meaning |y_i - y_j| <= 2 % of the range and i != j meaning
|i - j| > 5 samples, on the raw samples; the extremum analysis over every local maximum and
minimum of the raw samples (scipy.signal.argrelextrema), spreads compared with 25 % of the range;
rhythmic if c/m > 0.7 and the extrema are alike. Also the robust analysis with the paper's tests
only: the robustness steps switched off where a parameter allows (no noise floor, no smoothing).
And the analysis of a copy smoothed at 5 Hz and resampled to 1 kHz (the learning preprocessing),
without and with the noise of the raw recording (``estimate_noise``) given.

Period (``toolbox.dmp.period.estimate_period``) against two common estimators: the FFT peak of
the detrended signal (zero-padded 16x, parabolic interpolation) and the first autocorrelation
peak (the coarse stage alone).

Real recordings (``data/real``, see its README; or any folder with the same ``manifest.csv``
given by ``--real``): the share called right per source and split (``dev``: the method was
designed on it; ``held-out``: kept aside) by ``analyze_pattern`` (cycles, the default), by the
paper's literal extremum test (``method="paper"``) and by the naive Algorithm 1, side by side.
Single strokes whose path wiggles (sine-, snake- and W-shaped, discrete). And the whiteboard
(both modes) and stacking demonstrations of the paper's experiments.

Prints per-case accuracy, period error statistics and time per call (CPU time). Usage::

    .venv/bin/python bench/bench_pattern.py [--n 600] [--quick] [--real DIR] [--misses]
"""

from __future__ import annotations

import argparse
import collections
import csv
import time
import warnings
from pathlib import Path

import numpy as np
from scipy import signal

from toolbox import Demonstration
from toolbox.analysis import analyze_pattern, estimate_noise
from toolbox.datasets import (
    CASES,
    pattern_family,
    rhythmic_family,
    stacking_demo,
    whiteboard_demo,
)
from toolbox.datasets.family import MIN_CYCLES
from toolbox.dmp import period as period_module
from toolbox.dmp.period import estimate_period
from toolbox.exceptions import PatternAmbiguityWarning


def naive_pattern(y: np.ndarray, *, m: int = 200, seed: int = 0) -> str:
    rng = np.random.default_rng(seed)
    r = float(np.ptp(y))
    if r == 0:
        return "discrete"
    picks = rng.choice(y.size, size=min(m, y.size), replace=False)
    idx = np.arange(y.size)
    c = sum(bool(np.any((np.abs(y - y[i]) <= 0.02 * r) & (np.abs(idx - i) > 5))) for i in picks)
    (hi,) = signal.argrelextrema(y, np.greater)
    (lo,) = signal.argrelextrema(y, np.less)
    alike = hi.size >= 1 and lo.size >= 1 and np.ptp(y[hi]) < 0.25 * r and np.ptp(y[lo]) < 0.25 * r
    return "rhythmic" if c / picks.size > 0.7 and alike else "discrete"


def fft_period(t: np.ndarray, y: np.ndarray) -> float:
    dt = float(t[1] - t[0])
    x = y - np.polyval(np.polyfit(t, y, 1), t)
    n = 16 * x.size
    spec = np.abs(np.fft.rfft(x * np.hanning(x.size), n))
    freqs = np.fft.rfftfreq(n, dt)
    k = int(np.argmax(spec[1:])) + 1
    if 0 < k < spec.size - 1:
        a, b, c = spec[k - 1], spec[k], spec[k + 1]
        k = k + 0.5 * (a - c) / (a - 2 * b + c)
    return 1.0 / (k * (freqs[1] - freqs[0]))


def autocorrelation_period(t: np.ndarray, y: np.ndarray) -> float:
    dt = float(t[1] - t[0])
    x = period_module.detrend(t, y)
    rho = period_module._normalized_autocorrelation(x, int(2 * (x.size - 1) / 3))
    lag, _ = period_module._coarse_lag(rho, min_lag=2)
    return lag * dt


def bench_pattern(n: int) -> None:
    print(
        f"== pattern: {n} signals per setting ({n // len(CASES)} per case), 30 Hz, 1 mm noise, "
        f"rhythmic cases >= {MIN_CYCLES:g} periods"
    )
    signals = pattern_family(n, seed=1)
    settings: dict[str, object] = {
        "analyze_pattern": lambda s: analyze_pattern(s.t, s.y).pattern,
        "method='paper'": lambda s: analyze_pattern(s.t, s.y, method="paper").pattern,
        "analyze_pattern, 1 kHz": "1k",
        "smoothed 5 Hz + 1 kHz": "smooth",
        "same, noise of raw given": "smooth+noise",
        "no floor, no smoothing": lambda s: (
            analyze_pattern(s.t, s.y, noise_floor=0.0, smooth_hz=1e6).pattern
        ),
        "naive Alg. 1": lambda s: naive_pattern(s.y),
    }
    for name, fn in settings.items():
        hits: dict[str, list[bool]] = collections.defaultdict(list)
        cpu = 0.0
        for s in signals:
            if isinstance(fn, str):
                demo = Demonstration(s.t, s.y)
                if fn.startswith("smooth"):
                    demo = demo.smooth(5.0)
                demo = demo.resample(1000.0)
                noise = estimate_noise(s.t, s.y) if fn.endswith("noise") else None
                start = time.process_time()
                call = analyze_pattern(demo.t, demo.Y[:, 0], noise=noise).pattern
            else:
                start = time.process_time()
                call = fn(s)  # type: ignore[operator]
            cpu += time.process_time() - start
            hits[s.case].append(call == s.pattern)
        total = sum(sum(v) for v in hits.values())
        cases = "  ".join(f"{c} {np.mean(hits[c]) * 100:5.1f}" for c in CASES)
        print(
            f"{name:24s} {total}/{n} = {total / n * 100:5.1f} %   {cases}   "
            f"{cpu / n * 1e3:6.1f} ms/call"
        )


def bench_family_few_cycles(n: int) -> None:
    """The cost of the repetitions rule: the family with rhythmic cases of 2.2 periods and more."""
    print(
        f"== pattern: {n} signals, rhythmic cases >= 2.2 periods (the families before), "
        "30 Hz, 1 mm noise"
    )
    signals = pattern_family(n, seed=1, min_cycles=2.2)
    for method in ("cycles", "paper"):
        hits: dict[str, list[bool]] = collections.defaultdict(list)
        wrong_warned = wrong = 0
        for s in signals:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", PatternAmbiguityWarning)
                pa = analyze_pattern(s.t, s.y, method=method)
            hits[s.case].append(pa.pattern == s.pattern)
            if pa.pattern != s.pattern:
                wrong += 1
                wrong_warned += bool(caught)
        total = sum(sum(v) for v in hits.values())
        cases = "  ".join(f"{c} {np.mean(hits[c]) * 100:5.1f}" for c in CASES)
        print(
            f"method={method!r:9s} {total}/{n} = {total / n * 100:5.1f} %   {cases}   "
            f"({wrong_warned} of the {wrong} wrong calls warn)"
        )


def bench_period(n: int) -> None:
    estimators = {
        "estimate_period": lambda t, y: estimate_period(t, y).period,
        "FFT peak": fft_period,
        "autocorrelation peak": autocorrelation_period,
    }
    for min_cycles in (2.0, 3.0):
        fam = rhythmic_family(n, seed=1, min_cycles=min_cycles)
        print(
            f"== period: {n} rhythmic signals, >= {min_cycles:g} periods after the ramp-in, "
            "jitter <= 3 %, 30 Hz, 1 mm noise"
        )
        for name, fn in estimators.items():
            errors, cpu = [], 0.0
            for s in fam:
                start = time.process_time()
                p = fn(s.t, s.y)
                cpu += time.process_time() - start
                errors.append(abs(p - s.period) / s.period)
            e = np.array(errors)
            p95 = np.percentile(e, 95) * 100
            print(
                f"{name:22s} median {np.median(e) * 100:5.2f} %  95th {p95:5.2f} %"
                f"  max {e.max() * 100:6.2f} %  <= 1 %: {np.mean(e <= 0.01) * 100:5.1f} %"
                f"   {cpu / n * 1e3:5.1f} ms/call"
            )


REAL = Path(__file__).resolve().parents[1] / "data" / "real"


def bench_real(folder: Path, *, misses: bool = False, split: str = "all") -> None:
    """Share right per source and split: the default (cycles), the paper's test, naive Alg. 1.

    With ``misses``, each signal the default calls wrong is printed with its call's reason.
    ``split`` keeps the signals of one split only (``dev`` while designing), or ``all``.
    """
    with (folder / "manifest.csv").open() as fh:
        rows = [r for r in csv.DictReader(fh) if split in ("all", r.get("split", "dev"))]
    settings = {
        "cycles": lambda t, y: analyze_pattern(t, y).pattern,
        "paper": lambda t, y: analyze_pattern(t, y, method="paper").pattern,
        "naive": lambda t, y: naive_pattern(y),
    }
    print(f"== real recordings: {len(rows)} signals from {folder} (split: {split})")
    hits: dict[tuple[str, str, str], list[bool]] = collections.defaultdict(list)
    cpu: dict[str, float] = collections.defaultdict(float)
    demos: dict[str, Demonstration] = {}
    for r in rows:
        if r["file"] not in demos:
            demos[r["file"]] = Demonstration.from_csv(folder / r["file"])
        demo = demos[r["file"]]
        y = demo.column(r["column"])
        for name, fn in settings.items():
            start = time.process_time()
            call = fn(demo.t, y)
            cpu[name] += time.process_time() - start
            hits[(r["source"], r.get("split", "dev"), name)].append(call == r["pattern"])
            if misses and name == "cycles" and call != r["pattern"]:
                pa = analyze_pattern(demo.t, y)
                print(f"  miss: {r['file']} {r['column']} ({r['pattern']}): {pa.reason}")
    truth = {r["source"]: r["pattern"] for r in rows}
    groups = sorted(
        {(r["source"], r.get("split", "dev")) for r in rows}, key=lambda g: (truth[g[0]], g)
    )
    print(
        f"{'source':28s} {'split':9s} {'pattern':9s} {'n':>4s}   "
        + "  ".join(f"{k:>14s}" for k in settings)
    )

    def cell(v: list[bool]) -> str:
        return f"{sum(v):4d}/{len(v):<4d}{np.mean(v) * 100:5.1f}%"

    for source, split in groups:
        n = len(hits[(source, split, "cycles")])
        cells = "  ".join(cell(hits[(source, split, k)]) for k in settings)
        print(f"{source:28s} {split:9s} {truth[source]:9s} {n:4d}   {cells}")
    for pattern in ("rhythmic", "discrete"):
        for split in ("dev", "held-out"):
            keys = [g for g in groups if truth[g[0]] == pattern and g[1] == split]
            if not keys:
                continue
            tot = {k: [h for g in keys for h in hits[(*g, k)]] for k in settings}
            n = len(tot["cycles"])
            cells = "  ".join(cell(tot[k]) for k in settings)
            print(f"{'all ' + pattern:28s} {split:9s} {pattern:9s} {n:4d}   {cells}")
    per_call = "  ".join(f"{k} {cpu[k] / len(rows) * 1e3:.1f}" for k in settings)
    print(f"CPU ms per call: {per_call}")


#: The wiggles of the strokes of the earlier benchmark (kept: the same 240 strokes).
WIGGLES = (1.0, 1.5, 2.0, 2.5)
#: ... and of the strokes counted by number of wiggles, up to the three arches of an m.
MORE_WIGGLES = (1.0, 1.5, 2.0, 2.5, 3.0)


def wiggly_strokes(
    n: int,
    seed: int = 7,
    *,
    wiggles: tuple[float, ...] = WIGGLES,
    kinds: tuple[str, ...] = ("sine", "snake", "W"),
) -> list[tuple[str, float, np.ndarray, np.ndarray]]:
    """Single strokes whose path wiggles: ``(kind, wiggles, t, y)``; 30 Hz, 1 mm noise.

    Each is one discrete movement of 2-5 s: a smooth reach with ``k`` sine wiggles of 5-40 % of
    it on top ("sine"), the same under a bell envelope ("snake"), a bell-enveloped cosine of
    ``k`` periods alone ("W": dips and peaks, no net reach), or ``k`` arches from rest, upright
    or upside down, every other one with a stroke that leads out to 30-70 % of the height
    ("arches": the height of a handwritten n or m, u or w, as minimum-jerk strokes of 80-120 %
    of the mean length; ``k`` rounded up to whole arches). ``k`` is drawn from ``wiggles``.
    """
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        t = np.arange(0.0, rng.uniform(2.0, 5.0), 1 / 30)
        u = t / t[-1]
        reach = u * u * (3 - 2 * u)
        k, a = float(rng.choice(wiggles)), rng.uniform(0.05, 0.4)
        kind = kinds[i % len(kinds)]
        bell = np.sqrt(np.sin(np.pi * u))
        if kind == "sine":
            y = 0.2 * (reach + a * np.sin(2 * np.pi * k * u))
        elif kind == "snake":
            y = 0.2 * (reach + a * np.sin(2 * np.pi * k * u) * bell)
        elif kind == "W":
            y = 0.1 * rng.uniform(0.5, 1.5) * np.cos(2 * np.pi * k * u) * bell
        else:  # arches: the pen's height over the line, minimum-jerk strokes between via points
            k = float(np.ceil(k))
            via = (
                [0.0, 1.0] * int(k)
                + [0.0]
                + ([rng.uniform(0.3, 0.7)] if (i // len(kinds)) % 2 else [])
            )
            y = a * rng.choice([-1.0, 1.0]) * _through(np.asarray(via), t.size, rng)
        out.append((kind, k, t, y + rng.normal(0, 0.001, t.size)))
    return out


def _through(via: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` samples of minimum-jerk strokes through ``via``, each 80-120 % of the mean length."""
    lengths = rng.uniform(0.8, 1.2, via.size - 1)
    edges = np.concatenate(([0.0], np.cumsum(lengths) / lengths.sum())) * (n - 1)
    x = np.arange(n, dtype=float)
    k = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, via.size - 2)
    u = (x - edges[k]) / (edges[k + 1] - edges[k])
    return via[k] + (via[k + 1] - via[k]) * (10 * u**3 - 15 * u**4 + 6 * u**5)


def _wiggly_line(
    label: str, strokes: list[tuple[str, float, np.ndarray, np.ndarray]], method: str
) -> dict[float, list[bool]]:
    """Print the share called discrete per kind; return the calls per number of wiggles."""
    right: dict[str, list[bool]] = collections.defaultdict(list)
    by_k: dict[float, list[bool]] = collections.defaultdict(list)
    warned = 0
    for kind, k, t, y in strokes:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", PatternAmbiguityWarning)
            pa = analyze_pattern(t, y, method=method)
        right[kind].append(pa.pattern == "discrete")
        by_k[k].append(pa.pattern == "discrete")
        warned += bool(caught)
    n = len(strokes)
    total = sum(sum(v) for v in right.values())
    per = "  ".join(f"{k} {np.mean(v) * 100:5.1f} %" for k, v in right.items())
    print(
        f"{label:14s} method={method!r:9s} {total}/{n} = {total / n * 100:5.1f} % discrete   "
        f"{per}   ({n - total} rhythmic; {warned} of the {n} calls warn)"
    )
    return by_k


def bench_wiggly(n: int) -> None:
    print(f"== single wiggly strokes (discrete): {n} signals, 30 Hz, 1 mm noise")
    for method in ("cycles", "paper"):
        _wiggly_line("1-2.5 wiggles", wiggly_strokes(n), method)
    more = wiggly_strokes(n, seed=8, wiggles=MORE_WIGGLES, kinds=("sine", "snake", "W", "arches"))
    for method in ("cycles", "paper"):
        by_k = _wiggly_line("1-3 wiggles", more, method)
        cells = "  ".join(
            f"{k:g}: {sum(v)}/{len(v)} = {np.mean(v) * 100:5.1f} %" for k, v in sorted(by_k.items())
        )
        print(f"{'':14s} by wiggles     {cells}")


def bench_experiments() -> None:
    print("== the paper's demonstrations (whiteboard mode 1 and 2, stacking), 30 Hz, 1 mm noise")
    truth = {1: ("discrete", "rhythmic"), 2: ("rhythmic", "discrete")}
    for method in ("cycles", "paper"):
        calls: list[bool] = []
        for seed in range(5):
            cases = [(whiteboard_demo(m, seed, seed=seed), want) for m, want in truth.items()]
            cases += [(stacking_demo(i, seed=seed), ("discrete",) * 3) for i in range(8)]
            for demo, expected in cases:
                for col, want in zip(demo.names, expected, strict=True):
                    pa = analyze_pattern(demo.t, demo.column(col), method=method)
                    calls.append(pa.pattern == want)
        print(f"method={method!r:9s} {sum(calls)}/{len(calls)} dimensions right")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=600)
    parser.add_argument("--quick", action="store_true", help="60 signals (a smoke run)")
    parser.add_argument("--real", type=Path, default=REAL, help="folder with a manifest.csv")
    parser.add_argument(
        "--misses", action="store_true", help="print each real recording called wrong, and why"
    )
    parser.add_argument(
        "--split",
        choices=("all", "dev", "held-out"),
        default="all",
        help="the real recordings of one split only (default all)",
    )
    args = parser.parse_args()
    n = 60 if args.quick else args.n
    warnings.simplefilter("ignore", PatternAmbiguityWarning)
    bench_real(args.real, misses=args.misses, split=args.split)
    bench_wiggly(240)
    bench_experiments()
    bench_pattern(n)
    bench_family_few_cycles(n)
    bench_period(max(n // 2, 30))


if __name__ == "__main__":
    main()
