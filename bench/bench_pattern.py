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

Prints per-case accuracy, period error statistics and time per call (CPU time). Usage::

    .venv/bin/python bench/bench_pattern.py [--n 600] [--quick]
"""

from __future__ import annotations

import argparse
import collections
import time
import warnings

import numpy as np
from scipy import signal

from toolbox import Demonstration
from toolbox.analysis import analyze_pattern, estimate_noise
from toolbox.datasets import CASES, pattern_family, rhythmic_family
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
    print(f"== pattern: {n} signals per setting ({n // len(CASES)} per case), 30 Hz, 1 mm noise")
    signals = pattern_family(n, seed=1)
    settings: dict[str, object] = {
        "analyze_pattern": lambda s: analyze_pattern(s.t, s.y).pattern,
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=600)
    parser.add_argument("--quick", action="store_true", help="60 signals (a smoke run)")
    args = parser.parse_args()
    n = 60 if args.quick else args.n
    warnings.simplefilter("ignore", PatternAmbiguityWarning)
    bench_pattern(n)
    bench_period(max(n // 2, 30))


if __name__ == "__main__":
    main()
