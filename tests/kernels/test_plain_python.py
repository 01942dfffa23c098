"""Every kernel runs as plain Python too (``NUMBA_DISABLE_JIT=1``), with the compiled
kernels' results."""

import json
import os
import subprocess
import sys

import pytest

COARSE = ["--set", "step=0.3", "--set", "goal_tolerance=0.25", "--backend", "analytic"]
"""A lattice of 4,864 nodes: quick in plain Python."""


def plan(out, cost: str, **env) -> dict:
    cmd = [sys.executable, "-m", "repro.cli", "plan", "paper-5.1", "--planner", "lattice-astar"]
    cmd += [*COARSE, "--set", f"astar_cost={cost}", "--out", str(out)]
    run = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, **env})
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    result.pop("timing")
    return result


@pytest.mark.parametrize(
    "cost",  # one cost in the fast tier; the other two (the same code path) in the slow one
    [
        "dtheta",
        pytest.param("steps", marks=pytest.mark.slow),
        pytest.param("dx", marks=pytest.mark.slow),
    ],
)
def test_lattice_astar_without_jit_plans_as_compiled(tmp_path, cost):
    compiled = plan(tmp_path / "jit.json", cost)
    plain = plan(tmp_path / "plain.json", cost, NUMBA_DISABLE_JIT="1")
    assert plain == compiled
