"""``make bench`` (``python -m repro.studies.timing``): how long the hot paths take.
Measures and prints; asserts nothing.

* one 27-candidate evaluation (Sec. 4.3 steps 4-7: kinematics, limits, collision, forces,
  ranking, motion check of the chosen one), median over the configurations of the
  ``paper-5.1`` path, on each backend;
* the median wall-clock time of whole plans for both paper scenarios, both planners and
  both backends;
* where a ``paper-5.1`` plan spends its time (cProfile, cumulative).
"""

from __future__ import annotations

import argparse
import cProfile
import io
import platform
import pstats
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ..planners.field import Field
from ..planners.improved.invisible import invisible_obstacle
from ..planners.neighbours import NeighbourSearch
from ..runs.execute import execute, run_plan
from ..runs.store import ResultLines
from ..scenarios.load import load_scenario
from ..world import open_world
from .benchmark import suite_tasks


def bench_step(backend: str, repeat: int) -> float:
    """Median seconds of one neighbour evaluation over the configurations of a 5.1 path."""
    s = load_scenario("paper-5.1")
    p = s.params()
    path = run_plan(s, "improved", 0, "analytic")
    goal = np.asarray(s.goal)
    times = []
    with open_world(backend, s.balls, p.link_radius) as world:
        search = NeighbourSearch(world, Field(s.balls, p, invisible_obstacle(p)), p)
        for q, x in zip(path.joints[:-1, :3], path.end_points[:-1], strict=True):
            for _ in range(repeat):
                search.motion.forget()  # as at a fresh step: nothing remembered
                t = time.perf_counter()
                search.best(q, x, goal)
                times.append(time.perf_counter() - t)
    return statistics.median(times)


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


def sweep_throughput(workers: int, n: int = 60) -> tuple[float, int]:
    """Plans per minute of the improved planner on n generated 3-ball scenarios (analytic
    backend) through the sweep machinery with ``workers`` processes; and the successes."""
    tasks = suite_tasks(n, seed=7, counts=(3,), planners=("improved",))
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        recs = execute(tasks, ResultLines(Path(tmp) / "s.jsonl"), workers=workers, progress=False)
        wall = time.perf_counter() - t
    return 60.0 * len(tasks) / wall, sum(r.success for r in recs)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m repro.studies.timing",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--repeat", type=int, default=15, help="runs per plan measurement")
    ap.add_argument("--no-profile", action="store_true", help="skip the cProfile breakdown")
    args = ap.parse_args(argv)
    print(
        f"# repro bench: {platform.machine()}, {platform.python_version()}, "
        f"numpy {np.__version__}, {time.strftime('%Y-%m-%d')}"
    )
    print("\n| what | backend | median |\n|---|---|---|")
    for backend, reps in (("analytic", 20), ("bullet", 3)):
        t = bench_step(backend, reps)
        print(f"| one 27-candidate step (paper-5.1 path) | {backend} | {t * 1e6:.1f} µs |")
    for name in ("paper-5.1", "paper-5.2"):
        s = load_scenario(name)
        for planner in ("improved", "baseline"):
            for backend in ("analytic", "bullet"):
                run_plan(s, planner, 0, backend)  # warm-up
                times, steps = [], 0
                for _ in range(args.repeat):
                    r = run_plan(s, planner, 0, backend)
                    times.append(r.timing["plan_s"])
                    steps = r.s_sum
                med = statistics.median(times)
                print(f"| {name} {planner} plan, {steps} steps | {backend} | {med * 1e3:.2f} ms |")
    for workers in (1, 2):
        rate, ok = sweep_throughput(workers)
        print(
            f"| sweep throughput, improved, 60 three-ball scenarios ({ok} solved), "
            f"{workers} worker{'s' if workers > 1 else ''} | analytic | {rate:.0f} plans/min |"
        )
    if not args.no_profile:
        print("\n## Where a paper-5.1 plan spends its time (10 plans, analytic)\n")
        print("```\n" + profile_plan().strip() + "\n```")
    return 0


if __name__ == "__main__":
    sys.exit(main())
