"""Shared fixtures."""

from __future__ import annotations

import numpy as np
import pytest

from repro.robot.model import PUMA560
from repro.world.obstacles import Ball


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20200122)


def random_joints(rng: np.random.Generator, n: int, n_joints: int = 6) -> np.ndarray:
    """Configurations drawn uniformly within Table 1's limits."""
    return rng.uniform(PUMA560.lower[:n_joints], PUMA560.upper[:n_joints], (n, n_joints))


def shell(centre, radius, n=60, ball=0.06):
    """n balls on a sphere about ``centre`` (a Fibonacci lattice): a goal walled off."""
    i = np.arange(n) + 0.5
    z, phi = 1 - 2 * i / n, np.pi * (1 + 5**0.5) * i
    r = np.sqrt(1 - z * z)
    pts = np.asarray(centre) + radius * np.stack([r * np.cos(phi), r * np.sin(phi), z], 1)
    return tuple(Ball(tuple(p), ball) for p in pts)
