"""The warm-up compiles every kernel production uses, with the argument types production
passes: after it, real plans (jump-outs, fallbacks, both backends) compile and load
nothing."""

import json
import os
import subprocess
import sys
from pathlib import Path

from repro.planners.extras import ompl_installed
from repro.runs.warm import dispatchers, warm

ROOT = Path(__file__).resolve().parents[2]
TRAP = str(ROOT / "scenarios/head-on/table7/s2.toml")
"""A generated scenario on which the improved planner jumps out and improved-complete
falls back (checked below, so the test cannot silently lose them)."""

PRODUCTION = """
import json, sys
import repro.planners.improved.complete as complete
from repro.runs.execute import run_plan
from repro.runs.warm import dispatchers, warm
from repro.scenarios.load import load_scenario

warm()
kernels = dispatchers()
before = {name: set(map(str, d.signatures)) for name, d in kernels.items()}
with_ompl = complete.ompl_installed
plans = []
for spec, planner, backend, overrides, no_ompl in json.loads(sys.argv[1]):
    complete.ompl_installed = (lambda: False) if no_ompl else with_ompl
    r = run_plan(load_scenario(spec), planner, 0, backend, overrides)
    plans.append([planner, backend, len(r.extreme_points), len(r.extra.get("fallbacks", []))])
gained = {n: sorted(set(map(str, d.signatures)) - before[n]) for n, d in kernels.items()}
print(json.dumps({"gained": {n: s for n, s in gained.items() if s}, "plans": plans}))
"""
"""Warm up, then plan the tasks of argv[1] as production does; print what each kernel
gained (compiled or loaded) during the plans, and what the plans did."""


def production_tasks() -> list:
    """(scenario, planner, backend, overrides, without OMPL) of the plans checked."""
    tasks = []
    for backend in ("analytic", "bullet"):
        for planner in ("improved", "baseline", "improved-complete"):
            for spec in ("paper-5.2", TRAP):
                tasks.append((spec, planner, backend, {}, False))
        tasks.append((TRAP, "improved-complete", backend, {}, True))  # the lattice A* fallback
        tasks.append(("paper-5.2", "lattice-astar", backend, {}, False))
        tasks.append(("paper-5.1", "improved", backend, {"selection": "eq17"}, False))
        tasks.append(("paper-5.1", "baseline", backend, {"selection": "potential"}, False))
        tasks.append((TRAP, "improved", backend, {"bqga_quantum": 0.0314159}, False))
        tasks.append(("paper-5.1", "improved", backend, {"goal_snap": True}, False))
        if ompl_installed():
            tasks.append((TRAP, "rrtconnect", backend, {}, False))
    for cost in ("steps", "dx"):
        tasks.append(("paper-5.1", "lattice-astar", "analytic", {"astar_cost": cost}, False))
    return tasks


def test_after_the_warm_up_production_compiles_nothing():
    tasks = production_tasks()
    out = subprocess.run(
        [sys.executable, "-c", PRODUCTION, json.dumps(tasks)],
        capture_output=True, text=True, timeout=900, env=os.environ,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout.splitlines()[-1])
    assert report["gained"] == {}, "compiled after the warm-up: " + ", ".join(report["gained"])
    plans = report["plans"]
    for backend in ("analytic", "bullet"):  # the trap was met: jump-outs and fallbacks ran
        assert any(p[0] == "improved" and p[1] == backend and p[2] for p in plans)
        assert any(p[0] == "baseline" and p[1] == backend and p[2] for p in plans)
        assert sum(p[0] == "improved-complete" and p[1] == backend and p[3] > 0 for p in plans) >= 2


def test_the_warm_up_runs_once_per_process():
    warm()
    before = {name: len(d.signatures) for name, d in dispatchers().items()}
    assert warm() == 0.0
    assert {name: len(d.signatures) for name, d in dispatchers().items()} == before


def test_every_kernel_module_is_searched():
    modules = {name.rsplit(".", 1)[0] for name in dispatchers()}
    kernels = ROOT / "repro" / "kernels"
    files = {f"repro.kernels.{p.stem}" for p in kernels.glob("*.py") if p.stem != "__init__"}
    assert modules == files
