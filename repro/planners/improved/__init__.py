"""The paper's improved planner, Sec. 4.2-4.3 (flow chart of Fig. 1).

From T0, each step (3) takes the target X_g: the dynamic virtual target X_gg of Sec. 4.2.1,
or, for exactly one step after a jump-out (sg = 1), the RRT node X_ggg; (4)-(7) ranks the
27 neighbouring joint combinations by the resultant force (Sec. 4.1) at their end points;
(8) stops when the end is within the goal tolerance of X_g0; (9) calls the extreme-point
jump-out of Sec. 4.2.4 when the chosen end position repeats one passed before, else moves.

The repulsion includes the invisible obstacle of Sec. 4.2.3: a ball of radius
``invisible_factor`` x the link radius at the arm's first joint (the base at the shoulder),
which takes part in every repulsion and in no collision check.  Balls' influence distances
are rho0_i = b r_i (Sec. 4.2.2).

This package is exactly Sec. 4.2, one room per mechanism: :mod:`.virtual_target`
(Sec. 4.2.1), :mod:`.invisible` (Sec. 4.2.3) and :mod:`.jump_out` (Sec. 4.2.4, with
:mod:`.bqga`); what it shares with the baseline lives beside it in :mod:`repro.planners`:
the lattice walk (:mod:`~repro.planners.lattice_walk`), the neighbour search of steps
(4)-(7) (:mod:`~repro.planners.neighbours`) and the workspace RRT
(:mod:`~repro.planners.rrt`).  The jump-out is BQGA's small displacement of the arm
joints (executed as one step, its motion validated) followed by a workspace RRT from the new
end point whose chosen node X_ggg directs the next action only.  ``extreme_points`` lists
the step number at which each repeat was detected (the BQGA move, when one is found, is that
step; when no feasible move exists only the RRT's direction is used).  With
``record_repeat`` the repeat itself is recorded first, as a step where the arm stays (Table
4's rows 20-21 and 24-25), and that is the step ``extreme_points`` names; the BQGA move is
the step after it.  The BQGA moves and recorded repeats are the result's ``jumpout_moves``.

The loop (:func:`walk`) takes what it does at an extreme point as a hook (:data:`Escape`):
the paper's jump-out (:func:`jump_escape`) here, and in :mod:`repro.planners.complete` the
same jump-out until it fails to escape, then a complete joint-space search.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from ...kernels.geometry import distance
from ...kernels.walk import BUDGET, EXTREME, FULL, NO_CANDIDATE, REACHED, WalkParams, walk_steps
from ...robot.chain import Chain
from ...robot.model import PUMA560
from ...world.base import World
from ..lattice_walk import Setup, plan_on_lattice
from ..params import PlannerParams
from ..problem import Problem
from ..result import PlanResult
from .invisible import invisible_obstacle
from .jump_out import jump_out
from .virtual_target import virtual_target

Array = npt.NDArray[np.float64]

Escape = Callable[[Setup, Array, Array, Array], tuple[Array, Array | None] | None]
"""What the walk does at an extreme point, after recording it: from joints T at end point
x, trapped while heading for X_g, move (adding every move to ``st.trace``) and return the
joints then reached with the next step's target (X_ggg, or None for a fresh X_gg); or
return None to end the walk there, trapped (:data:`TRAPPED`)."""
TRAPPED = "trapped: the jump-out failed to escape"
"""The reason of a walk its :data:`Escape` ended at an extreme point."""


def plan_improved(
    world: World, problem: Problem, params: PlannerParams, seed: int, robot: Chain = PUMA560
) -> PlanResult:
    """Plan with the improved method on ``world`` from ``problem.start`` (rad) to
    ``problem.goal`` (m); the planner's rng is ``default_rng(seed)``."""
    invisible = invisible_obstacle(params, robot, problem.start)
    return plan_on_lattice(
        "improved", improved_walk, world, problem, params, seed, robot, invisible
    )


def improved_walk(st: Setup) -> tuple[bool, str, list[int]]:
    """The improved planner's walk on any arm: :func:`walk` with the paper's jump-out."""
    return walk(st, jump_escape)


def jump_escape(st: Setup, T: Array, Xg: Array, x: Array) -> tuple[Array, Array | None]:
    """The paper's :data:`Escape`, the jump-out of Sec. 4.2.4: BQGA's move (when one is
    found), executed, then the RRT's X_ggg as the next step's target."""
    jump = jump_out(st, T, Xg, x)
    if jump.q is not None:
        T = jump.q
        st.trace.add(T, jump.x, jumpout=True)
    return T, jump.target


FUSED_WALK = True
"""Whether the walk runs its steps compiled from event to event
(:func:`repro.kernels.walk.walk_steps`) where the checker has the world's compiled balls
(False, or on PyBullet: one step at a time in Python, :func:`step_once`, the reference; the
tests compare the two plan for plan)."""

Steps = Callable[[Setup, Array, Array | None], tuple[int, Array, Array | None]]
"""Steps (3)-(9) from joints T until an event: given the setup, T and X_ggg for the first
step (None: a fresh X_gg), add every move to ``st.trace`` and return (the event, one of
:mod:`repro.kernels.walk`'s codes other than FULL, the joints then reached, the last
step's target)."""


def walk(st: Setup, escape: Escape) -> tuple[bool, str, list[int]]:
    """The loop of Fig. 1, steps (3)-(9), with ``escape`` at each extreme point (the
    paper's: :func:`jump_escape`); returns (success, reason, extreme-point steps)."""
    params, trace = st.params, st.trace
    steps: Steps = step_once
    if FUSED_WALK and st.search.fused:
        steps = CompiledSteps(st)
    T = trace.joints[-1].copy()
    extreme: list[int] = []
    x_ggg = None  # sg = 1 while set
    while True:
        event, T, Xg = steps(st, T, x_ggg)
        x_ggg = None
        if event == REACHED:
            return True, "reached the goal", extreme
        if event == BUDGET:
            return False, f"step budget of {params.max_steps} spent", extreme
        if event == NO_CANDIDATE:
            return False, f"no valid candidate at step {trace.steps + 1}", extreme
        if event == OUT_OF_TIME:
            return False, st.timed_out(), extreme
        if event == EXTREME:  # step (9): a repeated end position is an extreme point
            if len(extreme) >= params.max_jumpouts:
                return False, f"jump-out budget of {params.max_jumpouts} spent", extreme
            extreme.append(trace.steps + 1)
            x = trace.points[-1]
            if params.record_repeat:  # the repeat as a step where the arm stays (Table 4)
                trace.add(T, x, jumpout=True)
            escaped = escape(st, T, Xg, x)
            if escaped is None:
                return False, TRAPPED, extreme
            T, x_ggg = escaped


MOVED = -1
"""The event of :func:`step_once` when it made its step."""
OUT_OF_TIME = -2
"""The event of :func:`step_once` when the set-up's wall-clock guard is spent (another
arm's plans; never on the PUMA560)."""


def step_once(st: Setup, T: Array, x_ggg: Array | None) -> tuple[int, Array, Array | None]:
    """One pass of the loop of Fig. 1 (the :data:`Steps` of the reference): the event, or
    :data:`MOVED` with the step made."""
    params, goal, search, trace = st.params, st.goal, st.search, st.trace
    x = trace.points[-1]
    if distance(x, goal) <= params.goal_tolerance:
        return REACHED, T, None
    if trace.steps >= params.max_steps:
        return BUDGET, T, None
    if st.out_of_time():
        return OUT_OF_TIME, T, None
    # step (3)
    if x_ggg is None:
        vt = params.virtual_target
        Xg = virtual_target(x, goal, search.field, params, st.rng) if vt else goal
    else:
        Xg = x_ggg
    # steps (4)-(7)
    choice = search.best(T, x, Xg)
    if choice is None:
        return NO_CANDIDATE, T, Xg
    q_next, x_next = choice
    # step (8): the goal's vicinity ends the plan at the next pass
    # step (9): a repeated end position is an extreme point
    if distance(x_next, goal) > params.goal_tolerance and trace.repeats(
        x_next, params.repeat_tolerance, params.repeat_window
    ):
        return EXTREME, T, Xg
    trace.add(q_next, x_next)
    return MOVED, q_next, Xg


def walk_params(params: PlannerParams) -> WalkParams:
    """The compiled walk's settings from the planner's parameters."""
    return WalkParams(
        float(params.goal_tolerance),
        float(params.repeat_tolerance),
        int(params.max_steps),
        int(params.repeat_window),
        bool(params.virtual_target),
        float(params.vt_range_min),
        float(params.vt_range_max),
        float(params.vt_threshold),
        float(params.vt_point_step),
        float(max(params.vt_threshold, params.vt_range_max) + params.vt_point_step),
        int(params.vt_max_points),
    )


class CompiledSteps:
    """The :data:`Steps` of :func:`repro.kernels.walk.walk_steps`: every step up to the
    next event in one call.  With :attr:`reserve` the trace's buffers are first made to
    hold the step budget, else they grow when a call ends FULL."""

    reserve = True

    def __init__(self, st: Setup) -> None:
        lattice = st.search.lattice()
        assert lattice is not None, "the compiled walk needs the world's compiled balls"
        self.lattice = lattice
        self.wp = walk_params(st.params)
        self.pts = np.empty((27, 4, 3))
        self.Xg = np.empty(3)
        rows = st.params.max_steps + 2  # the walk's own steps fit: no call ends FULL
        if self.reserve and len(st.trace.buffers()[0]) < rows:
            st.trace.grow(rows)

    def __call__(self, st: Setup, T: Array, x_ggg: Array | None) -> tuple[int, Array, Array]:
        trace = st.trace
        pending = x_ggg is not None
        first = x_ggg if pending else st.goal
        while True:
            q, pts = trace.buffers()
            event, n, T, pending = walk_steps(
                T,
                np.asarray(first, dtype=float),
                pending,
                st.goal,
                q,
                pts,
                len(trace.joints),
                self.lattice,
                self.wp,
                st.rng,
                self.pts,
                self.Xg,
                st.search.checker.counts,
            )
            trace.filled(n)
            if event != FULL:
                return event, T, self.Xg.copy()
            trace.grow()
