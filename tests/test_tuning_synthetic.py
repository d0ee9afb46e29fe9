"""Synthetic objectives with known optima for the tuning tests (and a check of their gradients).

They have the call shape of toolbox.dmp.FitObjective: obj(alpha_z, nfs) -> epsilon and
obj.value_and_grad(alpha_z, nfs) -> (epsilon, d epsilon / d alpha_z).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from utils import assert_close


class Bowl:
    """1 + 2 u^2 + 0.5 v^2 + 0.3 u v, u = log(alpha_z / 3), v = log(nfs / 40): min 1 at (3, 40)."""

    pattern = "discrete"
    alpha_star, nfs_star, minimum = 3.0, 40, 1.0

    def __init__(self) -> None:
        self.calls: list[tuple[float, int]] = []
        self.grad_calls = 0

    @staticmethod
    def _uv(alpha_z: float, nfs: int) -> tuple[float, float]:
        return math.log(alpha_z / 3.0), math.log(nfs / 40.0)

    def __call__(self, alpha_z: float, nfs: int) -> float:
        self.calls.append((alpha_z, nfs))
        u, v = self._uv(alpha_z, nfs)
        return 1.0 + 2.0 * u * u + 0.5 * v * v + 0.3 * u * v

    def value_and_grad(self, alpha_z: float, nfs: int) -> tuple[float, float]:
        self.grad_calls += 1
        u, v = self._uv(alpha_z, nfs)
        return 1.0 + 2.0 * u * u + 0.5 * v * v + 0.3 * u * v, (4.0 * u + 0.3 * v) / alpha_z


class Saturating:
    """(1 + 50 / nfs) (1 + u^2), u = log(alpha_z / 3): like the paper's epsilon, best at nfs_hi.

    With tolerance tol, the smallest nfs within (1 + tol) of the value at nfs = 200, alpha_z = 3
    is the least integer nfs >= 50 / ((1 + tol) * 1.25 - 1).
    """

    pattern = "discrete"

    def __call__(self, alpha_z: float, nfs: int) -> float:
        u = math.log(alpha_z / 3.0)
        return (1.0 + 50.0 / nfs) * (1.0 + u * u)

    def value_and_grad(self, alpha_z: float, nfs: int) -> tuple[float, float]:
        u = math.log(alpha_z / 3.0)
        return (1.0 + 50.0 / nfs) * (1.0 + u * u), (1.0 + 50.0 / nfs) * 2.0 * u / alpha_z

    @staticmethod
    def smallest_nfs(tolerance: float) -> int:
        return math.ceil(50.0 / ((1.0 + tolerance) * 1.25 - 1.0) - 1e-12)


class NoGradient:
    """Bowl without value_and_grad (no polish possible)."""

    def __init__(self) -> None:
        self._bowl = Bowl()

    def __call__(self, alpha_z: float, nfs: int) -> float:
        return self._bowl(alpha_z, nfs)


@pytest.mark.parametrize("objective", [Bowl(), Saturating()], ids=["bowl", "saturating"])
@pytest.mark.parametrize(("alpha_z", "nfs"), [(0.05, 3), (2.0, 40), (30.0, 190)])
def test_synthetic_gradients_match_central_differences(objective, alpha_z, nfs) -> None:
    value, grad = objective.value_and_grad(alpha_z, nfs)
    h = 1e-6 * alpha_z
    fd = (objective(alpha_z + h, nfs) - objective(alpha_z - h, nfs)) / (2 * h)
    assert value == objective(alpha_z, nfs)
    assert_close(grad, fd, rtol=1e-6, atol=1e-8, what="d eps / d alpha_z")


def test_saturating_smallest_nfs_is_the_threshold() -> None:
    obj = Saturating()
    for tol in (0.1, 0.5, 1.0):
        n = obj.smallest_nfs(tol)
        threshold = (1 + tol) * obj(3.0, 200)
        assert obj(3.0, n) <= threshold < obj(3.0, n - 1)
    assert np.isclose(obj(3.0, 200), 1.25)
