"""The warm-up compiles every kernel production uses, with the argument types production
passes: after it, real plans (jump-outs, fallbacks, both backends, other arms) compile and
load nothing; and no record's time holds a compile."""

import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

import pytest

from repro.cli.warmup import ARM_NOTICE, NOTICE
from repro.planners.extras import ompl_installed
from repro.runs.warm import dispatchers, warm

ROOT = Path(__file__).resolve().parents[2]
TRAP = str(ROOT / "scenarios/head-on/table7/s2.toml")
"""A generated scenario on which the improved planner jumps out and improved-complete
falls back (checked below, so the test cannot silently lose them)."""

PRODUCTION = """
import json, sys
import repro.planners.complete as complete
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
    fallbacks = len(r.fallback.started) if r.fallback else 0
    plans.append([planner, backend, len(r.extreme_points), fallbacks])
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


@pytest.mark.slow
def test_after_the_warm_up_production_compiles_nothing():
    """Slow tier: end to end, a fresh process plans every planner on both backends (28
    plans); the warm-up's own tests below stay in the fast tier."""
    tasks = production_tasks()
    out = subprocess.run(
        [sys.executable, "-c", PRODUCTION, json.dumps(tasks)],
        capture_output=True, text=True, timeout=900, env=os.environ,
    )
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


def test_every_compiled_kernel_is_searched():
    found = dispatchers()
    kernels = ROOT / "repro" / "kernels"
    for path in kernels.glob("*.py"):
        compiled = path.read_text().count("\n@kernel\n")
        module = f"repro.kernels.{path.stem}"
        assert sum(name.rsplit(".", 1)[0] == module for name in found) == compiled, module


SWEEP = ["sweep", "paper-5.1", "paper-5.2", "--param", "b=1", "--seeds", "0-4"]
PLAN_COUNTING = """
import sys
from repro.cli import main
from repro.runs.warm import cache_misses
code = main(sys.argv[1:])
print(cache_misses())
sys.exit(code)
"""
"""Run ``repro ARGS`` in this process, then print how many kernels it compiled."""


@pytest.mark.slow
def test_on_a_cold_cache_the_compile_is_in_no_record_and_in_no_later_process(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    out = tmp_path / "sweep.jsonl"
    args = ["--backend", "analytic", "--workers", "1", "--out", str(out), "--no-progress"]
    cold = subprocess.run(
        [sys.executable, "-m", "repro.cli", *SWEEP, *args],
        capture_output=True, text=True, timeout=900, env=env,
    )
    assert cold.returncode == 0, cold.stderr
    assert cold.stderr.count(NOTICE) == 1  # it compiled, and said so once
    times = [json.loads(line)["timing"]["plan_s"] for line in out.read_text().splitlines()]
    assert len(times) == 10
    assert max(times) <= 5 * statistics.median(times), times

    again = subprocess.run(  # as `repro plan` after `make install`
        [sys.executable, "-c", PLAN_COUNTING, "plan", "paper-5.1", "--backend", "analytic"],
        capture_output=True, text=True, timeout=300, env=env,
    )
    assert again.returncode == 0, again.stderr
    assert again.stdout.split() == ["0"]  # no kernel missed the cache
    assert NOTICE not in again.stderr
    warmed = subprocess.run(
        [sys.executable, "-m", "repro.runs.warm"],
        capture_output=True, text=True, timeout=300, env=env,
    )
    assert warmed.returncode == 0, warmed.stderr
    assert "loaded from the cache" in warmed.stderr


def arm_commands() -> list[list[str]]:
    """``repro plan`` of other arms than the PUMA560, as production runs them: both of
    MotionBenchMaker's arms (6 and 7 joints) under the paper's walks, a PUMA scenario
    posed to the iiwa (a goal point), the wrist kept at its start, and with OMPL the
    complete planner and RRT-Connect to a goal point (its numeric IK)."""
    ur5 = str(ROOT / "scenarios/mbm/ur5/box/box-0001.toml")
    panda = str(ROOT / "scenarios/mbm/panda/box/box-0001.toml")
    commands = [["plan", s, "--planner", p] for s in (ur5, panda) for p in ("improved", "baseline")]
    commands.append(["plan", "paper-5.1", "--robot", "iiwa", "--planner", "improved"])
    commands.append(["plan", panda, "--planner", "baseline", "--wrist", "start"])
    if ompl_installed():
        commands.append(["plan", ur5, "--planner", "improved-complete"])
        commands.append(["plan", "paper-5.2", "--robot", "ur5", "--planner", "rrtconnect"])
    return commands


ARM_PRODUCTION = """
import json, sys
from repro.cli import main
from repro.runs.kernel_cache import cache_misses, dispatchers
from repro.runs.warm import warm

warm()
kernels = dispatchers()
before = {name: set(map(str, d.signatures)) for name, d in kernels.items()}
misses = cache_misses()
codes = [main(argv) for argv in json.loads(sys.argv[1])]
gained = {n: sorted(set(map(str, d.signatures)) - before[n]) for n, d in kernels.items()}
gained = {n: s for n, s in gained.items() if s}
print(json.dumps({"gained": gained, "compiled": cache_misses() - misses, "codes": codes}))
"""
"""Warm up, then run the ``repro`` commands of argv[1]; print what each kernel gained
(compiled or loaded) during them, how many compiles they started and their exit codes."""


@pytest.mark.slow
def test_after_the_warm_up_an_arm_plan_compiles_and_loads_nothing():
    """Slow tier: a fresh process warms up, then plans other arms (about 20 s)."""
    commands = arm_commands()
    out = subprocess.run(
        [sys.executable, "-c", ARM_PRODUCTION, json.dumps(commands)],
        capture_output=True, text=True, timeout=900, env=os.environ,
    )
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout.splitlines()[-1])
    assert report["gained"] == {}, "loaded after the warm-up: " + ", ".join(report["gained"])
    assert report["compiled"] == 0
    # seed 0's outcomes: the box traps both walks on both arms (the Panda's wrist cannot
    # move first, nor last when kept at its start); the iiwa's walk and OMPL's reach
    assert report["codes"] == [1, 1, 1, 1, 0, 1, 0, 0][: len(commands)], out.stderr


@pytest.mark.slow
def test_after_the_install_warm_up_on_a_cold_cache_an_arm_command_compiles_nothing(tmp_path):
    """``make install``'s warm-up on an empty cache, then a first arm plan in a fresh
    process: it neither compiles nor says so (about 2 minutes on two cores)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    warmed = subprocess.run(
        [sys.executable, "-m", "repro.runs.warm"],
        capture_output=True, text=True, timeout=900, env=env,
    )
    assert warmed.returncode == 0, warmed.stderr
    assert "compiled" in warmed.stderr
    ur5 = str(ROOT / "scenarios/mbm/ur5/box/box-0001.toml")
    first = subprocess.run(
        [sys.executable, "-c", PLAN_COUNTING, "plan", ur5, "--planner", "baseline"],
        capture_output=True, text=True, timeout=300, env=env,
    )
    assert first.returncode == 1, first.stderr  # the box traps the baseline (seed 0)
    assert "box-0001 baseline seed 0 (ur5, 6 joints, lattice joints 1-3): FAILED" in first.stderr
    assert first.stdout.split() == ["0"]  # no kernel missed the cache
    assert "compiling" not in first.stderr


PUMA_OWN = {"checks", "astar", "step", "lattice", "motion", "walk"}
"""The kernel modules only the PUMA560's planners call."""

ARM_COLD = """
import json
from repro.cli.warmup import ready_kernels
from repro.runs.kernel_cache import dispatchers

ready_kernels(arm=True)
misses = {n: sum(d.stats.cache_misses.values()) for n, d in dispatchers().items()}
print(json.dumps({n: m for n, m in misses.items() if m}))
"""
"""A command's readying of the arm kernels; print which kernels missed numba's cache."""


@pytest.mark.slow
def test_on_a_cold_cache_an_arm_command_compiles_the_arm_kernels_alone_and_says_so(tmp_path):
    """About 40 s on two cores: the arm kernels compile (the chain's, and the field's,
    geometry's and jump's kernels the arm planners share with the PUMA560's), none of the
    PUMA560's own (its checker's, A*'s, step's, lattice's, motion's, walk's), with
    :data:`ARM_NOTICE` said once; the next arm command loads them and says nothing."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    runs = [
        subprocess.run(
            [sys.executable, "-c", ARM_COLD],
            capture_output=True, text=True, timeout=600, env=env,
        )
        for _ in range(2)
    ]
    for out in runs:
        assert out.returncode == 0, out.stderr
    cold, again = (json.loads(out.stdout.splitlines()[-1]) for out in runs)
    modules = {name.rsplit(".", 1)[0].rsplit(".", 1)[1] for name in cold}
    assert "chain" in modules and not modules & PUMA_OWN, cold
    assert runs[0].stderr.count(ARM_NOTICE) == 1 and NOTICE not in runs[0].stderr
    assert again == {} and "compiling" not in runs[1].stderr
