"""Shared fixtures, and the package's sizes listed at the end of a run of the index test."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import repro
from repro.robot.model import PUMA560
from repro.world.obstacles import Ball

MODULE_LINES = 300
FUNCTION_LINES = 60
"""About the size a reader holds in their head (STYLE.md): a signal to look, not a limit."""
SIZES = pytest.StashKey[bool]()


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


def package_sizes() -> list[str]:
    """The package's modules over :data:`MODULE_LINES` lines and functions over
    :data:`FUNCTION_LINES`, with their lengths."""
    package = Path(repro.__file__).parent
    big = []
    for path in sorted(package.rglob("*.py")):
        src = path.read_text()
        name = path.relative_to(package).as_posix()
        if (lines := src.count("\n")) > MODULE_LINES:
            big.append(f"{name}: {lines} lines")
        for node in ast.walk(ast.parse(src)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                length = node.end_lineno - node.lineno + 1
                if length > FUNCTION_LINES:
                    big.append(f"{name}:{node.name}: {length} lines")
    return big


def pytest_collection_finish(session: pytest.Session) -> None:
    session.config.stash[SIZES] = any(item.path.name == "test_index.py" for item in session.items)


def pytest_terminal_summary(terminalreporter, exitstatus, config: pytest.Config) -> None:
    """After a run that includes the index test, list what is over the sizes, to look at."""
    if not config.stash.get(SIZES, False):
        return
    big = package_sizes()
    title = f"modules over {MODULE_LINES} lines, functions over {FUNCTION_LINES} (to look at)"
    terminalreporter.write_sep("-", title)
    terminalreporter.write_line("\n".join(big) if big else "none")
