"""Every kernel runs as plain Python too (``NUMBA_DISABLE_JIT=1``), with the compiled
kernels' results: ``repro plan`` warms every kernel up before it plans, so one plain run
passes each kernel through plain Python."""

import json
import os
import subprocess
import sys

import pytest

from repro.cli import main

COARSE = ["--set", "step=0.3", "--set", "goal_tolerance=0.25", "--backend", "analytic"]
"""A lattice of 4,864 nodes: quick in plain Python."""
COSTS = ("dtheta", "steps", "dx")

PLAIN = """
import json, sys
from repro.cli import main
print(json.dumps([main(argv) for argv in json.loads(sys.argv[1])]))
"""
"""``repro plan`` once per command line in one process: one warm-up in plain Python."""


def argv(out, cost: str) -> list[str]:
    return ["plan", "paper-5.1", "--planner", "lattice-astar", *COARSE,
            "--set", f"astar_cost={cost}", "--out", str(out)]


def result(out) -> dict:
    data = json.loads(out.read_text())
    data.pop("timing")
    return data


@pytest.fixture(scope="module")
def plain(tmp_path_factory):
    """The three costs' plans in one child process (numba reads ``NUMBA_DISABLE_JIT`` when
    it is imported), by cost."""
    tmp = tmp_path_factory.mktemp("plain")
    commands = [argv(tmp / f"{cost}.json", cost) for cost in COSTS]
    cmd = [sys.executable, "-c", PLAIN, json.dumps(commands)]
    run = subprocess.run(cmd, capture_output=True, text=True,
                         env={**os.environ, "NUMBA_DISABLE_JIT": "1"})
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout.splitlines()[-1]) == [0, 0, 0], run.stderr
    return {cost: result(tmp / f"{cost}.json") for cost in COSTS}


@pytest.mark.slow
@pytest.mark.parametrize("cost", COSTS)
def test_lattice_astar_without_jit_plans_as_compiled(tmp_path, plain, cost):
    """The compiled plan in this process, the plain one from :func:`plain`."""
    assert main(argv(tmp_path / "jit.json", cost)) == 0
    assert plain[cost] == result(tmp_path / "jit.json")
