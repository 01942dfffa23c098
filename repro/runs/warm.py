"""Compile the planning kernels before any clock starts.

The kernels of :mod:`repro.kernels` are numba ``njit(cache=True)`` functions, compiled for
each new argument type at their first call, or loaded from numba's on-disk cache when an
earlier process compiled them.  Either happens once per process; the compile (about a
minute on two cores with an empty cache) would otherwise land in the ``plan_s`` of
whichever plan came first.  :func:`warm` makes those first calls up front, through the
planners' own code on small problems, so the kernels see the argument types production
passes them:

* every planner of the registry that needs no optional extra plans the built-in
  ``paper-5.1`` on each backend (the analytic world's fused step and the PyBullet world's
  split one are two paths through the neighbour search), the lattice A* on a coarse
  lattice (``step`` 0.3 rad, a box of 4,864 nodes) under each of its costs;
* the jump-out of Sec. 4.2.4 (BQGA, continuous and on a quantum, then the workspace RRT the
  baseline also grows) from the start, and the single-configuration check OMPL's planners
  ask the checker for (OMPL itself is not run: it calls the same checker kernels);
* on the analytic world, the calls ``repro identify`` makes from a known state of Table 4
  (:mod:`repro.paper.identify.scoring`): one step, one step towards several targets, the
  virtual target and the RRT's tree, each from a read-only wrist centre, as that module's
  cached positions are (numba compiles a read-only array as a type of its own).

Once per process (a later call returns at once); a process forked from a warmed one
inherits the compiled code.  ``python -m repro.runs.warm`` (run by ``make install``) warms
the on-disk cache.
"""

from __future__ import annotations

import importlib
import pkgutil
import sys
import threading
import time
from collections.abc import Callable, Iterable

import numpy as np

from .. import kernels
from ..planners.improved.invisible import invisible_obstacle
from ..planners.improved.jump_out import jump_out
from ..planners.improved.virtual_target import virtual_target
from ..planners.lattice_astar import COSTS
from ..planners.lattice_astar import NAME as LATTICE_ASTAR
from ..planners.lattice_walk import Setup, setup
from ..planners.registry import PLANNERS
from ..planners.rrt import grow_tree, workspace_tree
from ..robot.kinematics import wrist_centre
from ..robot.model import PUMA560
from ..scenarios.load import load_scenario
from ..world import BACKENDS, open_world
from .task import resolve_params

SCENARIO = "paper-5.1"
"""The built-in scenario every warm-up plan runs on."""
COARSE_LATTICE = {"step": 0.3, "goal_tolerance": 0.25}
"""The lattice A*'s warm-up lattice: 0.3 rad between nodes (4,864 within the limits),
and a goal tolerance wide enough that some of them are goals, so the search runs."""
NOTIFY_AFTER = 0.5
"""A warm-up that compiles says so once it has run this long, s (a compile of one changed
kernel is not worth a word)."""
POLL = 0.1
"""How often the warm-up's watcher looks for a compile, s."""
COMPILE_SECONDS = 60
"""About how long the compile takes with an empty cache on two cores, s (measured: the
README gives the numbers)."""

_lock = threading.Lock()
_warm = False


def dispatchers() -> dict[str, object]:
    """Every compiled kernel of :mod:`repro.kernels` by ``module.name``: the objects with
    numba's ``signatures`` (one entry per argument types compiled or loaded so far)."""
    out = {}
    for info in pkgutil.iter_modules(kernels.__path__):
        module = importlib.import_module(f"{kernels.__name__}.{info.name}")
        for name, obj in vars(module).items():
            if hasattr(obj, "signatures") and getattr(obj, "__module__", "") == module.__name__:
                out[f"{module.__name__}.{name}"] = obj
    return out


def warm(notify: Callable[[], None] | None = None, after: float = NOTIFY_AFTER) -> float:
    """Compile, or load from the cache, every kernel the planners use, once per process.

    ``notify`` is called (from another thread, at most once) when the warm-up compiles: a
    kernel missed numba's cache and the warm-up has run for ``after`` seconds (loading
    from the cache takes about a second, most of it numba's own start-up, so a timer alone
    cannot tell).  Returns the seconds the warm-up took, 0.0 when this process (or the one
    it was forked from) was warm already."""
    global _warm
    with _lock:  # a Dask worker runs its tasks in threads
        if _warm:
            return 0.0
        done = threading.Event()
        if notify is not None:
            compiled = list(dispatchers().values())
            watch = (done, notify, after, compiled, cache_misses(compiled))
            threading.Thread(target=_watch, args=watch, name="warm-watch", daemon=True).start()
        t0 = time.perf_counter()
        try:
            _plan_all()
        finally:
            done.set()
        _warm = True
        return time.perf_counter() - t0


def cache_misses(compiled: Iterable | None = None) -> int:
    """How many compiles the kernels (default: :func:`dispatchers`) have started in this
    process: argument types that missed numba's on-disk cache."""
    compiled = dispatchers().values() if compiled is None else compiled
    return sum(sum(d.stats.cache_misses.values()) for d in compiled)


def _watch(
    done: threading.Event, notify: Callable[[], None], after: float, compiled: list, misses: int
) -> None:
    """Call ``notify`` once the kernels ``compiled`` have missed the cache more than
    ``misses`` times and ``after`` seconds have passed, unless the warm-up is ``done``
    first."""
    if done.wait(after):
        return
    while cache_misses(compiled) == misses:
        if done.wait(POLL):
            return
    notify()


def _plan_all() -> None:
    """The warm-up's plans, jump-out and checks on :data:`SCENARIO`, on every backend."""
    scenario = load_scenario(SCENARIO)
    plain = [name for name, spec in PLANNERS.items() if spec.extra is None]
    for backend in BACKENDS:
        for name in plain:
            for overrides in _settings(name):
                params = resolve_params(scenario, overrides)
                with open_world(backend, scenario.balls, params.link_radius) as world:
                    PLANNERS[name].solve(world, scenario.problem, params, 0)
        for overrides in ({}, {"bqga_quantum": 0.01}):  # BQGA's continuous and lattice moves
            params = resolve_params(scenario, overrides)
            with open_world(backend, scenario.balls, params.link_radius) as world:
                st = setup(world, scenario.problem, params, 0, PUMA560, invisible_obstacle(params))
                T = np.asarray(scenario.problem.start, dtype=float)[:3].copy()
                x = wrist_centre(T)
                jump_out(st, T, st.goal, x)
                workspace_tree(st, x)
                st.search.checker.colliding(T)
                if backend == "analytic":  # repro identify's world
                    _identify_calls(st, T, x)


def _identify_calls(st: Setup, T: np.ndarray, x: np.ndarray) -> None:
    """What ``repro identify`` asks of a setup at a known state: its wrist centres are
    cached read-only, so the step, the step towards several targets, the virtual target
    and the RRT's tree each take a read-only ``x``."""
    fixed = x.copy()
    fixed.setflags(write=False)
    rng = np.random.default_rng(0)
    p = st.params
    st.search.best(T, fixed, st.goal)
    st.search.best_towards(T, fixed, [st.goal])
    virtual_target(fixed, st.goal, st.search.field, p, rng)
    grow = (st.centers, st.inflated, st.robot.reach, p.rrt_step, p.rrt_iterations, rng)
    grow_tree(fixed, st.goal, *grow)


def _settings(name: str) -> list[dict[str, object]]:
    """The parameter overrides planner ``name`` is warmed with: the lattice A*'s coarse
    lattice under every cost, nothing for the others."""
    if name == LATTICE_ASTAR:
        return [{**COARSE_LATTICE, "astar_cost": cost} for cost in COSTS]
    return [{}]


def main() -> int:
    """``python -m repro.runs.warm``: warm this installation's kernel cache, saying on
    stderr that it compiles (when it does) and how long it took."""
    t0 = time.perf_counter()
    misses = cache_misses()
    warm(notify=_say_compiling)
    how = "compiled" if cache_misses() > misses else "loaded from the cache"
    print(f"repro: planning kernels {how} in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


def _say_compiling() -> None:
    print(f"repro: compiling the planning kernels, about {COMPILE_SECONDS} s", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
