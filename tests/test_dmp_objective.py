import numpy as np
import pytest
from utils import discrete_demo, rhythmic_demo

from toolbox.dmp import DiscreteDMP, FitObjective, RhythmicDMP, epsilon
from toolbox.exceptions import InvalidParameterError


@pytest.mark.parametrize("pattern", ["discrete", "rhythmic"])
@pytest.mark.parametrize("regression", ["lwr", "ridge"])
def test_call_equals_epsilon_of_fitted(pattern, regression):
    t, y = discrete_demo(n=801) if pattern == "discrete" else rhythmic_demo(n=801)
    obj = FitObjective(
        pattern, t, y, regression=regression, period=0.5 if pattern == "rhythmic" else None
    )
    for alpha_z, nfs in ((25.0, 50), (3.0, 7), (48.0, 150), (25.0, 50)):
        model = obj.fitted(alpha_z, nfs)
        assert isinstance(model, DiscreteDMP if pattern == "discrete" else RhythmicDMP)
        assert obj(alpha_z, nfs) == pytest.approx(epsilon(model, t, y), rel=1e-9)


def test_period_estimated_once():
    t, y = rhythmic_demo(n=801)
    obj = FitObjective("rhythmic", t, y)
    assert obj.period == pytest.approx(0.5, rel=0.01)
    model = obj.fitted(25.0, 20)
    assert model.period_ == obj.period and model.anchor_ == obj.anchor
    assert obj(25.0, 20) == pytest.approx(epsilon(model, t, y), rel=1e-9)


@pytest.mark.parametrize("pattern", ["discrete", "rhythmic"])
def test_total_derivative_matches_central_differences(pattern):
    """d eps / d alpha_z, weights refit (exact |.|): FD step 1e-4, agreement rel. 1e-4."""
    t, y = discrete_demo(n=401) if pattern == "discrete" else rhythmic_demo(n=401)
    obj = FitObjective(pattern, t, y, period=0.5 if pattern == "rhythmic" else None)
    for alpha_z, nfs in ((20.0, 25), (5.0, 10)):
        value, grad = obj.value_and_grad(alpha_z, nfs)
        assert value == pytest.approx(obj(alpha_z, nfs), rel=1e-9)  # CasADi == numeric
        h = 1e-4
        fd = (obj(alpha_z + h, nfs) - obj(alpha_z - h, nfs)) / (2 * h)
        assert grad == pytest.approx(fd, rel=1e-4, abs=1e-9 * value)
    value_s, _ = obj.value_and_grad(20.0, 25, smooth=1e-4)
    assert 0 <= obj(20.0, 25) - value_s <= 3 * t.size * 1e-4  # within delta per residual


def test_bad_arguments():
    t, y = discrete_demo(n=101)
    with pytest.raises(InvalidParameterError, match="pattern"):
        FitObjective("periodic", t, y)
    obj = FitObjective("discrete", t, y)
    with pytest.raises(InvalidParameterError, match="alpha_z"):
        obj(0.0, 10)
    with pytest.raises(InvalidParameterError, match="nfs"):
        obj(10.0, 1)
    with pytest.raises(InvalidParameterError, match="alpha_z"):
        obj.value_and_grad(-1.0, 10)


def test_non_uniform_grid_objective(rng):
    t, y = discrete_demo(n=1001)
    tj = np.sort(np.concatenate([[0.0, 1.0], rng.uniform(0, 1, 300)]))
    obj = FitObjective("discrete", tj, np.interp(tj, t, y))
    assert obj(25.0, 20) == pytest.approx(
        epsilon(obj.fitted(25.0, 20), tj, np.interp(tj, t, y)), rel=1e-9
    )
