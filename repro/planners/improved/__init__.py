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
from ...robot.model import PUMA560, Robot
from ...world.base import World
from ..lattice_walk import Setup, plan_on_lattice
from ..params import PlannerParams
from ..problem import Problem
from ..result import PlanResult
from .invisible import invisible_obstacle
from .jump_out import jump_out
from .virtual_target import virtual_target

Array = npt.NDArray[np.float64]

Escape = Callable[[Setup, Array, Array, Array], tuple[Array, Array | None]]
"""What the walk does at an extreme point, after recording it: from joints T at end point
x, trapped while heading for X_g, move (adding every move to ``st.trace``) and return the
joints then reached with the next step's target (X_ggg, or None for a fresh X_gg)."""


def plan_improved(
    world: World, problem: Problem, params: PlannerParams, seed: int, robot: Robot = PUMA560
) -> PlanResult:
    """Plan with the improved method on ``world`` from ``problem.start`` (rad) to
    ``problem.goal`` (m); the planner's rng is ``default_rng(seed)``."""
    invisible = invisible_obstacle(params, robot, problem.start)
    return plan_on_lattice("improved", _walk, world, problem, params, seed, robot, invisible)


def _walk(st: Setup) -> tuple[bool, str, list[int]]:
    return walk(st, jump_escape)


def jump_escape(st: Setup, T: Array, Xg: Array, x: Array) -> tuple[Array, Array | None]:
    """The paper's :data:`Escape`, the jump-out of Sec. 4.2.4: BQGA's move (when one is
    found), executed, then the RRT's X_ggg as the next step's target."""
    jump = jump_out(st, T, Xg, x)
    if jump.q is not None:
        T = jump.q
        st.trace.add(T, jumpout=True)
    return T, jump.target


def walk(st: Setup, escape: Escape) -> tuple[bool, str, list[int]]:
    """The loop of Fig. 1, steps (3)-(9), with ``escape`` at each extreme point (the
    paper's: :func:`jump_escape`); returns (success, reason, extreme-point steps)."""
    params, goal, search, trace = st.params, st.goal, st.search, st.trace
    T = trace.joints[0].copy()
    extreme: list[int] = []
    x_ggg = None  # sg = 1 while set
    vt = params.virtual_target
    while True:
        x = trace.points[-1]
        if distance(x, goal) <= params.goal_tolerance:
            return True, "reached the goal", extreme
        if trace.steps >= params.max_steps:
            return False, f"step budget of {params.max_steps} spent", extreme
        # step (3)
        if x_ggg is None:
            Xg = virtual_target(x, goal, search.field, params, st.rng) if vt else goal
        else:
            Xg, x_ggg = x_ggg, None
        # steps (4)-(7)
        choice = search.best(T, x, Xg)
        if choice is None:
            return False, f"no valid candidate at step {trace.steps + 1}", extreme
        q_next, x_next = choice
        # step (8): the goal's vicinity ends the plan at the next pass
        # step (9): a repeated end position is an extreme point
        if distance(x_next, goal) > params.goal_tolerance and trace.repeats(
            x_next, params.repeat_tolerance, params.repeat_window
        ):
            if len(extreme) >= params.max_jumpouts:
                return False, f"jump-out budget of {params.max_jumpouts} spent", extreme
            extreme.append(trace.steps + 1)
            if params.record_repeat:  # the repeat as a step where the arm stays (Table 4)
                trace.add(T, x, jumpout=True)
            T, x_ggg = escape(st, T, Xg, x)
            continue
        T = q_next
        trace.add(T, x_next)
