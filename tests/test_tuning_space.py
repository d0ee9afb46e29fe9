"""SearchSpace: validation and the map between (alpha_z, nfs) and the unit square."""

from __future__ import annotations

import numpy as np
import pytest
from utils import assert_close

from toolbox.exceptions import InvalidParameterError, ToolboxError
from toolbox.tuning import InvalidBoundsError, SearchSpace


def test_default_bounds_are_the_papers() -> None:
    s = SearchSpace()
    assert s.alpha_bounds == (0.01, 50.0) and s.nfs_bounds == (2, 200)
    assert len(s.nfs_values) == 199 and s.nfs_values[0] == 2 and s.nfs_values[-1] == 200


def test_round_trips() -> None:
    s = SearchSpace()
    n = s.nfs_values
    assert np.array_equal(s.unit_to_nfs(s.nfs_to_unit(n)), n)
    assert_close(s.nfs_to_unit([2, 200]), [0.0, 1.0], atol=1e-15, what="nfs ends")
    alpha = np.geomspace(0.01, 50.0, 17)
    assert_close(s.unit_to_alpha(s.alpha_to_unit(alpha)), alpha, rtol=1e-12, what="alpha")
    # log scale: the geometric mean of the bounds is the middle
    assert_close(s.alpha_to_unit(np.sqrt(0.01 * 50.0)), 0.5, atol=1e-12, what="middle")
    # outside the square: clipped into the bounds, nearest nfs
    assert s.unit_to_alpha(1.5) == 50.0 and s.unit_to_alpha(-1.0) == 0.01
    assert s.unit_to_nfs(2.0) == 200 and s.unit_to_nfs(-0.3) == 2
    assert s.to_unit([1.0, 2.0], [10, 20]).shape == (2, 2)


@pytest.mark.parametrize(
    ("alpha_bounds", "nfs_bounds", "match"),
    [
        ((5.0, 1.0), (2, 200), "lo < hi"),
        ((1.0, 1.0), (2, 200), "lo < hi"),
        ((0.0, 50.0), (2, 200), "positive"),
        ((-1.0, 50.0), (2, 200), "positive"),
        ((float("nan"), 50.0), (2, 200), "finite"),
        (("a", 50.0), (2, 200), "number"),
        ((0.01, 50.0), (1, 200), "at least 2"),
        ((0.01, 50.0), (0, 1), "at least 2"),
        ((0.01, 50.0), (60, 50), "lo <= hi"),
        ((0.01, 50.0), (2.5, 50), "integers"),
        ((0.01,), (2, 200), "pair"),
        ((0.01, 50.0), 7, "pair"),
    ],
)
def test_bad_bounds(alpha_bounds, nfs_bounds, match) -> None:
    with pytest.raises(InvalidBoundsError, match=match) as info:
        SearchSpace(alpha_bounds=alpha_bounds, nfs_bounds=nfs_bounds)
    assert isinstance(info.value, ToolboxError) and isinstance(info.value, InvalidParameterError)


def test_equal_nfs_bounds_are_allowed_and_integral_floats_accepted() -> None:
    s = SearchSpace(nfs_bounds=(30.0, 30))  # type: ignore[arg-type]
    assert s.nfs_bounds == (30, 30) and s.nfs_to_unit(30) == 0.0 and s.unit_to_nfs(0.7) == 30
