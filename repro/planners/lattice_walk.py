"""The walk on the lambda-lattice that the improved planner and the baseline share, on
every arm.

:class:`Setup` holds what both start from: the field, the neighbour search of Sec. 4.3
steps (4)-(7) with its checker, the trace holding the start, the goal warnings of
Sec. 4.2.2 and what the workspace RRT samples.  The walks themselves
(:func:`repro.planners.improved.improved_walk`,
:func:`repro.planners.baseline.baseline_walk`) are written once over it.  On the PUMA560
(:func:`setup`, :func:`plan_on_lattice`) the search is the compiled one of Table 1's
structure (:class:`~repro.planners.neighbours.NeighbourSearch`), and with ``goal_snap`` a
successful plan ends on the goal itself (:func:`snap_to_goal`, Table 4's last row).  On
another arm (:func:`plan_on_chain`) the search is the chain's
(:class:`~repro.planners.neighbours.ChainSearch`: the lattice's k joints, their control
point), the walk starts with the move of the joints off the lattice and ends with the
move to the goal configuration (:class:`~repro.planners.problem.ArmSettings`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..robot.chain import Chain
from ..robot.ik import solutions
from ..world.arm_world import ArmWorld
from ..world.base import World
from ..world.obstacles import Ball, ball_arrays
from .details import Details
from .field import Field, goal_warnings
from .motion import ArmChecker
from .neighbours import ChainSearch, NeighbourSearch, control_reach
from .params import PlannerParams
from .problem import START_COLLIDES, ArmProblem, ArmSettings, Problem
from .result import ArmPlan, PlanResult, finish
from .trace import Trace

Array = npt.NDArray[np.float64]

ORIGIN = np.zeros(3)
"""The PUMA560's joint 1, at its base origin (Table 1's d1 = 0)."""


@dataclass
class Setup:
    """What both planners start from: parameters, rng, goal X_g0, the neighbour search
    (the PUMA560's or a chain's, each with its checker and field), the trace holding the
    start, the goal warnings, the balls as arrays (centres and radii inflated by the link
    radius) for the workspace RRT, its sampling ball (``origin``, joint 1, and ``reach``,
    the control point's greatest distance from it), the wall-clock ``deadline``
    (``time.perf_counter``; infinite on the PUMA560, whose runner keeps the time) and, on
    the PUMA560, its :class:`~repro.robot.chain.Chain` (None on another arm)."""

    params: PlannerParams
    rng: np.random.Generator
    goal: Array
    search: NeighbourSearch | ChainSearch
    trace: Trace
    warnings: list[str]
    centers: Array
    inflated: Array
    robot: Chain | None
    reach: float
    origin: Array = field(default_factory=lambda: ORIGIN)
    deadline: float = math.inf
    time_limit: float = math.inf

    def out_of_time(self) -> bool:
        """Whether the wall-clock guard is spent (never on the PUMA560)."""
        return self.deadline < math.inf and time.perf_counter() > self.deadline

    def timed_out(self) -> str:
        return f"time limit of {self.time_limit:g} s reached"


def setup(
    world: World,
    problem: Problem,
    params: PlannerParams,
    seed: int,
    robot: Chain,
    invisible: Ball | None,
) -> Setup:
    """Build a :class:`Setup` (the repulsion includes ``invisible`` when given)."""
    goal = np.asarray(problem.goal, dtype=float)
    balls = tuple(world.balls)
    centers, radii = ball_arrays(balls)
    search = NeighbourSearch(world, Field(balls, params, invisible), params, robot)
    trace = Trace(robot)
    trace.add(np.asarray(problem.start, dtype=float)[:3].copy())
    return Setup(
        params=params,
        rng=np.random.default_rng(seed),
        goal=goal,
        search=search,
        trace=trace,
        warnings=goal_warnings(balls, goal, params),
        centers=centers,
        inflated=radii + params.link_radius,
        robot=robot,
        reach=robot.reach,
    )


Walk = Callable[[Setup], tuple[bool, str, list[int]]]
"""A lattice planner's loop: (success, reason, steps of extreme points) from a setup."""


def plan_on_lattice(
    name: str,
    walk: Walk,
    world: World,
    problem: Problem,
    params: PlannerParams,
    seed: int,
    robot: Chain,
    invisible: Ball | None,
) -> PlanResult:
    """Set up, ``walk`` and package the result of a planner that walks the lambda-lattice
    of Sec. 4.3 (the improved planner and the baseline), timed."""
    t0 = time.perf_counter()
    st = setup(world, problem, params, seed, robot, invisible)
    success, reason, extreme = walk(st)
    snap = snap_to_goal(st) if params.goal_snap and success else None
    result = finish(
        st.trace,
        success,
        reason,
        name,
        seed,
        world.name,
        problem.name,
        st.goal,
        extreme,
        params,
        st.warnings,
    )
    result.timing["plan_s"] = time.perf_counter() - t0
    result.counted(st.search.checker)
    if params.goal_snap:
        result.goal_snap = NOT_REACHED if snap is None else snap
    return result


SNAPPED = "snapped"
"""``PlanResult.goal_snap`` when the plan ended on X_g0 itself."""
NOT_REACHED = "not reached"
"""``PlanResult.goal_snap`` when the walk did not reach the goal tolerance."""


def snap_to_goal(st: Setup) -> str:
    """Table 4's last row, the goal X_g0 itself: from the arm joints T where the walk
    reached the goal tolerance, one more step to the closed-form IK solution of X_g0
    (:func:`repro.robot.ik.solutions`) nearest T in L1 joint distance among those whose
    motion from T is provably free (the PUMA560's).  Returns what happened, for
    ``PlanResult.goal_snap``."""
    assert st.robot is not None, "the goal snap is the PUMA560's closed-form IK"
    T = st.trace.joints[-1]
    sols = solutions(st.goal, st.robot)
    if len(sols) == 0:
        return "no IK solution"
    order = np.argsort(np.abs(sols - T).sum(axis=1), kind="stable")
    for i in order:
        if st.search.checker.free(T, sols[i]):
            st.trace.add(sols[i])
            return SNAPPED
    return "no free IK motion"


Invisible = Callable[[PlannerParams, Array, Array], Ball | None]
"""Sec. 4.2.3's invisible obstacle of a planner from its parameters, the arm's joint 1 and
the start's control point (:func:`repro.planners.improved.invisible.invisible_ball`)."""


def plan_on_chain(
    walk: Walk,
    invisible: Invisible | None,
    world: ArmWorld,
    problem: ArmProblem,
    params: PlannerParams,
    settings: ArmSettings,
    seed: int,
) -> ArmPlan:
    """Plan with the lattice planner ``walk`` (with Sec. 4.2.3's invisible obstacle when
    ``invisible`` gives one) on another arm's ``world``: the lattice joints and control point of
    ``settings``, the joints off the lattice first moved to their goal values (``wrist =
    "goal"``), the walk, and from where it reached X_g0 the move to the goal configuration
    (module docstring); timed, the rng ``default_rng(seed)``."""
    t0 = time.perf_counter()
    chain = world.chain
    k = settings.moved(chain.name, chain.dof)
    rng = np.random.default_rng(seed)
    start = np.asarray(problem.start, dtype=float)
    checker = ArmChecker(world)
    search = ChainSearch(checker, params, k, start)
    goal_q = None if problem.goal is None else np.asarray(problem.goal, dtype=float)
    goal = np.asarray(problem.goal_point, dtype=float) if goal_q is None else search.point(goal_q)
    balls = world.field_balls()
    centers, radii = ball_arrays(balls)
    start_point = search.point(start)
    ghost = invisible(params, chain.shoulder, start_point) if invisible else None
    search.field = Field(balls, params, ghost)
    trace = Trace(point=search.point_of, width=k)
    trace.add(start[:k].copy(), start_point)
    st = Setup(
        params=params,
        rng=rng,
        goal=goal,
        search=search,
        trace=trace,
        warnings=[],
        centers=centers,
        inflated=radii + params.link_radius,
        robot=None,
        reach=control_reach(chain, k),
        origin=chain.shoulder,
        deadline=time.perf_counter() + settings.time_limit,
        time_limit=settings.time_limit,
    )
    reached = False
    why = _begin(st, start, goal_q, settings)
    if why is None:
        ok, why, extreme = walk(st)
        reached = ok
        if ok:
            ok, why = _finish(st, goal_q)
    else:
        ok, extreme = False, []
    details = Details(
        moved_joints=k,
        reached_point=reached,
        control_goal=tuple(float(x) for x in goal),
        field_balls=len(centers),
    )
    path = search.path(trace, start)
    if reached and ok and goal_q is not None and not np.array_equal(path[-1], goal_q):
        path = np.concatenate([path, goal_q[None]])
    return ArmPlan(path, ok, why, extreme, checker, time.perf_counter() - t0, details)


def _begin(st: Setup, start: Array, goal_q: Array | None, settings: ArmSettings) -> str | None:
    """The move of the joints off the lattice to their goal values (``wrist = "goal"``),
    a step of the trace where the lattice joints stay; the reason the plan fails (a
    colliding start, as OMPL's planners say, or a move that is not free), or None."""
    search, k = st.search, st.search.k
    if search.checker.colliding(start):
        return START_COLLIDES
    if settings.wrist != "goal" or goal_q is None or np.array_equal(start[k:], goal_q[k:]):
        return None
    q = start.copy()
    q[k:] = goal_q[k:]
    if not search.checker.free(start, q):
        return "the move of joints beyond the lattice to their goal values is not free"
    search.rest = goal_q[k:].copy()
    st.trace.add(start[:k].copy(), st.trace.points[-1])
    return None


def _finish(st: Setup, goal_q: Array | None) -> tuple[bool, str]:
    """The last move, to the goal configuration, from where the walk reached X_g0."""
    if goal_q is None:  # the paper's problem: the point is the goal
        return True, "reached the goal"
    q = st.search.full(st.trace.joints[-1])
    if np.array_equal(q, goal_q) or st.search.checker.free(q, goal_q):
        return True, "reached the goal configuration"
    return False, "reached X_g0, but the last move, to the goal configuration, is not free"
