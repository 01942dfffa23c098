"""OMPL's RRT-Connect in the same 3-joint space with the same collision checker.

An external, standard sampling-based baseline for the benchmark (not part of the paper).
The validity checker is a callable on our world (``world.in_collision``); motions are
checked by OMPL every lambda/10 per joint, as our dense re-checks do.  RRT-Connect needs
goal *configurations*: the workspace goal is turned into every distinct collision-free
inverse-kinematics solution found from a fixed set of starts (bounded least squares).

Reproducibility: every query first resets OMPL's seed generator (``ompl.util.RNG.setSeed``,
from which each new planner, sampler and simplifier draws its seed), and it stops after a
fixed number of planner iterations (``rrtconnect_iterations``; a termination condition
that counts its own calls), not on the wall clock, so the same seed gives the same path in
any process and in any order.  A wall-clock guard (``rrtconnect_time_guard``) ends only
runaway queries.  Needs the
optional extra ``repro[ompl]``.
"""

from __future__ import annotations

import gc
import time

import numpy as np

from ..errors import ReproError
from ..robot.ik import goal_configurations
from ..robot.kinematics import wrist_centre
from ..robot.model import PUMA560, Robot
from ..world.base import World
from .field import goal_warnings
from .motion import motion_steps
from .params import PlannerParams
from .problem import Problem
from .result import PlanResult


def _ompl():
    try:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou
    except ImportError:
        raise ReproError(
            "the rrtconnect planner needs OMPL: pip install 'repro[ompl]' (PyPI package ompl)"
        ) from None
    return ob, og, ou


def plan_rrtconnect(
    world: World, problem: Problem, params: PlannerParams, seed: int, robot: Robot = PUMA560
) -> PlanResult:
    """One RRT-Connect query from ``problem.start`` to any goal configuration."""
    return _plan(world, problem, params, seed, robot, simplify=False)


def plan_rrtconnect_simplify(
    world: World, problem: Problem, params: PlannerParams, seed: int, robot: Robot = PUMA560
) -> PlanResult:
    """:func:`plan_rrtconnect`, then OMPL's path simplification."""
    return _plan(world, problem, params, seed, robot, simplify=True)


def _plan(
    world: World,
    problem: Problem,
    params: PlannerParams,
    seed: int,
    robot: Robot,
    simplify: bool,
) -> PlanResult:
    t0 = time.perf_counter()
    ob, og, ou = _ompl()
    ou.setLogLevel(ou.LOG_NONE)  # setSeed complains once sampling has started; it still works
    ou.RNG.setSeed(int(seed) + 1)  # 0 would mean "random"
    q0 = np.asarray(problem.start, dtype=float)[:3]
    goal = np.asarray(problem.goal, dtype=float)
    goals = goal_configurations(goal, lambda q: _colliding(world, q), robot)
    warnings = goal_warnings(tuple(world.balls), goal, params)
    if len(goals) == 0:
        path, ok, reason, clock = q0[None], False, "no collision-free goal configuration", False
    else:
        t_solve = time.perf_counter()
        path, ok, reason, clock = _solve(ob, og, world, robot, q0, goals, params, simplify)
        solve_s = time.perf_counter() - t_solve
    result = PlanResult(
        success=ok,
        reason=reason,
        planner="rrtconnect-simplify" if simplify else "rrtconnect",
        seed=seed,
        backend=world.name,
        scenario=problem.name,
        joints=np.concatenate([path, np.zeros((len(path), 3))], axis=1),
        end_points=wrist_centre(path, robot),
        extreme_points=[],
        params=params,
        warnings=warnings,
        final_distance=float(np.linalg.norm(wrist_centre(path[-1], robot) - goal)),
    )
    result.extra["path_states"] = len(path)
    result.extra["dense_dx_sum"] = dense_dx_sum(path, params.step / 10, robot)
    result.extra["goal_configurations"] = len(goals)
    result.extra["time_guard_hit"] = clock  # results are reproducible only when False
    result.timing["plan_s"] = time.perf_counter() - t0
    if len(goals):
        result.timing["solve_s"] = solve_s  # without the inverse kinematics
    return result


def _colliding(world: World, q: np.ndarray) -> bool:
    return bool(np.asarray(world.in_collision(q)).reshape(-1)[0])


def dense_dx_sum(path: np.ndarray, max_joint_step: float, robot: Robot = PUMA560) -> float:
    """The wrist centre's path length along the executed joint-space segments of ``path``
    (k, 3), sampled at most ``max_joint_step`` apart, m: the Delta-X_sum comparable with the
    lattice planners' (whose steps are short)."""
    dense = [path[:1]] + [
        motion_steps(a, b, max_joint_step) for a, b in zip(path, path[1:], strict=False)
    ]
    pts = wrist_centre(np.vstack(dense), robot)
    return float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))


def _budget(ob, iterations: int, guard: float, hit: list[bool]):
    """A termination condition true after ``iterations`` calls or ``guard`` seconds; sets
    ``hit[0]`` when the clock ended it."""
    calls = [0]
    deadline = time.perf_counter() + guard

    def done() -> bool:
        calls[0] += 1
        if calls[0] > iterations:
            return True
        if time.perf_counter() > deadline:
            hit[0] = True
            return True
        return False

    return ob.PlannerTerminationCondition(done)


def _solve(ob, og, world, robot, q0, goals, params: PlannerParams, simplify: bool):
    iterations, guard = params.rrtconnect_iterations, params.rrtconnect_time_guard
    space = ob.RealVectorStateSpace(3)
    bounds = ob.RealVectorBounds(3)
    for i in range(3):
        bounds.setLow(i, float(robot.lower[i]))
        bounds.setHigh(i, float(robot.upper[i]))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)

    def valid(state) -> bool:
        return not _colliding(world, np.array([state[0], state[1], state[2]]))

    ss.setStateValidityChecker(valid)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution((params.step / 10) / space.getMaximumExtent())
    start = space.allocState()
    for i in range(3):
        start[i] = float(q0[i])
    ss.setStartState(start)
    goal_states = ob.GoalStates(si)
    for q in goals:
        g = space.allocState()
        for i in range(3):
            g[i] = float(q[i])
        goal_states.addState(g)
    ss.setGoal(goal_states)
    ss.setPlanner(og.RRTConnect(si))
    hit = [False]
    ss.solve(_budget(ob, iterations, guard, hit))
    ok = bool(ss.haveExactSolutionPath())
    if ok and simplify:
        ss.simplifySolution(_budget(ob, params.rrtconnect_simplify_checks, guard, hit))
    if ss.haveSolutionPath():
        p = ss.getSolutionPath()
        path = np.array([[p.getState(i)[j] for j in range(3)] for i in range(p.getStateCount())])
    else:
        path = q0[None]
    ss.clear()
    del ss, si, goal_states, space
    gc.collect()
    reason = "reached the goal" if ok else f"no exact solution within {iterations} iterations"
    return path, ok, reason, hit[0]
