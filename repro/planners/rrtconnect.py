"""OMPL's RRT-Connect in the same 3-joint space with the same collision checker.

An external, standard sampling-based baseline for the benchmark (not part of the paper).
The validity checker is a callable on our world (``world.in_collision``); motions are
checked by OMPL every lambda/10 per joint, as our dense re-checks do.  RRT-Connect needs
goal *configurations*: the workspace goal is turned into every distinct collision-free
inverse-kinematics solution found from a fixed set of starts (bounded least squares).

OMPL seeds its generators once per process (``ompl.util.RNG.setSeed`` before any
sampling) and stops each query on a wall-clock budget, so its results are not
bit-reproducible across runs; ours are.  Needs the optional extra ``repro[ompl]``.
"""

from __future__ import annotations

import gc
import time

import numpy as np

from ..errors import ReproError
from ..kinematics import PUMA560, Robot, wrist_centre
from ..params import PlannerParams
from .common import PlanResult, goal_warnings, motion_steps

DEFAULT_TIME_BUDGET = 1.0
"""Seconds per RRT-Connect query (and as much again for simplification)."""
_SEEDED = []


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
    time_budget: float = DEFAULT_TIME_BUDGET,
) -> PlanResult:
    """One RRT-Connect query from ``start`` to any goal configuration."""
    t0 = time.perf_counter()
    params = params or PlannerParams()
    ob, og, ou = _ompl()
    ou.setLogLevel(ou.LOG_NONE)
    if not _SEEDED:  # OMPL accepts a seed only before its first sample in a process
        ou.RNG.setSeed(int(seed) + 1)
        _SEEDED.append(seed)
    q0 = np.asarray(start, dtype=float)[:3]
    goal = np.asarray(goal, dtype=float)
    name = "rrtconnect-simplify" if simplify else "rrtconnect"
    goals = goal_configurations(world, goal, robot)
    warnings = goal_warnings(tuple(world.balls), goal, params)
    if len(goals) == 0:
        path, ok, reason = q0[None], False, "no collision-free goal configuration"
    else:
        path, ok, reason = _solve(ob, og, world, robot, q0, goals, params, simplify, time_budget)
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
    result.timing["plan_s"] = time.perf_counter() - t0
    return result


def _solve(ob, og, world, robot, q0, goals, params, simplify, budget):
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
    ss.solve(budget)
    ok = bool(ss.haveExactSolutionPath())
    if ok and simplify:
        ss.simplifySolution(budget)
    if ss.haveSolutionPath():
        p = ss.getSolutionPath()
        path = np.array([[p.getState(i)[j] for j in range(3)] for i in range(p.getStateCount())])
    else:
        path = q0[None]
    ss.clear()
    del ss, si, goal_states, space
    gc.collect()
    reason = "reached the goal" if ok else f"no exact solution within {budget:g} s"
    return path, ok, reason
