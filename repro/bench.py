"""``make bench``: how long the hot paths take.  Measures, asserts nothing.

* one 27-candidate evaluation (Sec. 4.3 steps 4-7: limits, collision, forces, ranking) on
  each backend, at the start of ``paper-5.2``;
* the median wall-clock time of whole plans for both paper scenarios, both planners and
  both backends.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sys
import time

import numpy as np

from .experiments import run_plan
from .planners.common import Field, NeighbourSearch
from .planners.improved import invisible_obstacle
from .scenario import load_scenario
from .world import open_world


def _median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def bench_step(backend: str, repeat: int) -> float:
    """Median seconds of one neighbour evaluation."""
    s = load_scenario("paper-5.2")
    p = s.params()
    with open_world(backend, s.balls, p.link_radius) as world:
        search = NeighbourSearch(world, Field(s.balls, p, invisible_obstacle(p)), p)
        T = np.zeros(3)
        x = (
            world.link_points(T)[3]
            if backend == "analytic"
            else np.array([0.45212, 0.14909, -0.43307])
        )
        goal = np.asarray(s.goal)
        search.best(T, x, goal)
        return _median_time(lambda: search.best(T, x, goal), repeat)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m repro.bench",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--repeat", type=int, default=15, help="runs per plan measurement")
    args = ap.parse_args(argv)
    print(
        f"# repro bench — {platform.processor() or platform.machine()}, "
        f"python {platform.python_version()}, numpy {np.__version__}"
    )
    print("\n| what | backend | median |\n|---|---|---|")
    for backend in ("analytic", "bullet"):
        t = bench_step(backend, 2000 if backend == "analytic" else 300)
        print(f"| one 27-candidate step | {backend} | {t * 1e6:.1f} µs |")
    for name in ("paper-5.1", "paper-5.2"):
        s = load_scenario(name)
        for planner in ("improved", "baseline"):
            for backend in ("analytic", "bullet"):
                times, steps = [], 0
                for _ in range(args.repeat):
                    r = run_plan(s, planner, 0, backend)
                    times.append(r.timing["plan_s"])
                    steps = r.s_sum
                med = statistics.median(times)
                print(f"| {name} {planner} plan ({steps} steps) | {backend} | {med * 1e3:.2f} ms |")
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
