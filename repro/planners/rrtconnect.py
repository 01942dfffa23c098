"""OMPL's RRT-Connect in the same 3-joint space with the same collision checker.

An external, standard sampling-based baseline for the benchmark (not part of the paper).
The validity checker is a callable on our world (``world.in_collision``); motions are
checked by OMPL every lambda/10 per joint, as our dense re-checks do.  RRT-Connect needs
goal *configurations*: the workspace goal is turned into every distinct collision-free
inverse-kinematics solution found from a fixed set of starts (bounded least squares).

Reproducibility: every query first resets OMPL's seed generator (``ompl.util.RNG.setSeed``,
from which each new planner, sampler and simplifier draws its seed), and it stops after a
fixed number of planner iterations (``iterations``; a termination condition that counts its
own calls), not on the wall clock, so the same seed gives the same path in any process and
in any order.  A wall-clock guard (``time_guard``) ends only runaway queries.  Needs the
optional extra ``repro[ompl]``.
"""

from __future__ import annotations

import gc
import time

import numpy as np

from ..errors import ReproError
from ..kinematics import PUMA560, Robot, wrist_centre
from ..params import PlannerParams
from .common import PlanResult, goal_warnings, motion_steps

DEFAULT_ITERATIONS = 5000
"""Planner iterations per RRT-Connect query."""
DEFAULT_SIMPLIFY_CHECKS = 500
"""Termination checks allowed to OMPL's path simplification (its unit of work)."""
DEFAULT_TIME_GUARD = 10.0
"""Seconds after which a runaway query is stopped whatever its iteration count."""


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


def goal_configurations(world, goal, robot: Robot = PUMA560, tol: float = 1e-4) -> np.ndarray:
    """Distinct collision-free joint solutions (k, 3) whose wrist centre is at ``goal``."""
    from scipy.optimize import least_squares

    goal = np.asarray(goal, dtype=float)
    lo, hi = robot.lower[:3], robot.upper[:3]
    found: list[np.ndarray] = []
    for f2 in (0.3, 0.7):
        for f3 in (0.3, 0.7):
            for q1 in np.linspace(lo[0], hi[0], 5):
                x0 = np.array([q1, lo[1] + f2 * (hi[1] - lo[1]), lo[2] + f3 * (hi[2] - lo[2])])
                sol = least_squares(lambda q: wrist_centre(q, robot) - goal, x0, bounds=(lo, hi))
                if np.linalg.norm(sol.fun) > tol:
                    continue
                if any(np.max(np.abs(sol.x - q)) < 1e-3 for q in found):
                    continue
                if not bool(np.asarray(world.in_collision(sol.x)).reshape(-1)[0]):
                    found.append(sol.x)
    return np.array(found).reshape(-1, 3)


def plan_rrtconnect(
    world,
    goal,
    start=(0.0,) * 6,
    params: PlannerParams | None = None,
    seed: int = 0,
    scenario: str = "",
    robot: Robot = PUMA560,
    simplify: bool = False,
    iterations: int = DEFAULT_ITERATIONS,
    time_guard: float = DEFAULT_TIME_GUARD,
    simplify_checks: int = DEFAULT_SIMPLIFY_CHECKS,
) -> PlanResult:
    """One RRT-Connect query from ``start`` to any goal configuration."""
    t0 = time.perf_counter()
    params = params or PlannerParams()
    ob, og, ou = _ompl()
    ou.setLogLevel(ou.LOG_NONE)  # setSeed complains once sampling has started; it still works
    ou.RNG.setSeed(int(seed) + 1)  # 0 would mean "random"
    q0 = np.asarray(start, dtype=float)[:3]
    goal = np.asarray(goal, dtype=float)
    name = "rrtconnect-simplify" if simplify else "rrtconnect"
    goals = goal_configurations(world, goal, robot)
    warnings = goal_warnings(tuple(world.balls), goal, params)
    if len(goals) == 0:
        path, ok, reason, clock = q0[None], False, "no collision-free goal configuration", False
    else:
        t_solve = time.perf_counter()
        path, ok, reason, clock = _solve(
            ob,
            og,
            world,
            robot,
            q0,
            goals,
            params,
            simplify,
            iterations,
            time_guard,
            simplify_checks,
        )
        solve_s = time.perf_counter() - t_solve
    joints = np.concatenate([path, np.zeros((len(path), 3))], axis=1)
    # end points along the executed joint-space motion, for dx_sum comparable to ours
    dense = [path[:1]] + [
        motion_steps(a, b, params.step / 10) for a, b in zip(path, path[1:], strict=False)
    ]
    dense_pts = wrist_centre(np.vstack(dense), robot)
    result = PlanResult(
        success=ok,
        reason=reason,
        planner=name,
        seed=seed,
        backend=getattr(world, "name", type(world).__name__),
        scenario=scenario,
        joints=joints,
        end_points=wrist_centre(path, robot),
        extreme_points=[],
        params=params,
        warnings=warnings,
        final_distance=float(np.linalg.norm(wrist_centre(path[-1], robot) - goal)),
    )
    result.extra["path_states"] = len(path)
    result.extra["dense_dx_sum"] = float(np.sum(np.linalg.norm(np.diff(dense_pts, axis=0), axis=1)))
    result.extra["goal_configurations"] = len(goals)
    result.extra["time_guard_hit"] = clock  # results are reproducible only when False
    result.timing["plan_s"] = time.perf_counter() - t0
    if len(goals):
        result.timing["solve_s"] = solve_s  # without the inverse kinematics
    return result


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


def _solve(ob, og, world, robot, q0, goals, params, simplify, iterations, guard, checks):
    space = ob.RealVectorStateSpace(3)
    bounds = ob.RealVectorBounds(3)
    for i in range(3):
        bounds.setLow(i, float(robot.lower[i]))
        bounds.setHigh(i, float(robot.upper[i]))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)

    def valid(state) -> bool:
        q = np.array([state[0], state[1], state[2]])
        return not bool(np.asarray(world.in_collision(q)).reshape(-1)[0])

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
        ss.simplifySolution(_budget(ob, checks, guard, hit))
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
