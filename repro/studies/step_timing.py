"""``make bench``'s steps: what one step of Sec. 4.3 (3)-(9) costs, and its floor.

* :func:`walk_step` times the improved planner's own step: the compiled walk
  (:func:`repro.kernels.walk.walk_steps`, called from Python once per stretch between
  events) over ten ``paper-5.1`` plans, per step made; its floor is the 27-candidate step
  kernel alone (:func:`repro.kernels.step.compiled_step`), called from a compiled loop over
  the same configurations, so with no Python around it.
* :func:`search_step` times one step through :meth:`NeighbourSearch.best
  <repro.planners.neighbours.NeighbourSearch.best>` (the baseline's and the fallback's
  path, and the only one on PyBullet) over the configurations of the ``paper-5.1`` path,
  with the compiled step kernel's own share of the same calls.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from ..kernels.jit import kernel
from ..kernels.step import compiled_step
from ..planners import improved, neighbours
from ..planners.field import Field
from ..planners.improved.invisible import invisible_obstacle
from ..planners.neighbours import NeighbourSearch
from ..runs.execute import run_plan
from ..scenarios.load import load_scenario
from ..world import open_world

PLANS = 10
"""The seeds (0 to PLANS - 1) of the ``paper-5.1`` plans :func:`walk_step` times."""


@kernel
def _step_loop(Q, X, goal, lattice, pts, counts, repeat):
    """The step kernel ``repeat`` times over configurations Q (n, 3) at end points X (n, 3)
    towards ``goal``, from compiled code."""
    lat = lattice
    for _ in range(repeat):
        for k in range(Q.shape[0]):
            compiled_step(
                Q[k], lat.nb, lat.arm, lat.balls, lat.field, goal, X[k], lat.rule, pts, counts
            )


def walk_step(repeat: int = 20) -> tuple[float, float]:
    """Seconds per step of the compiled walk, the median over three runs of each of
    :data:`PLANS` ``paper-5.1`` plans of the time in the walk's calls (target, step, motion
    certificate and repeat test, the calls' hand-off included) over the steps they made;
    and the floor: seconds per call of the step kernel alone in a compiled loop over the
    configurations of those plans (the median of ``repeat`` passes)."""
    s = load_scenario("paper-5.1")
    spent, steps = 0.0, 0
    walk = improved.walk_steps

    def timed(T, first, pending, goal, joints, points, n, *rest):
        nonlocal spent, steps
        t = time.perf_counter()
        out = walk(T, first, pending, goal, joints, points, n, *rest)
        spent += time.perf_counter() - t
        steps += out[1] - n
        return out

    per_step, plans = [], []
    improved.walk_steps = timed
    try:
        for seed in range(PLANS):
            for _ in range(3):
                spent, steps = 0.0, 0
                r = run_plan(s, "improved", seed, "analytic")
                per_step.append(spent / max(steps, 1))
            plans.append(r)
    finally:
        improved.walk_steps = walk
    Q = np.ascontiguousarray(np.concatenate([r.joints[:-1, :3] for r in plans]))
    X = np.ascontiguousarray(np.concatenate([r.end_points[:-1] for r in plans]))
    p = s.params()
    goal = np.asarray(s.goal, dtype=float)
    with open_world("analytic", s.balls, p.link_radius) as world:
        inv = invisible_obstacle(p, start=s.problem.start)
        search = NeighbourSearch(world, Field(s.balls, p, inv), p)
        lattice = search.lattice()
        pts, counts = np.empty((27, 4, 3)), search.checker.counts
        _step_loop(Q[:1], X[:1], goal, lattice, pts, counts, 1)
        floor = []
        for _ in range(repeat):
            t = time.perf_counter()
            _step_loop(Q, X, goal, lattice, pts, counts, 1)
            floor.append((time.perf_counter() - t) / len(Q))
    return statistics.median(per_step), statistics.median(floor)


def search_step(backend: str, repeat: int) -> tuple[float, float]:
    """Median seconds of one :meth:`NeighbourSearch.best` over the configurations of a 5.1
    path, and of the compiled step kernel alone in the same calls (0 on PyBullet, whose
    verdicts are its own)."""
    s = load_scenario("paper-5.1")
    p = s.params()
    path = run_plan(s, "improved", 0, "analytic")
    goal = np.asarray(s.goal)
    times, kernel_times = [], []
    step_kernel = neighbours.compiled_step

    def timed_kernel(*args):
        t = time.perf_counter()
        out = step_kernel(*args)
        kernel_times.append(time.perf_counter() - t)
        return out

    inv = invisible_obstacle(p, start=s.problem.start)
    with open_world(backend, s.balls, p.link_radius) as world:
        search = NeighbourSearch(world, Field(s.balls, p, inv), p)
        for q, x in zip(path.joints[:-1, :3], path.end_points[:-1], strict=True):
            for _ in range(repeat):
                search.checker.forget()  # as at a fresh step: nothing remembered
                t = time.perf_counter()
                search.best(q, x, goal)
                times.append(time.perf_counter() - t)
        neighbours.compiled_step = timed_kernel
        try:
            for q, x in zip(path.joints[:-1, :3], path.end_points[:-1], strict=True):
                for _ in range(repeat):
                    search.best(q, x, goal)
        finally:
            neighbours.compiled_step = step_kernel
    return statistics.median(times), statistics.median(kernel_times) if kernel_times else 0.0
