import numpy as np
import pytest
from utils import assert_close

from toolbox.demonstration import Demonstration
from toolbox.dmp import DiscreteDMP, RhythmicDMP, epsilon, epsilon_gradient
from toolbox.dmp.cost import check_k, epsilon_of
from toolbox.exceptions import InvalidParameterError, NotFittedError, ShapeMismatchError


def test_epsilon_is_eq_9_to_12(discrete):
    t, y = discrete
    dmp = DiscreteDMP(25.0, 30).fit(t, y)
    out, demo = dmp.rollout(), Demonstration(t, y)
    parts = [
        np.abs(a[:, 0] - b[:, 0]).sum()
        for a, b in zip(out.columns, (demo.Y, demo.Yd, demo.Ydd), strict=True)
    ]
    assert epsilon(dmp, t, y) == pytest.approx(sum(parts), rel=1e-12)
    assert epsilon(dmp, t, y, k=(2.0, 0.0, 0.5)) == pytest.approx(
        2 * parts[0] + 0.5 * parts[2], rel=1e-12
    )
    assert epsilon(dmp, t, y, k=(1, 0, 0)) < 0.01 * np.ptp(y) * t.size  # reproduction


def test_epsilon_decreases_with_more_basis_functions(discrete):
    t, y = discrete
    values = [epsilon(DiscreteDMP(25.0, n).fit(t, y), t, y) for n in (5, 20, 80)]
    assert values[0] > values[1] > values[2]


def test_epsilon_of_perfect_match_is_zero(rng):
    y = rng.normal(size=(3, 50))
    assert epsilon_of(tuple(y), tuple(y), (1.0, 1.0, 1.0)) == 0.0


def test_epsilon_on_a_rhythmic_model(rhythmic):
    t, y = rhythmic
    dmp = RhythmicDMP(25.0, 50, period=0.5).fit(t, y)
    assert 0 < epsilon(dmp, t, y, k=(1, 0, 0)) < 0.01 * np.ptp(y) * t.size


def test_bad_arguments(discrete):
    t, y = discrete
    with pytest.raises(NotFittedError):
        epsilon(DiscreteDMP(), t, y)
    dmp = DiscreteDMP().fit(t, y)
    for bad in ((1, 1), (1, -1, 1), (1, np.nan, 1), "abc", 3):
        with pytest.raises(InvalidParameterError, match="k must be"):
            epsilon(dmp, t, y, k=bad)
    with pytest.raises(ShapeMismatchError):
        epsilon(dmp, t, y[:-1])
    with pytest.raises(InvalidParameterError, match="smooth"):
        epsilon_gradient(dmp, t, y, smooth=-1.0)
    assert check_k([1, 2, 3]) == (1.0, 2.0, 3.0)


def test_gradient_value_matches_numeric(discrete):
    t, y = discrete
    dmp = DiscreteDMP(25.0, 30).fit(t, y)
    g = epsilon_gradient(dmp, t, y)
    assert_close(g.value, epsilon(dmp, t, y), rtol=1e-9, what="value")
