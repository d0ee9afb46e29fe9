r"""Discrete or rhythmic: the pattern analysis of Sec. II-C (Algorithm 1, lines 1-12, 29-37).

The paper's two requirements for a periodic movement are the core of :func:`analyze_pattern`:

1. **Repeat test** (Alg. 1 lines 1-7). Sample ``m`` points; a point counts when its value is
   reached again away from its own neighbourhood. The signal is rhythmic only if the count ratio
   :math:`c/m` exceeds ``threshold_1``.
2. **Extremum analysis** (lines 29-37). The maxima must be alike,
   :math:`\max(MA) - \min(MA) < threshold_2`, and so must the minima,
   :math:`\max(MI) - \min(MI) < threshold_3`.

The extremum analysis is read **per cycle** by default (``method="cycles"``,
:mod:`toolbox.analysis.cycles`): the period evidence (the autocorrelation peak) cuts the signal
into whole cycles (the multiple of the first autocorrelation peak that repeats clearly better,
when that peak is only a part of the cycle: one of two alternating steps), one maximum and one
minimum per cycle are compared, the ramp-in and ramp-out cycles are left out and the spread is
the inter-quartile range (max - min with fewer than three cycles), as a fraction of the typical
cycle's peak-to-peak, after the moving mean over one period (the drift) is removed and, over at
least 5 cycles, the slow change of the cycles' size (a running median over 5 cycles). An
amplitude drift, a pause or a multi-peaked cycle then no longer flips the call. A signal that
shows fewer than two whole cycles is compared by its prominent extrema as below, and needs two
maxima and two minima. ``method="paper"`` keeps the
paper's literal test: the max - min of *all* prominent maxima (minima), as a fraction of the
range :math:`R`, for the ablation.

Thresholds are fractions of the signal's range :math:`R` (peak-to-peak of the smoothed signal).
Raw recordings (30 Hz camera samples with millimetre noise, period jitter, a drifting anchor, a
ramp-in from rest, near-still dimensions) need the following, documented robustness; each step's
outcome is part of the returned evidence:

- **Smoothing.** A zero-phase 2nd-order Butterworth low-pass at ``smooth_hz`` (the paper's filter)
  removes the noise that would add spurious extrema. Dense signals are first block-averaged to
  at most 120 Hz.
- **Noise floor.** The noise :math:`\sigma` is estimated from the raw samples (median absolute
  residual from a local quartic fit over 0.3 s). A dimension whose range is below ``noise_floor``
  :math:`\cdot\,\sigma` moves mostly by noise: discrete, whatever the two tests say. Sensor
  signals (accelerometers, gyroscopes) carry high-frequency content that this estimate counts as
  noise; a signal with at least 5 whole cycles, an autocorrelation of at least 0.5 at its period
  and a typical cycle peak-to-peak of at least 5 sigma repeats, so it is no noise: the floor is
  waived for it (the smoothing treats the high-frequency content as the paper's filter does).
  The sigma of that waiver is the noise of what does not repeat: the smaller of sigma and the
  noise of ``y(t + P) - y(t)`` over the square root of 2 (P the cycle), which keeps the
  measurement noise and drops the fast content that every cycle shares (a heel strike).
- **"Reached again, away from its neighbourhood."** The value :math:`y_i` is reached at :math:`j`
  when the signal comes within ``tolerance`` :math:`\cdot R` of it (or crosses it between two
  samples); :math:`j` is away from :math:`i`'s neighbourhood when the signal has moved at least
  ``excursion`` :math:`\cdot R` away from :math:`y_i` somewhere between them. Resting, noise and
  small wobbles therefore never count as repetition, a stroke's return always does.
- **Extrema** are those of the smoothed signal with a prominence of at least ``prominence``
  :math:`\cdot R`. A rhythmic signal needs at least three of them (more than one period, the
  paper's premise), with at least one maximum and one minimum. The first or last extremum is left
  out of the comparison when its stroke (its distance to the neighbouring extremum) is less than
  90 % of the median stroke: it belongs to the ramp-in from rest (or a ramp-out).
- **Drift.** Extrema are compared after removing a straight line fitted through the midpoints of
  neighbouring maxima and minima (the drifting anchor).

**Repetitions** (``method="cycles"``). The paper's premise is that a rhythmic demonstration
lasts more than one period; a person who demonstrates a rhythmic skill (wiping, stirring,
waving) repeats it. A single stroke whose path wiggles passes both tests on a few cycles: a
handwritten n, m, u or w (its height goes up and down two or three times, plus the strokes
that lead in and out), a W- or snake-shaped stroke, a crouch then a tuck. Their cycles are not
less alike than real repetitions (whole cycles of wiggling strokes correlate at 0.98 and last
equally long, more alike than the cycles of the real sensor recordings, median 0.90): the number
of cycles is what tells them apart. Whole cycles are counted in the part that oscillates at full
swing (a ramp-in from rest and a ramp-out count only partly): ``k`` swings from rest to rest show
``k - 1`` or ``k``, so the three arches of an m with its lead-out stroke (3.5 swings) show up to
3. A rhythmic call therefore needs at least :data:`MIN_CYCLES` (4) whole cycles, one more than
the most a single letter shows; the paper's whiteboard demonstrations show 4 to 8, the rhythmic
real recordings of ``data/real`` 4 or more, but for four walks of a lower-back sensor (three
of about 4 strides, fewer than the repetitions advised). A signal that passes both of the
paper's tests on fewer is called discrete with a
:class:`~toolbox.exceptions.PatternAmbiguityWarning` that says how many repetitions to
demonstrate (:data:`ADVISED_REPETITIONS`, 5) or how to give the pattern
(``learn(..., patterns={name: "rhythmic"})``). ``method="paper"`` keeps the paper's premise as
it is (more than one period: three prominent extrema).

A call is *doubtful* when a deciding quantity lies within 20 % of its threshold (relative to the
threshold; for the repeat ratio within 0.1); a doubtful call warns with
:class:`~toolbox.exceptions.PatternAmbiguityWarning` and sets ``ambiguous``. For a rhythmic call
the period comes from :func:`toolbox.dmp.period.estimate_period`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..dmp.period import (
    MAX_RATE_HZ,
    NoPeriodError,
    as_series,
    block_mean,
    estimate_period,
    uniform_grid,
)
from ..exceptions import InvalidParameterError, PatternAmbiguityWarning
from .criteria import compared, extrema, repeat_ratio
from .cycles import cycles
from .noise import noise_sigma, smooth, unrepeated_noise

__all__ = ["PatternAnalysis", "analyze_pattern"]

#: Relative margin to a threshold below which a call is doubtful.
DOUBT = 0.2
#: Margin of the repeat ratio to ``threshold_1`` below which a call is doubtful.
DOUBT_RATIO = 0.1
#: The extremum analyses: per cycle (default) or the paper's literal max - min of all extrema.
METHODS = ("cycles", "paper")
#: A signal with at least this many whole cycles ...
WAIVE_FLOOR_CYCLES = 5
#: ... this autocorrelation at its period ...
WAIVE_FLOOR_RHO = 0.5
#: ... and a typical cycle's peak-to-peak of at least this many noise sigmas is periodic, not
#: noise, whatever its high-frequency content: the noise floor on the range is waived.
WAIVE_FLOOR_SNR = 5.0
#: A signal whose range is at most this fraction of max(1, its largest magnitude) is constant.
CONSTANT_RANGE = 1e-12
#: A rhythmic call (``method="cycles"``) needs at least this many whole cycles: a person
#: demonstrating a rhythmic skill repeats it, a single stroke that wiggles (a handwritten m with
#: its lead-out stroke) shows up to three.
MIN_CYCLES = 4
#: The repetitions a user is told to demonstrate after a call on too few cycles: ``k`` swings
#: from rest to rest show ``k - 1`` or ``k`` whole cycles at full swing.
ADVISED_REPETITIONS = MIN_CYCLES + 1


@dataclass(frozen=True)
class PatternAnalysis:
    """The decision of :func:`analyze_pattern` and its evidence.

    Attributes:
        pattern: "discrete" or "rhythmic".
        repeat_ratio: c/m of the repeat test, in [0, 1].
        maxima: values of the smoothed signal at the compared maxima [units of y]: one per
            compared cycle with ``method="cycles"`` (the ramp cycles left out), every prominent
            maximum otherwise.
        minima: the same for the minima [units of y].
        maxima_t: their times [s].
        minima_t: their times [s].
        period: the estimated period for a rhythmic call [s]; None for discrete (or if no
            period could be estimated, which also warns).
        repeat_test: c/m > threshold_1.
        extremum_test: the extremum analysis passed (enough extrema, maxima and minima alike).
        max_spread: spread of the compared maxima after drift removal: per cycle their
            inter-quartile range over the typical cycle's peak-to-peak (max - min with fewer than
            three cycles); with ``method="paper"`` max - min over the range R. Inf when nothing
            could be compared.
        min_spread: the same for the minima.
        value_range: peak-to-peak of the smoothed signal R [units of y].
        noise: estimated noise standard deviation of the raw samples [units of y].
        above_noise_floor: R >= noise_floor * noise, or a signal that repeats over at least 5
            whole cycles (see the module docstring); False for a range at rounding level
            (at most 1e-12 of max(1, the largest magnitude): constant).
        enough_cycles: the signal shows at least :data:`MIN_CYCLES` whole cycles
            (``method="cycles"``; always True with ``method="paper"``, whose premise is more
            than one period).
        ambiguous: the call was close to a threshold (a PatternAmbiguityWarning was issued).
        reason: one line saying why the call was made.
        thresholds: (threshold_1, threshold_2, threshold_3) used.
        method: the extremum analysis used, ``"cycles"`` (per cycle, robust spread) or
            ``"paper"`` (all prominent extrema, max - min).
        n_cycles: whole cycles the signal was cut into (``"cycles"``; 0 when it shows fewer than
            two, or with ``"paper"``).
        cycle_period: the period the cycles were cut at [s] (None without cycles).
    """

    pattern: str
    repeat_ratio: float
    maxima: tuple[float, ...]
    minima: tuple[float, ...]
    maxima_t: tuple[float, ...]
    minima_t: tuple[float, ...]
    period: float | None
    repeat_test: bool
    extremum_test: bool
    max_spread: float
    min_spread: float
    value_range: float
    noise: float
    above_noise_floor: bool
    ambiguous: bool
    reason: str
    thresholds: tuple[float, float, float]
    method: str = "cycles"
    n_cycles: int = 0
    cycle_period: float | None = None
    enough_cycles: bool = True


def _check_fraction(value: float, name: str, *, low: float = 0.0, high: float = 1.0) -> float:
    if not isinstance(value, int | float | np.floating) or not np.isfinite(value):
        raise InvalidParameterError(f"{name} must be a finite number, got {value!r}")
    if not low < float(value) <= high:
        raise InvalidParameterError(f"{name} must be in ({low:g}, {high:g}], got {value!r}")
    return float(value)


def analyze_pattern(
    t: ArrayLike,
    y: ArrayLike,
    *,
    m: int = 200,
    threshold_1: float = 0.7,
    threshold_2: float = 0.25,
    threshold_3: float = 0.25,
    tolerance: float = 0.02,
    excursion: float = 0.25,
    prominence: float = 0.25,
    noise_floor: float = 16.0,
    smooth_hz: float = 4.0,
    noise: float | None = None,
    seed: int = 0,
    method: str = "cycles",
    min_cycles: int = MIN_CYCLES,
) -> PatternAnalysis:
    """Decide whether one dimension of a demonstration is discrete or rhythmic.

    See the module docstring for the method; thresholds are fractions of the smoothed signal's
    range R. Analyse the raw recording (before smoothing; resampling is fine) so that the noise
    floor can be measured, or pass ``noise``.

    Args:
        t: time stamps, shape (T,), strictly increasing [s].
        y: values, shape (T,) or (T, 1) [m or rad].
        m: number of sampled points of the repeat test (at most T are used).
        threshold_1: the repeat ratio c/m must exceed this for a rhythmic call, in (0, 1].
        threshold_2: largest spread of the maxima, fraction of R, in (0, 1].
        threshold_3: largest spread of the minima, fraction of R, in (0, 1].
        tolerance: a value is reached within this fraction of R (at least 2 noise sigma), (0, 0.5].
        excursion: the signal must move this fraction of R away before a return counts, (0, 1].
        prominence: least prominence of a counted extremum, fraction of R, in (0, 1].
        noise_floor: a range below this many noise sigmas is "mostly noise": discrete, >= 0.
        smooth_hz: cut-off of the zero-phase Butterworth smoothing [Hz], > 0.
        noise: the noise standard deviation of the recording [units of y], if known (>= 0);
            by default it is estimated from ``y``, which needs ``y`` unsmoothed.
        seed: seed of the random choice of the m points.
        method: the extremum analysis: ``"cycles"`` (default) compares one maximum and one
            minimum per cycle with a robust spread; ``"paper"`` is the paper's literal test, the
            max - min of all prominent maxima (minima), for the ablation.
        min_cycles: whole cycles a rhythmic call needs with ``method="cycles"`` (default
            :data:`MIN_CYCLES`), >= 0. 0 leaves the paper's two tests alone to decide, as for a
            trajectory whose number of cycles is set by something else (the toolbox's virtual
            generalisation of a demonstration, which shows the demonstration's cycles).

    Returns:
        A :class:`PatternAnalysis` with the call and its evidence.

    Raises:
        DemonstrationError: (a subclass) bad ``t`` or ``y``: non-finite, fewer than 12 samples,
            time not increasing, shapes that disagree or more than one dimension.
        InvalidParameterError: a parameter out of its range.

    Warns:
        PatternAmbiguityWarning: the call was close to a threshold, or a rhythmic call found no
            period.
    """
    if method not in METHODS:
        raise InvalidParameterError(
            f"method must be one of {', '.join(repr(k) for k in METHODS)}, got {method!r}"
        )
    if not isinstance(m, int | np.integer) or m < 1:
        raise InvalidParameterError(f"m must be a positive integer, got {m!r}")
    if (
        isinstance(min_cycles, bool)
        or not isinstance(min_cycles, int | np.integer)
        or min_cycles < 0
    ):
        raise InvalidParameterError(f"min_cycles must be an integer >= 0, got {min_cycles!r}")
    th1 = _check_fraction(threshold_1, "threshold_1")
    th2 = _check_fraction(threshold_2, "threshold_2")
    th3 = _check_fraction(threshold_3, "threshold_3")
    tol_f = _check_fraction(tolerance, "tolerance", high=0.5)
    exc_f = _check_fraction(excursion, "excursion")
    prom_f = _check_fraction(prominence, "prominence")
    floor = _check_fraction(noise_floor, "noise_floor", low=-1e-300, high=np.inf)
    cutoff = _check_fraction(smooth_hz, "smooth_hz", high=np.inf)
    t_in, y_in = as_series(t, y, caller="analyze_pattern", hint=": analyse each column on its own")
    tu, yu = uniform_grid(t_in, y_in)
    if noise is None:
        sigma = noise_sigma(yu, float(tu[1] - tu[0]))
    else:
        sigma = _check_fraction(noise, "noise", low=-1e-300, high=np.inf)
    tu, yu = block_mean(tu, yu, MAX_RATE_HZ)
    dt = float(tu[1] - tu[0])
    ys = smooth(yu, dt, cutoff)
    value_range = float(np.ptp(ys))
    # a range at rounding level (a principal angle of a turn about one axis) does not move: the
    # tolerance of estimate_period's constant signal
    moves = value_range > CONSTANT_RANGE * max(1.0, float(np.max(np.abs(ys))))

    # 1. repeat test (Alg. 1 lines 1-7)
    rng = np.random.default_rng(seed)
    picks = np.sort(rng.choice(ys.size, size=min(int(m), ys.size), replace=False))
    tol = max(tol_f * value_range, 2.0 * sigma)
    ratio = repeat_ratio(ys, picks, tol, exc_f * value_range) if moves else 0.0
    repeat_ok = ratio > th1

    # 2. extremum analysis (lines 29-37): per cycle, or over all prominent extrema (the paper)
    idx, is_max = (
        extrema(ys, prom_f * value_range) if moves else (np.zeros(0, np.intp), np.zeros(0, bool))
    )
    cyc = cycles(tu, ys) if method == "cycles" and moves else None
    max_spread = min_spread = float("inf")
    extremum_ok = False
    if cyc is not None:
        max_spread, min_spread = cyc.max_spread, cyc.min_spread
        extremum_ok = max_spread < th2 and min_spread < th3
        ev_max, ev_min = cyc.maxima, cyc.minima
    else:
        if idx.size >= 3:
            keep, values = compared(tu, ys, idx)
            ma, mi = values[keep & is_max], values[keep & ~is_max]
            # per cycle, a signal that shows no two whole cycles needs two of each to compare
            least = 2 if method == "cycles" else 1
            if ma.size >= least and mi.size >= least:
                max_spread = float(np.ptp(ma)) / value_range
                min_spread = float(np.ptp(mi)) / value_range
                extremum_ok = max_spread < th2 and min_spread < th3
        ev_max, ev_min = idx[is_max], idx[~is_max]
    # a periodic signal over many whole cycles is no noise, whatever its high-frequency content:
    # the noise it is compared with is what does not repeat from one cycle to the next (measured
    # on y, so only when the noise is not given)
    cycle_sigma = sigma
    if cyc is not None and noise is None:
        cycle_sigma = min(sigma, unrepeated_noise(yu, dt, cyc.lag))
    many_cycles = (
        cyc is not None
        and cyc.n_cycles >= WAIVE_FLOOR_CYCLES
        and cyc.correlation >= WAIVE_FLOOR_RHO
        and cyc.amplitude >= WAIVE_FLOOR_SNR * cycle_sigma
    )
    above = moves and (value_range >= floor * sigma or many_cycles)

    # a person demonstrating a rhythmic skill repeats it: a wiggling stroke shows one or two cycles
    enough = method == "paper" or (0 if cyc is None else cyc.n_cycles) >= min_cycles
    rhythmic = above and repeat_ok and extremum_ok and enough
    shown = "fewer than two" if cyc is None else f"only {cyc.n_cycles}"
    per = "per cycle " if cyc is not None else ""
    if not moves:
        reason = f"range {value_range:.3g}: the signal does not move (constant to rounding)"
    elif not above:
        reason = (
            f"range {value_range:.3g} is below the noise floor {floor:g} x sigma "
            f"({sigma:.2g}): the motion is mostly noise"
        )
    elif not repeat_ok:
        reason = f"repeat ratio {ratio:.2f} <= threshold_1 {th1:g}: values are not revisited"
    elif cyc is None and idx.size < 3:
        reason = f"{idx.size} prominent extrema: fewer than the 3 of more than one period"
    elif not extremum_ok and not np.isfinite(max_spread):
        reason = (
            f"fewer than two whole cycles, and {int(is_max.sum())} prominent maxima and "
            f"{int((~is_max).sum())} minima: too few alike extrema for more than one period"
        )
    elif not extremum_ok:
        of = "the typical cycle's peak-to-peak" if cyc is not None else "the range"
        reason = (
            f"extrema not alike {per}: maxima spread {max_spread:.2f}, minima spread "
            f"{min_spread:.2f} (thresholds {th2:g}, {th3:g} of {of})"
        ).replace(" :", ":")
    elif not enough:
        reason = (
            "values recur and the extrema are alike, but a rhythmic demonstration shows at "
            f"least {min_cycles} whole cycles"
        )
        if cyc is None:
            reason += ", this one fewer than two"
    else:
        reason = (
            f"repeat ratio {ratio:.2f} > {th1:g}; {per}maxima spread {max_spread:.2f} < {th2:g}, "
            f"minima spread {min_spread:.2f} < {th3:g}"
        )
    if cyc is not None:
        reason += f" ({cyc.n_cycles} whole cycles of {cyc.period:.3g} s)"

    # doubtful calls: a deciding quantity close to its threshold
    # (only where flipping that one test would flip the call)
    doubts = []
    if above and repeat_ok and extremum_ok and not enough:
        doubts.append(
            f"the values recur and the extrema are alike, but {shown} whole cycles are shown, "
            f"fewer than the {min_cycles} of a rhythmic demonstration: to learn it as rhythmic, "
            f"demonstrate at least {min_cycles + 1} repetitions in a row, or force the "
            "pattern with learn(..., patterns={name: 'rhythmic'})"
        )
    if above and extremum_ok and enough and abs(ratio - th1) < DOUBT_RATIO:
        doubts.append(f"repeat ratio {ratio:.2f} is close to threshold_1 {th1:g}")
    if above and repeat_ok and enough:
        spreads = (
            ("maxima", max_spread, th2, min_spread < th3),
            ("minima", min_spread, th3, max_spread < th2),
        )
        for name, spread, th, other_ok in spreads:
            if other_ok and np.isfinite(spread) and abs(spread - th) < DOUBT * th:
                doubts.append(f"{name} spread {spread:.2f} is close to its threshold {th:g}")
    near_floor = abs(value_range - floor * sigma) < DOUBT * floor * sigma
    if repeat_ok and extremum_ok and enough and sigma > 0 and near_floor and not many_cycles:
        doubts.append(f"range {value_range:.3g} is close to the noise floor {floor * sigma:.3g}")

    period: float | None = None
    if rhythmic:
        try:
            period = estimate_period(t_in, y_in).period
        except NoPeriodError as exc:
            doubts.append(f"rhythmic, but no period could be estimated: {exc}")
    pattern = "rhythmic" if rhythmic else "discrete"
    if doubts:
        warnings.warn(
            f"doubtful {pattern} call: " + "; ".join(doubts), PatternAmbiguityWarning, stacklevel=2
        )
    maxima, minima = ev_max, ev_min
    return PatternAnalysis(
        pattern=pattern,
        repeat_ratio=float(ratio),
        maxima=tuple(float(v) for v in ys[maxima]),
        minima=tuple(float(v) for v in ys[minima]),
        maxima_t=tuple(float(v) for v in tu[maxima]),
        minima_t=tuple(float(v) for v in tu[minima]),
        period=period,
        repeat_test=bool(repeat_ok),
        extremum_test=bool(extremum_ok),
        max_spread=max_spread,
        min_spread=min_spread,
        value_range=value_range,
        noise=float(sigma),
        above_noise_floor=bool(above),
        ambiguous=bool(doubts),
        reason=reason,
        thresholds=(th1, th2, th3),
        method=method,
        n_cycles=0 if cyc is None else cyc.n_cycles,
        cycle_period=None if cyc is None else cyc.period,
        enough_cycles=bool(enough),
    )
