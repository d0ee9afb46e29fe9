"""epsilon on the data a DMP was fitted to reuses its derivatives, and only then."""

from __future__ import annotations

import numpy as np
import pytest

import toolbox as tb
from toolbox.dmp.cost import demo_states, fitted_demo_states
from toolbox.exceptions import DemonstrationError


@pytest.fixture
def fitted():
    t = np.linspace(0.0, 4.0, 800)
    y = 0.2 + 0.1 * np.sin(2 * np.pi * t / 0.9) + 0.03 * np.cos(4 * np.pi * t / 0.9)
    return t, y, tb.RhythmicDMP(15.0, 30).fit(t, y)


def test_equal_data_reuses_the_fit_and_gives_the_same_epsilon(fitted):
    t, y, dmp = fitted
    tt, states = fitted_demo_states(dmp, t.copy(), y[:, None].copy())
    assert tt is dmp.fit_data_[0]
    assert states[1] is dmp.fit_data_[2]  # the fit's velocity, not a new one
    _, fresh = demo_states(t, y)
    for a, b in zip(states, fresh, strict=True):
        np.testing.assert_array_equal(a, b)
    other = tb.RhythmicDMP(15.0, 30).set_state(dmp.state())  # no fit data: computed afresh
    assert other.fit_data_ is None
    assert tb.epsilon(dmp, t, y) == tb.epsilon(other, t, y)


def test_changed_or_bad_data_is_validated_and_differentiated_afresh(fitted):
    t, y, dmp = fitted
    y2 = y.copy()
    y2[400] += 0.05
    _, states = fitted_demo_states(dmp, t, y2)
    _, fresh = demo_states(t, y2)
    np.testing.assert_array_equal(states[2], fresh[2])
    assert not np.array_equal(states[2], dmp.fit_data_[3])
    assert tb.epsilon(dmp, t, y2) > tb.epsilon(dmp, t, y)
    bad = y.copy()
    bad[3] = np.nan
    with pytest.raises(DemonstrationError):
        tb.epsilon(dmp, t, bad)
    with pytest.raises(DemonstrationError):
        tb.epsilon(dmp, t, np.stack([y, y], axis=1))
