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
  cached positions are (numba compiles a read-only array as a type of its own);
* the arm kernels of :mod:`repro.kernels.chain` (:func:`warm_arms`): the paper's two walks
  of :func:`repro.planners.lattice_walk.plan_on_chain`
  (:data:`~repro.planners.catalogue.PAPER_PLANNERS`) for
  the shipped :data:`ARM`, on :data:`SCENARIO` posed to it (a goal point: the improved
  walk jumps out, the baseline is trapped) and to a goal configuration (the wrist's first
  move and the last move), each re-checked as a result is
  (:func:`~repro.planners.result.measure`), and the checker's three questions that
  OMPL's planners ask.  Every arm passes these kernels the same types (float64 and int64
  arrays, C-contiguous and writable, whatever its joints: the checker and the lattice make
  them so), so one arm covers them all.

Once per process (a later call returns at once); a process forked from a warmed one
inherits the compiled code.  ``python -m repro.runs.warm`` (run by ``make install``) warms
the on-disk cache.

The warm-up leaves a record in numba's cache folder: every kernel's argument types it
held (:mod:`.kernel_cache`).  A later warm-up of the same code loads those, a few
milliseconds each, instead of planning; and a process that plans once need not warm up at
all: each kernel loads at its first call, and a plan that was the first of its planner and
backend in the process, or during which a kernel loaded, is planned again before its time
is kept (:func:`plan_warm`).  A plan in a child process, against a time limit, cannot be
its own warm-up: the warm-up's plans run first in the parent (``warm(plans=True)``).
"""

from __future__ import annotations

import contextlib
import sys
import threading
import time
from collections.abc import Callable, Iterator
from typing import TypeVar

import numpy as np

from ..planners.catalogue import PAPER_PLANNERS as PAPER
from ..planners.improved.invisible import invisible_obstacle
from ..planners.improved.jump_out import jump_out
from ..planners.improved.virtual_target import virtual_target
from ..planners.lattice_astar import COSTS
from ..planners.lattice_astar import NAME as LATTICE_ASTAR
from ..planners.lattice_walk import Setup, setup
from ..planners.motion import ArmChecker
from ..planners.params import PlannerParams
from ..planners.problem import ArmProblem, ArmSettings
from ..planners.registry import PLANNERS, plan_arm
from ..planners.result import measure
from ..planners.rrt import grow_tree, workspace_tree
from ..robot.arms import arm, arm_path
from ..robot.kinematics import wrist_centre
from ..robot.model import PUMA560
from ..scenarios.arm import paper_scene_for
from ..scenarios.load import load_scenario
from ..world import BACKENDS, open_world
from ..world.arm_world import ArmWorld
from .kernel_cache import (
    cache_misses,
    dispatchers,
    load_record,
    loaded,
    recorded,
    write_record,
)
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
ARM = "ur5"
"""The shipped arm the arm kernels are warmed with (any arm would do: module docstring)."""
ARM_GOAL = (0.6, -0.8, 0.8, 0.3, 0.2, 0.1)
"""rad: the goal configuration of :data:`ARM`'s second warm-up problem, clear of
:data:`SCENARIO`'s obstacles posed to it, its wrist joints away from their start."""
ARM_COMPILE_SECONDS = 30
"""About how long the arm kernels take to compile with an empty cache on two cores, s
(measured: 29 s of a first UR5 plan's 35 s)."""

_lock = threading.Lock()
_warm = False
_arms_warm = False
_planned: set[tuple[str, str]] = set()
"""The (planner, backend) pairs this process (or the one it was forked from) has planned."""
T = TypeVar("T")


def warm(
    notify: Callable[[], None] | None = None, after: float = NOTIFY_AFTER, plans: bool = False
) -> float:
    """Compile, or load from the cache, every kernel the planners use, once per process:
    the argument types of the record an earlier warm-up of this code left
    (:func:`~.kernel_cache.recorded`), else through the warm-up's plans, which leave that
    record (one made by a compile is planned again once: a compile also adds the types it
    asked of the kernels a kernel calls, which no later process needs).

    With ``plans`` the warm-up's plans run in any case (once per process): for plans made
    in processes forked from this one, one at a time, that could not make a first plan
    of their own (:func:`plan_warm`) without spending their time limit on it.

    ``notify`` is called (from another thread, at most once) when the warm-up compiles: a
    kernel missed numba's cache and the warm-up has run for ``after`` seconds (loading
    from the cache takes most of a second, numba's own start-up, so a timer alone cannot
    tell).  Returns the seconds the warm-up took, 0.0 when this process (or the one it
    was forked from) was warm already."""
    global _warm
    with _lock:  # a Dask worker runs its tasks in threads
        planned = set(_planned) >= _warm_up_pairs()
        if _warm and (planned or not plans):
            return 0.0
        compiled = list(dispatchers().values())
        misses = cache_misses(compiled)
        t0 = time.perf_counter()
        with _watching(notify, after, compiled):
            record = None if plans else recorded()
            if record is None or record[1] or not load_record(record[0]):
                _plan_all()
                _plan_arms()
                write_record(compiled=cache_misses(compiled) > misses)
        _warm = True
        return time.perf_counter() - t0


def warm_arms(notify: Callable[[], None] | None = None, after: float = NOTIFY_AFTER) -> float:
    """Compile, or load from the cache, the kernels the arm planners use
    (:mod:`repro.kernels.chain` and the field's, geometry's and jump's they share), once
    per process, through the arm planners' own code (:func:`_plan_arms`), for a command
    that plans another arm than the PUMA560 and finds no record of the warm-up
    (:func:`repro.cli.warmup.ready_kernels`).  :func:`warm`
    warms them too, and its record lists them; this leaves no record (a record says that
    every kernel is compiled on disk).

    ``notify`` and ``after`` as for :func:`warm`.  Returns the seconds it took, 0.0 when
    this process (or the one it was forked from) was warm already."""
    global _arms_warm
    with _lock:
        if _warm or _arms_warm:
            return 0.0
        t0 = time.perf_counter()
        with _watching(notify, after, list(dispatchers().values())):
            _plan_arms()
        _arms_warm = True
        return time.perf_counter() - t0


def plan_warm(plan: Callable[[], T], planner: str, backend: str) -> T:
    """``plan()`` of ``planner`` on ``backend``, planned again when it was the first of
    that pair in this process or a kernel compiled or loaded while it ran
    (:func:`~.kernel_cache.loaded`), so that no time it measured holds a compile, a load
    or the start-up costs of a first call (numba's reading of new argument types, a
    world's first use): a plan is its own warm-up.  The warm-up's plans count as firsts
    (:func:`warm` with plans).

    A plan is a function of its task (the same seed gives the same path), so the repeat
    gives what a warm process gives.  The repeats end: each follows a first plan or a
    plan that added an argument type to some kernel, and a plan's kernels see finitely
    many (one repeat, as a rule)."""
    while True:
        before = loaded()
        answer = plan()
        first = (planner, backend) not in _planned
        _planned.add((planner, backend))
        if not first and loaded() == before:
            return answer


@contextlib.contextmanager
def _watching(notify: Callable[[], None] | None, after: float, compiled: list) -> Iterator[None]:
    """Run the block with a watcher (:func:`_watch`) that calls ``notify``, from another
    thread and at most once, when a kernel of ``compiled`` misses numba's cache while the
    block has run for ``after`` seconds; the watcher ends with the block."""
    done = threading.Event()
    if notify is not None:
        watch = (done, notify, after, compiled, cache_misses(compiled))
        threading.Thread(target=_watch, args=watch, name="warm-watch", daemon=True).start()
    try:
        yield
    finally:
        done.set()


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


def _warm_up_pairs() -> set[tuple[str, str]]:
    """The (planner, backend) pairs the warm-up plans: every planner of the registry that
    needs no optional extra, on every backend."""
    plain = [name for name, spec in PLANNERS.items() if spec.extra is None]
    return {(name, backend) for backend in BACKENDS for name in plain}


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
            _planned.add((name, backend))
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


def _plan_arms() -> None:
    """The arm warm-up's plans and checks (module docstring): each walk of
    :data:`~repro.planners.catalogue.PAPER_PLANNERS` on each of :func:`arm_problems`,
    re-checked; then a configuration, a batch and a motion put to the checker, as OMPL's
    planners put them.  Nothing where :data:`ARM`'s model is not installed (a wheel
    carries no ``urdf/`` folder): an arm command then compiles at its first plan, and
    says so."""
    if not arm_path(ARM).is_file():
        return
    world, params, problems = arm_problems()
    settings = ArmSettings()
    for problem in problems:
        for name in PAPER:
            plan = plan_arm(name, world, problem, params, settings, 0)
            measure(plan, world, name, problem, 0, params, settings)
    checker = ArmChecker(world)
    start, goal = np.asarray(problems[-1].start), np.asarray(problems[-1].goal)
    checker.colliding(start)
    checker.in_collision(np.stack([start, goal]))
    checker.motion(start, goal)


def arm_problems() -> tuple[ArmWorld, PlannerParams, tuple[ArmProblem, ArmProblem]]:
    """The arm warm-up's world, parameters and problems: :data:`ARM` among
    :data:`SCENARIO`'s obstacles posed to it, from its zero configuration to the
    scenario's goal point and to :data:`ARM_GOAL`
    (:func:`~repro.scenarios.arm.paper_scene_for`)."""
    scenario = load_scenario(SCENARIO)
    obstacles, to_point = paper_scene_for(scenario, arm(ARM))
    to_goal = ArmProblem(to_point.start, ARM_GOAL, f"{SCENARIO} ({ARM}, to a configuration)")
    return ArmWorld(arm(ARM), obstacles), resolve_params(scenario), (to_point, to_goal)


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
