"""Tests of toolbox.dmp.period.estimate_period on seeded synthetic families."""

from __future__ import annotations

import numpy as np
import pytest

from toolbox.datasets import rhythmic_family, rhythmic_signal
from toolbox.dmp.period import NoPeriodError, PeriodEstimate, estimate_period
from toolbox.exceptions import (
    ConstantSignalError,
    InvalidParameterError,
    NonFiniteError,
    ShapeMismatchError,
    TooFewSamplesError,
)


def _relative_errors(signals: list) -> np.ndarray:
    return np.array([abs(estimate_period(s.t, s.y).period - s.period) / s.period for s in signals])


def test_clean_sinusoid_is_exact() -> None:
    t = np.arange(0.0, 8.0, 1.0 / 30.0)
    y = 0.3 + 0.05 * np.sin(2 * np.pi * t / 1.3 + 0.4)
    est = estimate_period(t, y)
    assert isinstance(est, PeriodEstimate)
    assert est.period == pytest.approx(1.3, rel=1e-4)
    assert est.anchor == pytest.approx(0.3, abs=1e-3)
    assert est.amplitude == pytest.approx(0.05, rel=1e-3)
    assert est.n_periods == pytest.approx(8.0 / 1.3, rel=0.02)
    assert est.r_squared > 0.9999
    assert est.correlation > 0.95


def test_phase_of_the_fundamental() -> None:
    t = np.arange(0.0, 8.0, 1.0 / 30.0)
    est = estimate_period(t, 0.1 + 0.05 * np.cos(2 * np.pi * t / 1.3 - 0.7))
    assert est.active_start == pytest.approx(0.0)
    assert est.phase == pytest.approx(0.7, abs=1e-3)


def test_amplitude_is_half_peak_to_peak_with_harmonics() -> None:
    # a strong 2nd harmonic: half peak-to-peak of the waveform, and not the half period
    t = np.arange(0.0, 8.0, 1.0 / 30.0)
    y = 0.02 * np.cos(2 * np.pi * t / 1.2) + 0.03 * np.cos(4 * np.pi * t / 1.2 + 0.5)
    est = estimate_period(t, y)
    assert est.period == pytest.approx(1.2, rel=1e-3)
    assert est.amplitude == pytest.approx(0.5 * np.ptp(y), rel=0.01)


def test_family_at_least_three_periods_within_one_percent() -> None:
    # 30 Hz, 1 mm noise, ramp-in from rest, drifting and swaying anchor, jitter up to 3 %
    errors = _relative_errors(rhythmic_family(150, seed=11, min_cycles=3.0))
    assert np.max(errors) <= 0.01, f"worst {np.max(errors):.4f}"
    assert np.median(errors) <= 0.002


def test_family_at_least_two_periods() -> None:
    # two periods after the ramp-in: measured 3/300 just above 1 % (short, jittered, swaying)
    errors = _relative_errors(rhythmic_family(200, seed=12, min_cycles=2.0))
    assert np.mean(errors <= 0.01) >= 0.98, f"{np.sum(errors > 0.01)} above 1 %"
    assert np.max(errors) <= 0.02


def test_family_no_jitter_within_one_percent() -> None:
    errors = _relative_errors(rhythmic_family(100, seed=13, min_cycles=2.0, max_jitter=0.0))
    assert np.mean(errors <= 0.01) >= 0.98
    assert np.median(errors) <= 0.001


def test_anchor_and_amplitude_on_family() -> None:
    for s in rhythmic_family(60, seed=14, min_cycles=3.0):
        est = estimate_period(s.t, s.y)
        # truth: mean centre over the part at full amplitude, nominal amplitude at mid-recording;
        # drift, sway, ramp-in and windows differ (measured at most 0.15 and 0.16 on 300 signals)
        assert abs(est.anchor - s.anchor) <= 0.2 * s.amplitude
        assert abs(est.amplitude - s.amplitude) <= 0.2 * s.amplitude


def test_dense_resampled_signal() -> None:
    # the learning preprocessing resamples 30 Hz recordings to 1 kHz
    for seed in range(4):
        s = rhythmic_signal(period=1.1, cycles=5.0, rate_hz=1000.0, jitter=0.02, seed=seed)
        assert abs(estimate_period(s.t, s.y).period - s.period) <= 0.01 * s.period


def test_non_uniform_time_stamps() -> None:
    rng = np.random.default_rng(0)
    t = np.sort(rng.uniform(0.0, 8.0, 240))
    y = 0.05 * np.sin(2 * np.pi * t / 1.1) + 0.001 * rng.standard_normal(t.size)
    assert estimate_period(t, y).period == pytest.approx(1.1, rel=0.01)


def test_column_vector_accepted() -> None:
    t = np.arange(0.0, 6.0, 1.0 / 30.0)
    y = np.sin(2 * np.pi * t / 0.9)[:, None]
    assert estimate_period(t, y).period == pytest.approx(0.9, rel=1e-3)


def test_noise_has_no_period() -> None:
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 8.0, 1.0 / 30.0)
    with pytest.raises(NoPeriodError, match="repetition"):
        estimate_period(t, 0.3 + 0.001 * rng.standard_normal(t.size))


def test_too_few_periods() -> None:
    t = np.arange(0.0, 2.4, 1.0 / 30.0)  # 1.6 periods of 1.5 s
    with pytest.raises(NoPeriodError):
        estimate_period(t, np.sin(2 * np.pi * t / 1.5), min_periods=2.0)


def test_bad_inputs() -> None:
    t = np.arange(0.0, 4.0, 0.1)
    y = np.sin(t)
    with pytest.raises(ConstantSignalError):
        estimate_period(t, np.ones_like(t))
    with pytest.raises(ShapeMismatchError, match="one dimension"):
        estimate_period(t, np.column_stack([y, y]))
    with pytest.raises(ShapeMismatchError):
        estimate_period(t, y[:-1])
    with pytest.raises(TooFewSamplesError):
        estimate_period(t[:5], y[:5])
    bad = y.copy()
    bad[3] = np.nan
    with pytest.raises(NonFiniteError):
        estimate_period(t, bad)
    with pytest.raises(InvalidParameterError, match="harmonics"):
        estimate_period(t, y, harmonics=0)
    with pytest.raises(InvalidParameterError, match="min_periods"):
        estimate_period(t, y, min_periods=0.5)
    with pytest.raises(InvalidParameterError, match="min_correlation"):
        estimate_period(t, y, min_correlation=1.5)


def test_a_pause_does_not_turn_the_period_into_a_multiple() -> None:
    # after a pause of one period the phase is shifted: the normalised autocorrelation of long
    # lags (short overlaps) is higher than at the period; the biased ranking keeps the period
    t = np.arange(0.0, 20.0, 1.0 / 30.0)
    w = 2 * np.pi / 1.5
    y = 0.05 * np.sin(w * np.where(t < 8, t, np.where(t < 9.5, 8, t - 1.5)))
    y = y + np.random.default_rng(0).normal(0.0, 0.001, t.size)
    est = estimate_period(t, y)
    assert est.coarse_period == pytest.approx(1.5, rel=0.02)
    assert est.period == pytest.approx(1.5, rel=0.01)


@pytest.mark.parametrize("coarse", [1.17, 1.25, 1.38])
def test_refinement_finds_the_frequency_between_grid_points(coarse: float) -> None:
    # a trend and two harmonics, the coarse period 4-10 % off: the cubic through the residual's
    # values and slopes lands on the true frequency (measured 1e-9 relative or better), not on a
    # grid point (the grid step is 1/48 of the frequency here)
    from toolbox.dmp.period_refine import fit_fourier

    t = np.arange(0.0, 8.0, 1.0 / 30.0)
    w = 2 * np.pi / 1.3
    y = 0.2 + 0.01 * t + 0.05 * np.sin(w * t + 0.4) + 0.015 * np.cos(2 * w * t)
    fit = fit_fourier(t, y, coarse, 4)
    assert fit.omega == pytest.approx(w, rel=1e-7)
    assert np.max(np.abs(fit.resid)) < 1e-7  # [m], the fit is exact at that frequency
