import numpy as np
import pytest

from toolbox.exceptions import InvalidParameterError
from toolbox.robot import coverage, coverage_mask


def test_single_footprint_covers_its_area():
    # a 0.1 x 0.05 footprint centred in a 0.2 x 0.1 rectangle covers a quarter of it
    frac = coverage((0, 0, 0.2, 0.1), [[0.1, 0.05]], [0.0], (0.1, 0.05), resolution=0.001)
    assert frac == pytest.approx(0.25, abs=0.01)
    # rotated by 90 degrees it still covers 0.05 x 0.1 inside the rectangle
    frac = coverage((0, 0, 0.2, 0.1), [[0.1, 0.05]], [np.pi / 2], (0.1, 0.05), resolution=0.001)
    assert frac == pytest.approx(0.25, abs=0.01)


def test_sweep_covers_a_strip_and_touching_mask_counts():
    x = np.linspace(0.0, 0.2, 400)
    P = np.column_stack([x, np.full_like(x, 0.05)])
    full = coverage((0, 0, 0.2, 0.1), P, np.zeros_like(x), (0.02, 0.1), resolution=0.002)
    assert full > 0.99
    half = coverage(
        (0, 0, 0.2, 0.1), P, np.zeros_like(x), (0.02, 0.1), touching=x < 0.1, resolution=0.002
    )
    assert half == pytest.approx(0.55, abs=0.03)
    mask = coverage_mask((0, 0, 0.2, 0.1), P, 0.0, (0.02, 0.1), touching=x < 0.1)
    assert mask.shape == (50, 100) and mask[:, :40].all() and not mask[:, 70:].any()


def test_bad_inputs():
    with pytest.raises(InvalidParameterError, match="rectangle"):
        coverage((0, 0, -1, 1), [[0, 0]], [0], (0.1, 0.1))
    with pytest.raises(InvalidParameterError, match="footprint"):
        coverage((0, 0, 1, 1), [[0, 0]], [0], (0.0, 0.1))
    with pytest.raises(InvalidParameterError, match="touching"):
        coverage((0, 0, 1, 1), [[0, 0]], [0], (0.1, 0.1), touching=[True, False])
