"""Tests of toolbox.analysis.noise.estimate_noise."""

from __future__ import annotations

import numpy as np
import pytest

from toolbox import Demonstration
from toolbox.analysis import estimate_noise
from toolbox.datasets import pattern_family
from toolbox.exceptions import ShapeMismatchError, TooFewSamplesError


def test_estimate_noise_on_raw_and_resampled() -> None:
    # measured 0.65-1.32 of the true 1 mm over 300 signals of all cases
    for s in pattern_family(60, seed=8):
        assert 0.5e-3 <= estimate_noise(s.t, s.y) <= 1.5e-3, s.case
        dense = Demonstration(s.t, s.y).resample(1000.0)
        assert 0.5e-3 <= estimate_noise(dense.t, dense.Y[:, 0]) <= 1.5e-3, s.case
    t = np.arange(0.0, 4.0, 1.0 / 30.0)
    assert estimate_noise(t, np.sin(t)) < 1e-5
    with pytest.raises(ShapeMismatchError):
        estimate_noise(t, np.column_stack([t, t]))
    with pytest.raises(TooFewSamplesError):
        estimate_noise(t[:5], t[:5])


def test_noise_scales_with_the_noise() -> None:
    rng = np.random.default_rng(0)
    t = np.arange(0.0, 6.0, 1.0 / 30.0)
    y = 0.05 * np.sin(2 * np.pi * t / 1.1)
    for sigma in (0.0005, 0.002, 0.005):
        assert estimate_noise(t, y + sigma * rng.standard_normal(t.size)) == pytest.approx(
            sigma, rel=0.25
        )
