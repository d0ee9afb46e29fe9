"""Shared fixtures: short, smooth, seeded demonstrations."""

from __future__ import annotations

import numpy as np
import pytest
from utils import discrete_demo, rhythmic_demo, wipe_demo


@pytest.fixture
def discrete() -> tuple[np.ndarray, np.ndarray]:
    return discrete_demo()


@pytest.fixture
def wipe() -> tuple[np.ndarray, np.ndarray]:
    return wipe_demo()


@pytest.fixture
def rhythmic() -> tuple[np.ndarray, np.ndarray]:
    return rhythmic_demo()


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(0)
