"""Shared fixtures."""

from __future__ import annotations

import numpy as np
import pytest

from repro.robot.model import PUMA560


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20200122)


def random_joints(rng: np.random.Generator, n: int, n_joints: int = 6) -> np.ndarray:
    """Configurations drawn uniformly within Table 1's limits."""
    return rng.uniform(PUMA560.lower[:n_joints], PUMA560.upper[:n_joints], (n, n_joints))
