"""``make bench`` (``python -m repro.studies.timing``): how long the hot paths take.
Measures and prints; asserts nothing.

* one step of the improved planner's compiled walk, per step over ten ``paper-5.1`` plans,
  beside the 27-candidate step kernel alone; and one step through the neighbour search
  (Sec. 4.3 steps 4-7: kinematics, limits, collision, forces, ranking, motion check of the
  chosen one), median over the configurations of the ``paper-5.1`` path, on each backend
  (:mod:`repro.studies.step_timing`);
* the median wall-clock time of whole plans for both paper scenarios, both planners and
  both backends;
* the cost of one single-configuration check through the checker each planner builds
  (they share one :class:`~repro.planners.motion.Checker`, so these must agree within
  noise);
* RRT-Connect against its floor, measured in the same run on 40 generated scenarios: the
  median OMPL solve time of ``repro plan --planner rrtconnect`` (exact motion validation)
  over that of a bare OMPL RRT-Connect with the same scalar state checker, OMPL's own
  discrete motion validator at lambda / 10 and the same closed-form goal states;
* how soon three commands answer with the kernels compiled on disk, each the wall time
  of a fresh process beside its goal (:mod:`repro.studies.latency`);
* where an improved plan spends its time, part by part
  (:func:`repro.studies.breakdown.plan_breakdown`), and where a ``paper-5.1`` plan does by
  cProfile (cumulative).

The kernels are compiled (:func:`repro.runs.warm.warm`) before anything is timed.  With
``--out PAGE`` (``make bench``: ``docs/speed.md``) the tables, headed by the machine (CPU
model, cores) and the date, also replace the block between :data:`PAGE_BEGIN` and
:data:`PAGE_END` of that Markdown page, written atomically; the rest of the page is left as
it is (a page without the block gets one at its end).  The cProfile listing is printed only.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import os
import platform
import pstats
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ..atomic import write_text_atomic
from ..machine import cpu_model
from ..planners.extras import ompl_installed
from ..planners.improved.invisible import invisible_obstacle
from ..planners.lattice_walk import setup
from ..planners.motion import Checker
from ..planners.ompl import OMPL_PLANNERS, goal_states, joint_space, state
from ..planners.params import PlannerParams
from ..planners.registry import PLANNERS
from ..robot.ik import goal_configurations
from ..robot.model import PUMA560
from ..runs.execute import execute, run_plan
from ..runs.store import ResultLines
from ..runs.warm import COMPILE_SECONDS, warm
from ..scenarios.load import load_scenario
from ..world import open_world
from .benchmark import OPTIMUM, suite_tasks
from .breakdown import plan_breakdown
from .latency import RUNS, latencies
from .latency import TABLE_HEAD as LATENCY_HEAD
from .speed_targets import (
    TABLE_HEAD,
    VAMP_MEDIAN_US,
    floor_scenarios,
    mbm_rrtconnect,
    reference_step,
    targets,
)
from .step_timing import search_step, walk_step

CHECKED = tuple(name for name in PLANNERS if name != OPTIMUM)
"""The planners that ask a :class:`Checker` per configuration; ``lattice-astar`` runs the
same Table 2 test inside its compiled search (its counts still reach the result)."""


def planner_checker(name: str, world, scenario) -> Checker:
    """The checker planner ``name`` builds on ``world``: the neighbour search's for the
    lattice planners (:func:`repro.planners.lattice_walk.setup`), a fresh one for OMPL's (as
    :func:`repro.planners.ompl.plan_ompl` does)."""
    if PLANNERS[name].extra == "ompl":
        return Checker(world)
    p = scenario.params()
    return setup(world, scenario.problem, p, 0, PUMA560, invisible_obstacle(p)).search.checker


def check_costs(backend: str, n: int = 4000) -> dict[str, float]:
    """Median seconds of one single-configuration check through each planner's checker on
    the paper-5.2 world, over ``n`` random configurations timed in blocks of 100, the
    planners interleaved block by block so that drifts of the machine hit all alike."""
    s = load_scenario("paper-5.2")
    rng = np.random.default_rng(5)
    qs = rng.uniform(PUMA560.lower[:3], PUMA560.upper[:3], (n, 3))
    times: dict[str, list[float]] = {name: [] for name in CHECKED}
    with open_world(backend, s.balls, s.params().link_radius) as world:
        checkers = {name: planner_checker(name, world, s) for name in CHECKED}
        for block in qs.reshape(-1, 100, 3):
            for name, checker in checkers.items():
                t = time.perf_counter()
                for q in block:
                    checker.colliding(q)
                times[name].append((time.perf_counter() - t) / len(block))
    return {name: statistics.median(v) for name, v in times.items()}


def bare_rrtconnect_solve(world, q0, goals, params: PlannerParams) -> tuple[float, bool]:
    """Seconds of one bare OMPL RRT-Connect solve (the floor): the world's scalar state
    checker, OMPL's discrete motion validator at lambda / 10, the given goal states."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(1)
    space = joint_space(ob)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda st: not world.colliding((st[0], st[1], st[2])))
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution((params.step / 10) / space.getMaximumExtent())
    ss.setStartState(state(space, q0))
    ss.setGoal(goal_states(ob, si, space, goals))
    ss.setPlanner(og.RRTConnect(si))
    t = time.perf_counter()
    ss.solve(params.ompl_time_guard)
    return time.perf_counter() - t, bool(ss.haveExactSolutionPath())


def rrtconnect_against_floor() -> dict[str, float]:
    """On the :func:`floor_scenarios` (analytic world, seed 0): median OMPL solve seconds of
    our RRT-Connect (``ours``) and of the bare floor (``floor``), their successes, our
    median checks, and the median whole-plan seconds of RRT-Connect and of the improved
    planner (``rrt_plan``, ``improved_plan``)."""
    ours, floor, checks, rrt_plan, imp_plan = [], [], [], [], []
    ok_ours = ok_floor = 0
    for sc in floor_scenarios():
        p = sc.params()
        with open_world("analytic", sc.balls, p.link_radius) as world:
            r = OMPL_PLANNERS[0](world, sc.problem, p, 0)
            ours.append(r.timing["solve_s"])
            rrt_plan.append(r.timing["plan_s"])
            ok_ours += r.success
            checks.append(r.checks)
            goals = goal_configurations(np.asarray(sc.goal), world.colliding)
            if len(goals):
                t, ok = bare_rrtconnect_solve(world, np.zeros(3), goals, p)
                floor.append(t)
                ok_floor += ok
        imp_plan.append(run_plan(sc, "improved", 0, "analytic").timing["plan_s"])
    med = statistics.median
    return {
        "ours": med(ours),
        "floor": med(floor),
        "ok_ours": ok_ours,
        "ok_floor": ok_floor,
        "checks": med(checks),
        "rrt_plan": med(rrt_plan),
        "improved_plan": med(imp_plan),
    }


def profile_plan(top: int = 12) -> str:
    """cProfile of ten paper-5.1 improved plans on the analytic backend, by cumulative time."""
    s = load_scenario("paper-5.1")
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(10):
        run_plan(s, "improved", 0, "analytic")
    prof.disable()
    out = io.StringIO()
    pstats.Stats(prof, stream=out).sort_stats("cumulative").print_stats(r"repro", top)
    return out.getvalue()


THROUGHPUT_SCENARIOS = 240
"""Scenarios of the throughput measurement: enough that the workers' start-up (about 1 s
each, mostly loading the compiled kernels) does not dominate it."""


def sweep_throughput(workers: int, n: int = THROUGHPUT_SCENARIOS) -> tuple[float, int, float, int]:
    """Plans per minute of the improved planner on n generated 3-ball scenarios of each
    benchmark family (analytic backend) through the sweep machinery with ``workers``
    processes, start-up included; the successes; the ceiling: the plans per minute
    ``workers`` processes would make doing nothing but those plans (from the plans' own
    ``plan_s``); and the number of plans."""
    tasks = suite_tasks(n, seed=7, counts=(3,), planners=("improved",))
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        recs = execute(tasks, ResultLines(Path(tmp) / "s.jsonl"), workers=workers, progress=False)
        wall = time.perf_counter() - t
    ceiling = 60.0 * workers * len(recs) / sum(r.plan_s for r in recs)
    return 60.0 * len(tasks) / wall, sum(r.success for r in recs), ceiling, len(tasks)


PAGE_BEGIN = "<!-- bench:begin (written by make bench: python -m repro.studies.timing) -->"
"""Where the generated block of the speed page begins."""
PAGE_END = "<!-- bench:end -->"
"""Where it ends."""


class Output:
    """What ``make bench`` prints, line by line as it is measured, and the lines of it that
    go into the speed page (:attr:`page`)."""

    def __init__(self) -> None:
        self.page: list[str] = []

    def __call__(self, text: str, page: bool = True) -> None:
        print(text, flush=True)
        if page:
            self.page.append(text)


def machine() -> str:
    """The date, CPU model, cores (and how many this process may use), Python, numpy and
    the load average when the measurement starts: what every number of the page depends on."""
    cores = os.cpu_count() or 0
    usable = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else cores
    load = ""
    if hasattr(os, "getloadavg"):
        load = f", load average {os.getloadavg()[0]:.2f} at the start"
    return (
        f"{time.strftime('%Y-%m-%d')}, {cpu_model()} ({platform.machine()}), {cores} cores "
        f"({usable} usable), Python {platform.python_version()}, numpy {np.__version__}{load}"
    )


def speed_page(old: str | None, block: str) -> str:
    """The speed page ``old`` (None: there is none yet) with ``block`` between
    :data:`PAGE_BEGIN` and :data:`PAGE_END`: the old block replaced, the rest kept; a page
    without the markers gets the block at its end."""
    generated = f"{PAGE_BEGIN}\n{block.strip()}\n\n{PAGE_END}"
    if old is None:
        return f"# Speed\n\n{generated}\n"
    if PAGE_BEGIN in old and PAGE_END in old.split(PAGE_BEGIN, 1)[1]:
        head, rest = old.split(PAGE_BEGIN, 1)
        return head + generated + rest.split(PAGE_END, 1)[1]
    return old.rstrip("\n") + f"\n\n{generated}\n"


def write_speed_page(path: Path, block: str) -> None:
    """Put ``block`` into the speed page at ``path`` (:func:`speed_page`), atomically."""
    old = path.read_text(encoding="utf-8") if path.is_file() else None
    write_text_atomic(path, speed_page(old, block))


def print_plans(repeat: int, measured: dict[str, float], say: Output) -> None:
    """Median whole-plan times of both paper scenarios, both planners, both backends."""
    for name in ("paper-5.1", "paper-5.2"):
        s = load_scenario(name)
        for planner in ("improved", "baseline"):
            for backend in ("analytic", "bullet"):
                run_plan(s, planner, 0, backend)  # warm-up
                times, steps = [], 0
                for _ in range(repeat):
                    r = run_plan(s, planner, 0, backend)
                    times.append(r.timing["plan_s"])
                    steps = r.s_sum
                med = statistics.median(times)
                if name == "paper-5.1" and planner == "improved":
                    measured[f"plan51_{backend}"] = med
                say(f"| {name} {planner} plan, {steps} steps | {backend} | {med * 1e3:.2f} ms |")


def print_checks(say: Output) -> None:
    """One single-configuration check through each planner's checker, on each backend: a
    line per checker printed, their range on the page."""
    for backend, n in (("analytic", 4000), ("bullet", 600)):
        costs = check_costs(backend, n)
        for name, t in costs.items():
            what = f"one single-configuration check, {name}'s checker"
            say(f"| {what} | {backend} | {t * 1e6:.2f} µs |", page=False)
        lo, hi = min(costs.values()) * 1e6, max(costs.values()) * 1e6
        what = f"one single-configuration check, any of the {len(costs)} planners' checkers"
        say.page.append(f"| {what} | {backend} | {lo:.2f}–{hi:.2f} µs |")


def print_rrtconnect(measured: dict[str, float], say: Output) -> None:
    """RRT-Connect beside its bare-OMPL floor; the improved planner's time over
    RRT-Connect's goes into ``measured``."""
    try:
        m = rrtconnect_against_floor()
    except ImportError:
        say("| RRT-Connect against its floor | analytic | needs the [ompl] extra |")
        return
    measured["improved_plan_gen"] = m["improved_plan"]
    measured["rrtconnect_plan_gen"] = m["rrt_plan"]
    say(
        f"| RRT-Connect solve, 40 generated scenarios ({m['ok_ours']} solved, median "
        f"{m['checks']:.0f} checks) | analytic | {m['ours'] * 1e3:.2f} ms |\n"
        f"| bare OMPL RRT-Connect floor, same scenarios ({m['ok_floor']} solved) | analytic | "
        f"{m['floor'] * 1e3:.2f} ms |\n"
        f"| ratio RRT-Connect / floor | analytic | {m['ours'] / m['floor']:.2f} |\n"
        f"| RRT-Connect whole plan, same scenarios (median) | analytic | "
        f"{m['rrt_plan'] * 1e3:.2f} ms |\n"
        f"| improved whole plan, same scenarios (median) | analytic | "
        f"{m['improved_plan'] * 1e3:.2f} ms |"
    )


def print_mbm(measured: dict[str, float], say: Output) -> None:
    """RRT-Connect on MotionBenchMaker's UR5 and Panda problems (:func:`~.speed_targets.
    mbm_rrtconnect`): its median CPU time a plan, simplified and not, beside its floor."""
    if not ompl_installed():
        say("| MotionBenchMaker RRT-Connect | exact | needs the [ompl] extra |")
        return
    for robot in VAMP_MEDIAN_US:
        m = mbm_rrtconnect(robot)
        measured[f"mbm_{robot}"], measured[f"mbm_{robot}_floor"] = m["plan"], m["floor"]
        what = (
            f"MotionBenchMaker {robot} RRT-Connect, {m['problems']} problems "
            f"({m['solved']} solved)"
        )
        say(
            f"| {what}: median plan, CPU | exact | {m['plan'] * 1e3:.2f} ms |\n"
            f"| the same with its simplification | exact | {m['simplified'] * 1e3:.2f} ms |\n"
            f"| its checks at the compiled batch rate (the floor) | exact | "
            f"{m['floor'] * 1e3:.3f} ms |"
        )


def _say_compiling() -> None:
    print(
        f"repro bench: compiling the planning kernels first, about {COMPILE_SECONDS} s",
        file=sys.stderr,
        flush=True,
    )


def measure(repeat: int, breakdown: bool, say: Output) -> None:
    """Every measurement, as Markdown tables through ``say``."""
    say("| what | backend | median |\n|---|---|---|")
    measured: dict[str, float] = {}
    walk, floor = walk_step()
    measured["walk_step"], measured["step_kernel"] = walk, floor
    for what, t in (
        ("one step of the compiled walk (10 paper-5.1 plans)", walk),
        ("the 27-candidate step kernel alone, compiled loop", floor),
    ):
        say(f"| {what} | analytic | {t * 1e6:.1f} µs |")
    for backend, reps in (("analytic", 20), ("bullet", 3)):
        t, k = search_step(backend, reps)
        measured[f"step_{backend}"] = t
        what = "one step through NeighbourSearch.best (paper-5.1 path)"
        say(f"| {what} | {backend} | {t * 1e6:.1f} µs |")
        if k:
            what = "its compiled step kernel, called from Python"
            say(f"| {what} | {backend} | {k * 1e6:.1f} µs |")
    ref = reference_step()
    say(f"| the numpy reference step (the tests' reference) | analytic | {ref * 1e6:.1f} µs |")
    print_plans(repeat, measured, say)
    print_checks(say)
    print_rrtconnect(measured, say)
    print_mbm(measured, say)
    for workers in (1, 2):
        rate, ok, ceiling, plans = sweep_throughput(workers)
        measured[f"plans_per_min_{workers}"] = rate
        measured[f"plans_per_min_{workers}_ceiling"] = ceiling
        say(
            f"| sweep throughput, improved, {plans} three-ball plans ({ok} solved), "
            f"{workers} worker{'s' if workers > 1 else ''} | analytic | {rate:.0f} plans/min |"
        )
    say("\n### Targets\n\n" + TABLE_HEAD)
    for target in targets(measured):
        say(target.row())
    say(
        "\n### How soon a command answers (the kernels compiled in numba's cache)\n\n"
        "Each the wall time of a fresh process, start-up included, its bytecode cached, "
        f"the median of {RUNS} runs after one more, the plan's in turn with the floor's "
        "(`repro/studies/latency.py`).\n\n" + LATENCY_HEAD
    )
    for latency in latencies():
        say(latency.row())
    if breakdown:
        say("\n### Where an improved plan spends its time (analytic; `plan_breakdown()`)\n")
        say(plan_breakdown().table())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m repro.studies.timing",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--repeat", type=int, default=15, help="runs per plan measurement")
    ap.add_argument(
        "--no-profile", action="store_true", help="skip the part breakdown and the cProfile"
    )
    ap.add_argument(
        "--out",
        type=Path,
        metavar="PAGE.md",
        help="also write the tables, with the machine and the date, into this Markdown page "
        "(between its bench markers; make bench: docs/speed.md)",
    )
    args = ap.parse_args(argv)
    if args.out is not None and args.out.is_dir():
        ap.error(f"--out {args.out}: is a folder; give a Markdown file")
    warm(notify=_say_compiling, plans=True)  # no measurement below times a compile or a first call
    say = Output()
    say(
        f"Measured by `make bench` (`python -m repro.studies.timing`) on {machine()}. "
        "Medians; nothing is asserted.\n"
    )
    measure(args.repeat, not args.no_profile, say)
    if args.out is not None:
        write_speed_page(args.out, "\n".join(say.page))
        print(f"\nrepro bench: wrote {args.out}", file=sys.stderr)
    if not args.no_profile:
        print("\n## Where a paper-5.1 plan spends its time (10 plans, analytic)\n")
        print("```\n" + profile_plan().strip() + "\n```")
    return 0


if __name__ == "__main__":
    sys.exit(main())
