"""OMPL's geometric planners in an arm's full joint space, on the arm checker.

The same planners, settings and seeding as for the PUMA560 (:mod:`repro.planners.ompl`:
:data:`~repro.planners.ompl.OMPL_PLANNERS`, the poll budget ``ompl_iterations``, the time
guard, the seed reset before each query); the state space is every joint within the
arm's limits, validity is :meth:`~.checker.ArmChecker.colliding` and every motion the exact
test of :meth:`~.checker.ArmChecker.free`.  The goal is the problem's goal configuration.
Needs the optional extra ``[ompl]``.
"""

from __future__ import annotations

import time

import numpy as np

from ...robot.numeric_ik import solve
from ...world.arm_world import ArmWorld
from ..details import Details
from ..ompl import OmplPlanner, seeded, solve_query
from ..params import PlannerParams
from .checker import ArmChecker
from .lattice import START_COLLIDES, ArmPlan, ArmProblem, ArmSettings, plan_lattice


def connect_arm(
    checker: ArmChecker,
    q_from: np.ndarray,
    goal: np.ndarray,
    params: PlannerParams,
    seed: int,
    planner: OmplPlanner,
) -> tuple[np.ndarray, bool, str, bool]:
    """One query of ``planner`` from ``q_from`` to ``goal`` on ``checker``: (path (p, dof),
    solved, reason, whether the time guard ended it)."""
    ob, og = seeded(seed)
    bounds = (checker.chain.lower, checker.chain.upper)
    goals = np.asarray(goal, dtype=float)[None]
    return solve_query(
        ob, og, checker, np.asarray(q_from, dtype=float), goals, params, planner, bounds
    )


def goal_configuration(
    checker: ArmChecker, problem: ArmProblem, settings: ArmSettings, seed: int
) -> tuple[np.ndarray | None, Details]:
    """The problem's goal configuration: its own, or for a goal point a numeric IK
    solution (:func:`repro.robot.numeric_ik.solve`: the lattice joints move, the others
    keep the start's values, out of collision by the checker, counted), with what the IK
    cost (``ik_s``, ``ik_starts``, ``ik_found``)."""
    if problem.goal is not None:
        return np.asarray(problem.goal, dtype=float), Details()
    chain = checker.chain
    if out_of_reach(chain, problem, settings):  # no solution to search for
        return None, Details(ik_s=0.0, ik_starts=0, ik_found=False)
    k = settings.moved(chain.name, chain.dof)
    start = np.asarray(problem.start, dtype=float)
    rng = np.random.default_rng(seed)
    point = np.asarray(problem.goal_point, dtype=float)
    ik = solve(chain, point, start, rng, lambda q: not checker.colliding(q), k, k + 1)
    found = ik.q is not None
    return ik.q, Details(ik_s=float(ik.seconds), ik_starts=int(ik.starts), ik_found=found)


def out_of_reach(chain, problem: ArmProblem, settings: ArmSettings) -> str:
    """ ", the goal point lies beyond the control point's reach" with the numbers, when it
    does (the lengths of the fixed origins from joint 1 to link k + 1, and to the tip for
    k = dof, bound how far the control point can be from joint 1), else ""."""
    if problem.goal_point is None:
        return ""
    k = settings.moved(chain.name, chain.dof)
    shoulder = chain.shoulder
    reach = sum(float(np.linalg.norm(j.origin[:3, 3])) for j in chain.joints[1 : k + 1])
    if k >= chain.dof:
        reach += float(np.linalg.norm(chain.tip_offset[:3, 3]))
    far = float(np.linalg.norm(np.asarray(problem.goal_point) - shoulder))
    if far <= reach:
        return ""
    return f": the goal is {far:.3f} m from joint 1, beyond the control point's reach {reach:.3f} m"


def plan_ompl_arm(
    planner: OmplPlanner,
    world: ArmWorld,
    problem: ArmProblem,
    params: PlannerParams,
    settings: ArmSettings,
    seed: int,
) -> ArmPlan:
    """One query of ``planner`` from ``problem.start`` to the goal configuration on
    ``world`` (for a goal point, a numeric IK solution: :func:`goal_configuration`)."""
    t0 = time.perf_counter()
    checker = ArmChecker(world)
    start = np.asarray(problem.start, dtype=float)
    goal, details = goal_configuration(checker, problem, settings, seed)
    if goal is None:
        reason = "no collision-free IK solution" + out_of_reach(checker.chain, problem, settings)
        path, ok, clock = start[None], False, False
    elif checker.colliding(start) or checker.colliding(goal):
        collides = START_COLLIDES if checker.colliding(start) else "the goal configuration collides"
        path, ok, reason, clock = start[None], False, collides, False
    else:
        path, ok, reason, clock = connect_arm(checker, start, goal, params, seed, planner)
    details.path_states, details.time_guard_hit = len(path), bool(clock)
    return ArmPlan(path, ok, reason, [], checker, time.perf_counter() - t0, details)


def plan_complete_arm(
    world: ArmWorld,
    problem: ArmProblem,
    params: PlannerParams,
    settings: ArmSettings,
    seed: int,
    fallback: OmplPlanner,
) -> ArmPlan:
    """The improved planner with a complete fallback, on an arm: the improved walk, and
    where it fails (any reason but the time limit), one query of ``fallback`` from where
    it stopped to the goal configuration, on the same checker (the PUMA560's
    ``improved-complete`` calls it when the jump-out fails to escape; here the walk's own
    end is the hand-over)."""
    t0 = time.perf_counter()
    walked = plan_lattice("improved", world, problem, params, settings, seed)
    walked.details.fallback_ran = False
    if walked.success or walked.reason.startswith("time limit") or walked.reason == START_COLLIDES:
        return walked  # nothing for a fallback to plan from
    checker = walked.checker
    goal, ik = goal_configuration(checker, problem, settings, seed)
    d = walked.details
    d.ik_s, d.ik_starts, d.ik_found = ik.ik_s, ik.ik_starts, ik.ik_found
    if goal is None:
        walked.reason += "; no collision-free IK solution for the fallback"
        return walked
    path, ok, reason, clock = connect_arm(checker, walked.path[-1], goal, params, seed, fallback)
    d.fallback_ran, d.walk_reason, d.time_guard_hit = True, walked.reason, bool(clock)
    joined = np.concatenate([walked.path, path[1:]]) if ok else walked.path
    why = f"the walk failed ({walked.reason}); {fallback.name} {reason}"
    plan_s = time.perf_counter() - t0
    return ArmPlan(joined, ok, why, walked.extreme, checker, plan_s, walked.details)
