"""A command with its kernels compiled on disk answers without the warm-up's plans: the
warm-up loads the argument types its record lists, a single plan loads only the kernels it
calls and is planned again when it loaded any, and no kept time holds a load or a compile."""

import itertools
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import repro.cli.warmup as warmup
import repro.runs.kernel_cache as kernel_cache
import repro.runs.warm as warm_module
from repro.planners.catalogue import PAPER_PLANNERS as PAPER
from repro.planners.problem import ArmSettings
from repro.planners.registry import plan_arm
from repro.runs.kernel_cache import compiled_on_disk, record_path, recorded
from repro.runs.warm import arm_problems, plan_warm


def run(code: str, *args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    out = subprocess.run(
        [sys.executable, "-c", code, *args],
        capture_output=True,
        text=True,
        timeout=600,
        env={**os.environ, **(env or {})},
    )
    assert out.returncode == 0, out.stderr
    return out


@pytest.fixture(scope="module")
def on_disk() -> None:
    """numba's cache holds the kernels of this code and a warm-up's record that no compile
    made (a warm-up that compiled is followed by one that only loads)."""
    for _ in range(2):
        record = recorded()
        if record is not None and not record[1]:
            return
        run("from repro.runs.warm import warm; warm()")
    pytest.fail("no warm-up left a record of the kernels it loads")


NO_PLANS = """
import repro.runs.warm as w
def refuse():
    raise AssertionError("the warm-up planned")
w._plan_all = w._plan_arms = refuse
"""
"""Make this process's warm-up fail if it plans."""

HELD = """
import json
from repro.runs.kernel_cache import dispatchers
print(json.dumps(sorted(f"{n} {s}" for n, d in dispatchers().items() for s in d.signatures)))
"""


@pytest.mark.slow
def test_the_warm_up_loads_its_record_and_holds_what_its_plans_would(on_disk):
    loads = run(NO_PLANS + "w.warm()\n" + HELD)
    plans = run(
        "import repro.runs.warm as w\n"
        "w.recorded = lambda: None\nw.write_record = lambda compiled: None\nw.warm()\n" + HELD
    )
    assert set(json.loads(plans.stdout)) <= set(json.loads(loads.stdout))


FIRST_PLAN = """
import json
from repro.runs import execute, kernel_cache
from repro.scenarios.load import load_scenario

s = load_scenario("paper-5.1")
attempts = []
opened = execute.open_world
def counting(*args, **kwargs):
    attempts.append(kernel_cache.loaded())
    return opened(*args, **kwargs)
execute.open_world = counting
r = execute.run_plan(s, "improved", 0, "analytic")
after = kernel_cache.loaded()
execute.run_plan(s, "improved", 0, "analytic")
print(json.dumps({"attempts": attempts, "after": after,
                  "misses": kernel_cache.cache_misses(),
                  "recorded": sum(map(len, kernel_cache.recorded()[0].values()))}))
"""


@pytest.mark.slow
def test_a_first_plan_loads_only_its_kernels_and_keeps_the_time_of_a_warm_one(on_disk):
    """Its first attempt loads (from the cache, compiling nothing), the attempt kept
    loaded nothing, the process holds fewer argument types than the warm-up's record, and
    a second plan of that planner is planned once."""
    report = json.loads(run(NO_PLANS + FIRST_PLAN).stdout.splitlines()[-1])
    first, kept, again = report["attempts"]
    assert first < kept == again == report["after"] < report["recorded"]
    assert report["misses"] == 0


@pytest.mark.slow
def test_repro_plan_with_the_kernels_on_disk_plans_no_warm_up(on_disk):
    out = run(
        NO_PLANS + "import sys\nfrom repro.cli import main\nsys.exit(main(sys.argv[1:]))",
        "plan",
        "paper-5.1",
        "--backend",
        "analytic",
    )
    assert "reached the goal" in out.stderr and "compiling" not in out.stderr


@pytest.mark.slow
def test_no_record_without_numba_cache_folder_of_this_code(tmp_path):
    out = run(
        "from repro.runs.kernel_cache import compiled_on_disk; print(compiled_on_disk())",
        env={"NUMBA_CACHE_DIR": str(tmp_path / "empty")},
    )
    assert out.stdout.split() == ["False"]


def test_a_plan_is_planned_again_while_it_is_a_first_or_loads_a_kernel(monkeypatch):
    monkeypatch.setattr(warm_module, "_planned", set())
    counts = itertools.chain([0, 2], itertools.repeat(3))  # loaded() as the attempts ask
    monkeypatch.setattr(warm_module, "loaded", lambda: next(counts))
    answers = iter("abcd")
    assert plan_warm(lambda: next(answers), "improved", "analytic") == "c"  # new, then loaded
    assert plan_warm(lambda: next(answers), "improved", "analytic") == "d"  # no longer new
    first = iter("xy")
    assert plan_warm(lambda: next(first), "baseline", "analytic") == "y"  # a first plan


def test_a_damaged_or_foreign_record_is_no_record(monkeypatch, tmp_path):
    path = tmp_path / "record.pickle"
    monkeypatch.setattr(kernel_cache, "record_path", lambda: path)
    assert recorded() is None and not compiled_on_disk()
    for damaged in (b"", b"\x80\x05junk", b"\x80\x04K\x01."):  # empty, truncated, an int
        path.write_bytes(damaged)
        assert recorded() is None


def test_a_record_made_by_a_compile_is_planned_again(monkeypatch):
    planned, written = [], []
    monkeypatch.setattr(warm_module, "_warm", False)
    monkeypatch.setattr(warm_module, "recorded", lambda: ({}, True))
    monkeypatch.setattr(warm_module, "_plan_all", lambda: planned.append("puma560"))
    monkeypatch.setattr(warm_module, "_plan_arms", lambda: planned.append("arms"))
    monkeypatch.setattr(warm_module, "write_record", lambda compiled: written.append(compiled))
    warm_module.warm()
    assert planned == ["puma560", "arms"] and written == [False]


def test_the_record_lives_in_numbas_cache_folder(on_disk):
    path = record_path()
    assert path is not None and path.is_file()
    (kernel, *_) = kernel_cache.dispatchers().values()
    assert path.parent == Path(kernel.stats.cache_path)


LOADED_THEN_PLANNED = (
    NO_PLANS.replace("w._plan_all = w._plan_arms = refuse", "")
    + """
import json
from repro.runs import execute
from repro.scenarios.load import load_scenario

s = load_scenario("paper-5.1")
w.warm()
attempts = []
opened = execute.open_world
def counting(*args, **kwargs):
    attempts.append(1)
    return opened(*args, **kwargs)
execute.open_world = counting
for planner in ("improved", "improved", "baseline"):
    execute.run_plan(s, planner, 0, "analytic")
limited = execute.run_plan(s, "improved", 0, "analytic", time_limit=30)
print(json.dumps([len(attempts), sorted(w._planned) == sorted(w._warm_up_pairs())]))
"""
)


@pytest.mark.slow
def test_after_a_warm_up_that_loaded_a_first_plan_of_each_planner_is_planned_twice(on_disk):
    """A warm-up that loaded its record ran no plan: each planner's first plan is its own
    warm-up; a plan in a child process, against its limit, has the warm-up's plans made
    first."""
    attempts, planned = json.loads(run(LOADED_THEN_PLANNED).stdout.splitlines()[-1])
    assert attempts == 2 + 1 + 2  # the child's plan opens its world in the child
    assert planned


ARM_SIGNATURES = """
import json
from repro.planners.problem import ArmSettings
from repro.planners.registry import plan_arm
from repro.runs import kernel_cache
from repro.runs.warm import arm_problems

world, params, problems = arm_problems()
for problem in problems:
    plan_arm("improved", world, problem, params, ArmSettings(), 0)
print(json.dumps({
    name: sorted(map(str, d.signatures))
    for name, d in kernel_cache.dispatchers().items()
    if name.startswith("repro.kernels.chain.") and d.signatures
}))
"""
"""The chain kernels' argument types after the arm plans of the warm-up, in a fresh
process (another test of this process may have given them others)."""


@pytest.mark.slow
def test_the_record_holds_every_arm_kernel_an_arm_plan_loads(on_disk):
    """The warm-up's record lists the arm kernels (:mod:`repro.kernels.chain`) with every
    argument type an arm plan gives them, so a warm-up that loads its record holds them."""
    held = json.loads(run(ARM_SIGNATURES).stdout.splitlines()[-1])
    record = recorded()[0]
    assert held
    for name, signatures in held.items():
        assert set(signatures) <= set(map(str, record.get(name, []))), name


def test_the_arm_warm_up_plans_jump_outs_traps_and_the_wrists_moves():
    """Its goal point traps both walks (the improved one jumps out, the baseline grows its
    RRT); both reach its goal configuration, the wrist's joints moved first and the last
    move made to it."""
    world, params, (to_point, to_goal) = arm_problems()
    for name in PAPER:
        trapped = plan_arm(name, world, to_point, params, ArmSettings(), 0)
        assert trapped.extreme, name
        reached = plan_arm(name, world, to_goal, params, ArmSettings(), 0)
        k = reached.details.moved_joints
        assert reached.success, (name, reached.reason)
        assert np.array_equal(reached.path[1][k:], np.asarray(to_goal.goal)[k:])
        assert np.array_equal(reached.path[-1], np.asarray(to_goal.goal))


def test_the_arm_warm_up_runs_once_per_process(monkeypatch):
    planned = []
    monkeypatch.setattr(warm_module, "_warm", False)
    monkeypatch.setattr(warm_module, "_arms_warm", False)
    monkeypatch.setattr(warm_module, "_plan_arms", lambda: planned.append(1))
    warm_module.warm_arms()
    assert warm_module.warm_arms() == 0.0 and planned == [1]
    monkeypatch.setattr(warm_module, "_arms_warm", False)
    monkeypatch.setattr(warm_module, "_warm", True)  # warm() warms the arm kernels too
    assert warm_module.warm_arms() == 0.0 and planned == [1]


def test_a_command_readies_the_arm_kernels_alone_unless_they_are_on_disk(monkeypatch):
    calls = []
    monkeypatch.setattr(warmup, "warm_arms", lambda notify: calls.append(("arms", notify)))
    monkeypatch.setattr(warmup, "warm", lambda notify: calls.append(("all", notify)))
    monkeypatch.setattr(warmup, "compiled_on_disk", lambda: True)
    warmup.ready_kernels(arm=True)
    warmup.ready_kernels()
    assert calls == []
    monkeypatch.setattr(warmup, "compiled_on_disk", lambda: False)
    warmup.ready_kernels(arm=True)
    warmup.ready_kernels()
    assert calls == [("arms", warmup.say_compiling_arm), ("all", warmup.say_compiling)]
