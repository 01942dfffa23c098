"""The walk on the lambda-lattice that the improved planner and the baseline share.

:func:`setup` builds the pieces both start from: the field, the neighbour search of
Sec. 4.3 steps (4)-(7) with its checker, the trace holding the start and the goal warnings
of Sec. 4.2.2.  :func:`plan_on_lattice` runs such a planner's walk and, with ``goal_snap``,
ends a successful plan on the goal itself (:func:`snap_to_goal`, Table 4's last row).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..robot.ik import solutions
from ..robot.model import Robot
from ..world.base import World
from ..world.obstacles import Ball, ball_arrays
from .field import Field, goal_warnings
from .neighbours import NeighbourSearch
from .params import PlannerParams
from .problem import Problem
from .result import PlanResult, finish
from .trace import Trace

Array = npt.NDArray[np.float64]


@dataclass
class Setup:
    """What both planners start from: parameters, rng, goal, the neighbour search, the
    trace holding the start, the goal warnings, and the balls as arrays (centres and radii
    inflated by the link radius) for the workspace RRT."""

    params: PlannerParams
    rng: np.random.Generator
    goal: Array
    search: NeighbourSearch
    trace: Trace
    warnings: list[str]
    centers: Array
    inflated: Array
    robot: Robot


def setup(
    world: World,
    problem: Problem,
    params: PlannerParams,
    seed: int,
    robot: Robot,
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
    robot: Robot,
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
    motion from T is provably free.  Returns what happened, for ``PlanResult.goal_snap``."""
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
