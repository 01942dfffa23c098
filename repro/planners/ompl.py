"""OMPL's geometric planners in the same 3-joint space with the same checker, and in another
arm's full joint space on its checker (:func:`plan_ompl_arm`: every joint within the
arm's limits, the goal the problem's goal configuration or a numeric IK solution).

External, standard sampling-based baselines for the benchmark (not part of the paper).
Every query uses one :class:`~repro.planners.motion.Checker`: OMPL's state validity
checker is its single-configuration verdict and OMPL's motion validator is a Python
subclass of ``ompl.base.MotionValidator`` that runs the same exact adaptive motion test as
the lattice planners (so no resolution parameter is involved and the counts of checks are
comparable).  The workspace goal X_g0 becomes goal *configurations*: every collision-free
closed-form inverse-kinematics solution within the limits (:mod:`repro.robot.ik`); the time
spent on them is reported apart (``timing.ik_s``) from OMPL's (``timing.solve_s``).

Each planner stops at its first exact solution: the optimization objective's cost
threshold is infinite, so the asymptotically optimal planners (RRT*, BIT*, ...) return the
first path they find, as "time to first solution" in Planner Arena.  Left out: PRM and
PRM*, which grow their roadmap in a second thread that deadlocks on the Python callbacks,
AORRTC, which on paper-5.2 did not return within 30 s although its termination
condition had long been met, and BFMT*, after whose first query the next query of any
planner in the same process crashed (a segmentation fault, ompl 2.0.1).

Reproducibility: every query first resets OMPL's seed generator (``ompl.util.RNG.setSeed``,
from which each new planner, sampler and simplifier draws its seed), and it stops after a
fixed number of polls of its termination condition (``ompl_iterations``), not on the wall
clock, so the same seed gives the same path in any process and in any order.  A
wall-clock guard (``ompl_time_guard``) ends only runaway queries.  Needs the optional
extra ``[ompl]``.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import ReproError
from ..robot.chain import Chain
from ..robot.ik import goal_configurations
from ..robot.kinematics import wrist_centre
from ..robot.model import PUMA560
from ..robot.numeric_ik import solve
from ..world.arm_world import ArmWorld
from ..world.base import World
from .catalogue import OMPL_ENTRIES
from .details import Details
from .extras import install_command
from .field import goal_warnings
from .motion import ArmChecker, Checker, CollisionChecker
from .params import PlannerParams
from .problem import START_COLLIDES, ArmProblem, ArmSettings, Problem
from .result import ArmPlan, PlanResult, dense_dx_sum

Array = np.ndarray


@dataclass(frozen=True)
class OmplPlanner:
    """One of OMPL's geometric planners under our name: the ``ompl.geometric`` class and
    whether OMPL's path simplification follows the query."""

    name: str
    cls: str
    description: str
    simplify: bool = False

    def __call__(
        self,
        world: World,
        problem: Problem,
        params: PlannerParams,
        seed: int,
        robot: Chain = PUMA560,
    ) -> PlanResult:
        return plan_ompl(world, problem, params, seed, self, robot)


OMPL_PLANNERS = tuple(
    OmplPlanner(e.name, e.ompl_class, e.description, e.simplify) for e in OMPL_ENTRIES
)
"""The OMPL planners offered, RRT-Connect first."""


def _ompl():
    try:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou
    except ImportError:
        raise ReproError(
            f"the OMPL planners need OMPL: {install_command('ompl')} (PyPI package ompl)"
        ) from None
    return ob, og, ou


def seeded(seed: int):
    """OMPL's modules (base, geometric) with its seed generator reset for a new query."""
    ob, og, ou = _ompl()
    ou.setLogLevel(ou.LOG_NONE)  # setSeed complains once sampling has started; it still works
    ou.RNG.setSeed(int(seed) + 1)  # 0 would mean "random"
    return ob, og


def connect(
    checker: Checker, q_from: Array, goals: Array, params: PlannerParams, seed: int
) -> Array | None:
    """One ``rrtconnect`` query, seeded from ``seed`` as every query, from joints ``q_from``
    (3,) to any goal configuration (k, 3), every state and motion answered by ``checker``:
    the path (n, 3) or None (no goal, or no solution in ``params.ompl_iterations`` polls)."""
    if len(goals) == 0:
        return None
    ob, og = seeded(seed)
    q0 = np.asarray(q_from, dtype=float)[:3]
    path, ok, _, _ = solve_query(ob, og, checker, q0, goals, params, OMPL_PLANNERS[0])
    return path if ok else None


def plan_ompl(
    world: World,
    problem: Problem,
    params: PlannerParams,
    seed: int,
    planner: OmplPlanner,
    robot: Chain = PUMA560,
) -> PlanResult:
    """One query of ``planner`` from ``problem.start`` to any goal configuration; none
    when the start is within the goal tolerance already (the path is the start, as every
    planner's)."""
    t0 = time.perf_counter()
    ob, og = seeded(seed)
    checker = Checker(world, robot)
    q0 = np.asarray(problem.start, dtype=float)[:3]
    goal = np.asarray(problem.goal, dtype=float)
    t_ik = time.perf_counter()
    goals = goal_configurations(goal, checker.colliding, robot)
    ik_s = time.perf_counter() - t_ik
    warnings = goal_warnings(tuple(world.balls), goal, params)
    t_solve = time.perf_counter()
    if np.linalg.norm(wrist_centre(q0, robot) - goal) <= params.goal_tolerance:
        path, ok, reason, clock = q0[None], True, "reached the goal", False  # no move, as all
    elif len(goals) == 0:
        path, ok, reason, clock = q0[None], False, "no collision-free goal configuration", False
    else:
        path, ok, reason, clock = solve_query(ob, og, checker, q0, goals, params, planner)
    solve_s = time.perf_counter() - t_solve
    plan_s = time.perf_counter() - t0  # what follows measures the path, it does not plan
    result = PlanResult(
        success=ok,
        reason=reason,
        planner=planner.name,
        seed=seed,
        backend=world.name,
        scenario=problem.name,
        joints=np.concatenate([path, np.zeros((len(path), 3))], axis=1),
        end_points=wrist_centre(path, robot),
        extreme_points=[],
        params=params,
        warnings=warnings,
        final_distance=float(np.linalg.norm(wrist_centre(path[-1], robot) - goal)),
        dense_dx_sum=dense_dx_sum(path, params.step / 10, robot),
    ).counted(checker)
    result.details = Details(  # results are reproducible only when the guard is not hit
        path_states=len(path), goal_configurations=len(goals), time_guard_hit=bool(clock)
    )
    result.timing.update(plan_s=plan_s, ik_s=ik_s, solve_s=solve_s)
    return result


def _budget(ob, iterations: int, guard: float, hit: list[bool]):
    """A termination condition true after ``iterations`` polls or ``guard`` seconds; sets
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


@functools.cache
def _validator_class(ob) -> type:
    """``ompl.base.MotionValidator`` answered by any arm's checker
    (:class:`~repro.planners.motion.CollisionChecker`)."""

    class CheckerMotionValidator(ob.MotionValidator):
        def __init__(self, si, checker: CollisionChecker, dim: int = 3) -> None:
            super().__init__(si)
            self.checker = checker
            self.dim = dim

        def checkMotion(self, s1, s2) -> bool:  # noqa: N802 (OMPL's name)
            # ompl 2.0's binding maps the last-valid-state form onto this one without
            # setting the last valid state, so the KPIECE planners never keep part of a
            # refused motion (safe; they differ there from native OMPL)
            return self.checker.free(values(s1, self.dim), values(s2, self.dim))

    return CheckerMotionValidator


def joint_space(ob, robot: Chain = PUMA560, lower: Array | None = None, upper: Array | None = None):
    """OMPL's state space of joints 1-3 within Table 1's limits (or of as many joints as
    ``lower`` and ``upper`` give, within them)."""
    lo = robot.lower[:3] if lower is None else lower
    hi = robot.upper[:3] if upper is None else upper
    space = ob.RealVectorStateSpace(len(lo))
    bounds = ob.RealVectorBounds(len(lo))
    for i in range(len(lo)):
        bounds.setLow(i, float(lo[i]))
        bounds.setHigh(i, float(hi[i]))
    space.setBounds(bounds)
    return space


def state(space, q: Array):
    """A state of ``space`` holding the joints q."""
    s = space.allocState()
    for i in range(len(q)):
        s[i] = float(q[i])
    return s


def values(s, dim: int) -> Array:
    """The joints (dim,) an OMPL state holds."""
    return np.array([s[i] for i in range(dim)])


def goal_states(ob, si, space, goals: Array):
    """OMPL goal states for the goal configurations (k, 3)."""
    out = ob.GoalStates(si)
    for q in goals:
        out.addState(state(space, q))
    return out


def solve_query(
    ob,
    og,
    checker: CollisionChecker,
    q0,
    goals,
    params: PlannerParams,
    planner: OmplPlanner,
    bounds=None,
):
    """One query of ``planner`` from q0 to any of ``goals`` on ``checker`` (its
    ``colliding`` and ``free``): joints 1-3 of the PUMA560, or the joints within
    ``bounds`` (lower, upper).  Returns (path, solved, reason, whether the clock ended it)."""
    iterations, guard = params.ompl_iterations, params.ompl_time_guard
    space = joint_space(ob, checker.robot) if bounds is None else joint_space(ob, None, *bounds)
    dim = len(q0)
    ss = og.SimpleSetup(space)
    colliding: Callable[[Array], bool] = checker.colliding
    ss.setStateValidityChecker(lambda s: not colliding(values(s, dim)))
    si = ss.getSpaceInformation()
    validator = _validator_class(ob)(si, checker, dim)
    si.setMotionValidator(validator)
    objective = ob.PathLengthOptimizationObjective(si)
    objective.setCostThreshold(ob.Cost(float("inf")))  # the first solution satisfies
    ss.setOptimizationObjective(objective)
    ss.setStartState(state(space, q0))
    ss.setGoal(goal_states(ob, si, space, goals))
    ss.setPlanner(getattr(og, planner.cls)(si))
    hit = [False]
    ss.solve(_budget(ob, iterations, guard, hit))
    ok = bool(ss.haveExactSolutionPath())
    if ok and planner.simplify:
        ss.simplifySolution(_budget(ob, params.ompl_simplify_checks, guard, hit))
    if ok:
        p = ss.getSolutionPath()
        path = np.array([values(p.getState(i), dim) for i in range(p.getStateCount())])
    else:
        path = q0[None]
    ss.clear()
    # release OMPL's objects before the Python-side validator and objective they hold
    del ss, si
    del validator, objective
    reason = "reached the goal" if ok else f"no exact solution within {iterations} polls"
    return path, ok, reason, hit[0]


def connect_arm(
    checker: ArmChecker,
    q_from: np.ndarray,
    goal: np.ndarray,
    params: PlannerParams,
    seed: int,
    planner: OmplPlanner,
    time_limit: float = math.inf,
) -> tuple[np.ndarray, bool, str, bool]:
    """One query of ``planner`` from ``q_from`` to ``goal`` on ``checker``: (path (p, dof),
    solved, reason, whether the time guard ended it).  Its clock guard is
    ``ompl_time_guard`` or, when sooner, what is left of the plan's ``time_limit`` (s),
    which then is the reason it failed."""
    ob, og = seeded(seed)
    bounds = (checker.chain.lower, checker.chain.upper)
    goals = np.asarray(goal, dtype=float)[None]
    limited = time_limit < params.ompl_time_guard
    query = params.replace(ompl_time_guard=max(1e-3, time_limit)) if limited else params
    path, ok, reason, clock = solve_query(
        ob, og, checker, np.asarray(q_from, dtype=float), goals, query, planner, bounds
    )
    if clock and limited and not ok:
        reason = "time limit reached"
    return path, ok, reason, clock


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


def reduce_vertices(checker: CollisionChecker, path: Array) -> Array | None:
    """Greedy shortcut of ``path`` (n, joints): from each kept state, the farthest later
    state whose straight motion ``checker`` proves FREE.  None when some state's next
    motion is not provably free (the path cannot be executed)."""
    kept, i = [0], 0
    while i < len(path) - 1:
        j = next((j for j in range(len(path) - 1, i, -1) if checker.free(path[i], path[j])), i)
        if j == i:
            return None
        kept.append(j)
        i = j
    return path[kept]


SIMPLIFY_ATTEMPTS = 30
"""Random shortcuts :func:`simplify` tries (each at most one motion check).  On 18 UR5
problems of MotionBenchMaker (RRT-Connect, seed 0) the median raw path of 15.1 rad (L2)
became 9.5 rad with the vertices reduced alone, 7.7 with 10 or 30 shortcuts and 7.6 with
100, which took 2.5 times as long as 30 (median 39 ms against 16 ms of CPU)."""


def simplify(
    checker: CollisionChecker,
    path: Array,
    rng: np.random.Generator,
    attempts: int = SIMPLIFY_ATTEMPTS,
) -> Array:
    """A sampling planner's ``path`` (p, joints; its moves proved free) shortened as OMPL's
    simplifier shortens it, every new move proved free by ``checker``'s exact test: the
    vertices reduced (:func:`reduce_vertices`), then ``attempts`` random shortcuts, each
    between two points drawn uniformly along the path's joint-space length (L2) and kept
    when the straight move joining them is free (a part of a free move is free), then the
    vertices reduced again.  The ends are kept; the length never grows."""
    path = reduce_vertices(checker, path)
    assert path is not None, "a planner's path is made of free moves"
    for _ in range(attempts):
        steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
        if len(path) < 3 or not steps.sum() > 0:
            break
        ends = np.concatenate([[0.0], np.cumsum(steps)])
        s, t = np.sort(rng.random(2) * ends[-1])
        i = min(int(np.searchsorted(ends, s, side="right")) - 1, len(steps) - 1)
        j = min(int(np.searchsorted(ends, t, side="right")) - 1, len(steps) - 1)
        if i == j:
            continue  # on one move: already straight
        a = path[i] + (s - ends[i]) / steps[i] * (path[i + 1] - path[i])
        b = path[j] + (t - ends[j]) / steps[j] * (path[j + 1] - path[j])
        if checker.free(a, b):
            path = np.concatenate([path[: i + 1], a[None], b[None], path[j + 1 :]])
    out = reduce_vertices(checker, path)
    assert out is not None
    return out


def simplified(
    checker: ArmChecker, path: Array, seed: int, details: Details
) -> Array:
    """:func:`simplify` of another arm's solved ``path`` (its rng ``default_rng(seed)``),
    with the raw path, its length and what simplifying cost written into ``details``."""
    t0, before = time.perf_counter(), checker.motion_checks
    out = simplify(checker, path, np.random.default_rng(seed))
    details.raw_path = tuple(float(x) for x in path.ravel())
    details.raw_joint_length = float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
    details.simplify_s = time.perf_counter() - t0
    details.simplify_motion_checks = checker.motion_checks - before
    return out


def plan_ompl_arm(
    planner: OmplPlanner,
    world: ArmWorld,
    problem: ArmProblem,
    params: PlannerParams,
    settings: ArmSettings,
    seed: int,
) -> ArmPlan:
    """One query of ``planner`` from ``problem.start`` to the goal configuration on
    ``world`` (for a goal point, a numeric IK solution: :func:`goal_configuration`), its
    path simplified (:func:`simplified`; ``path_states`` counts the raw path's)."""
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
        left = settings.time_limit - (time.perf_counter() - t0)
        path, ok, reason, clock = connect_arm(checker, start, goal, params, seed, planner, left)
    details.path_states, details.time_guard_hit = len(path), bool(clock)
    if ok:  # simplified, as OMPL's and VAMP's benchmarks report paths
        path = simplified(checker, path, seed, details)
    return ArmPlan(path, ok, reason, [], checker, time.perf_counter() - t0, details)
