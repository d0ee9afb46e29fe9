"""Tests of toolbox.analysis.similarity (Eq. 13)."""

from __future__ import annotations

import numpy as np
import pytest

from toolbox.analysis import ZeroWeightsError, weight_similarity
from toolbox.exceptions import InvalidParameterError, NonFiniteError, ShapeMismatchError


def test_parallel_antiparallel_orthogonal() -> None:
    w = np.array([1.0, -2.0, 3.0])
    assert weight_similarity(w, w) == pytest.approx(1.0, abs=1e-15)
    assert weight_similarity(w, 7.5 * w) == pytest.approx(1.0, abs=1e-15)
    assert weight_similarity(w, -w) == pytest.approx(-1.0, abs=1e-15)
    assert weight_similarity([1.0, 0.0], [0.0, 2.0]) == pytest.approx(0.0, abs=1e-15)


def test_matches_formula_on_random_vectors() -> None:
    rng = np.random.default_rng(0)
    for _ in range(50):
        n = int(rng.integers(1, 200))
        a, b = rng.standard_normal(n), rng.standard_normal(n)
        expected = a @ b / (np.linalg.norm(a) * np.linalg.norm(b))
        r = weight_similarity(a, b)
        assert r == pytest.approx(expected, abs=1e-12)
        assert -1.0 <= r <= 1.0
        assert weight_similarity(b, a) == pytest.approx(r, abs=1e-15)  # symmetric


def test_extreme_magnitudes_do_not_overflow() -> None:
    w = np.array([1e200, 2e200, -1e200])
    assert weight_similarity(w, w * 1e-300) == pytest.approx(1.0, abs=1e-12)


def test_errors() -> None:
    with pytest.raises(ShapeMismatchError, match="same number of basis functions"):
        weight_similarity([1.0, 2.0], [1.0, 2.0, 3.0])
    with pytest.raises(ZeroWeightsError, match="w_b is a zero vector"):
        weight_similarity([1.0, 2.0], [0.0, 0.0])
    with pytest.raises(InvalidParameterError):  # ZeroWeightsError is one
        weight_similarity([0.0], [1.0])
    with pytest.raises(NonFiniteError):
        weight_similarity([1.0, np.nan], [1.0, 2.0])
    with pytest.raises(ShapeMismatchError, match="one-dimensional"):
        weight_similarity(np.ones((2, 2)), np.ones((2, 2)))
    with pytest.raises(ShapeMismatchError, match="empty"):
        weight_similarity([], [])
    with pytest.raises(ShapeMismatchError, match="numeric"):
        weight_similarity(["a", "b"], [1.0, 2.0])
