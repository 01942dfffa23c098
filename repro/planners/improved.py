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

The jump-out (Sec. 4.2.4) is BQGA's small displacement of the arm joints (executed as one
step, its motion checked densely) followed by a workspace RRT from the new end point whose
chosen node X_ggg directs the next action only.  ``extreme_points`` lists the step number
at which each repeat was detected (the BQGA move, when one is found, is that step; when no
feasible move exists only the RRT's direction is used).
"""

from __future__ import annotations

import time

import numpy as np

from ..kinematics import PUMA560, Robot, arm_points, within_limits
from ..obstacles import Ball
from ..params import PlannerParams
from .bqga import bqga_minimise
from .common import NeighbourSearch, PlanResult, finish, motion_free, setup
from .virtual_target import virtual_target

BQGA_MOTION_TRIES = 25
"""How many of BQGA's best solutions are tried, best first, for a collision-free motion."""


def invisible_obstacle(params: PlannerParams, robot: Robot = PUMA560) -> Ball:
    """Sec. 4.2.3 read as the arm's first joint: a ball at the base origin (frame 1)."""
    return Ball((0.0, 0.0, 0.0), params.invisible_factor * params.link_radius)


def jump_out(search: NeighbourSearch, T, Xg, params: PlannerParams, rng):
    """BQGA's small displacement from T: the best (lambda_1, lambda_2, lambda_3) in the box
    whose end is out of collision, minimising |F| there.  Returns new joints or None."""
    world, field_ = search.world, search.field
    lo = np.maximum(T - params.bqga_box, search.lower) - T
    hi = np.minimum(T + params.bqga_box, search.upper) - T

    def fitness(lam):
        q = T + lam
        fit = np.full(len(q), np.inf)
        ok = within_limits(q, search.robot)
        if not ok.any():
            return fit
        pts = arm_points(q[ok], search.robot)
        free = ~np.asarray(world.in_collision(q[ok], pts), dtype=bool).reshape(-1)
        if free.any():
            F = field_.forces(pts[free, 3], Xg)
            idx = np.flatnonzero(ok)[free]
            fit[idx] = np.sqrt((F * F).sum(axis=1))
        return fit

    res = bqga_minimise(
        fitness,
        lo,
        hi,
        params.bqga_population,
        params.bqga_generations,
        params.bqga_rotation,
        params.bqga_mutation,
        rng,
    )
    for lam, fit in zip(res.solutions[:BQGA_MOTION_TRIES], res.fitness, strict=False):
        if not np.isfinite(fit):
            break
        q = T + lam
        if motion_free(world, T, q, search.dense, search.arms):
            return q
    return None


def plan_improved(
    world,
    goal,
    start=(0.0,) * 6,
    params: PlannerParams | None = None,
    seed: int = 0,
    scenario: str = "",
    robot: Robot = PUMA560,
) -> PlanResult:
    """Plan with the improved method on ``world`` from ``start`` (rad) to ``goal`` (m)."""
    t0 = time.perf_counter()
    params = params or PlannerParams()
    st = setup(world, goal, start, params, seed, robot, invisible_obstacle(params, robot))
    rng, goal, search, trace, field_ = st.rng, st.goal, st.search, st.trace, st.search.field
    T = trace.joints[0].copy()
    extreme: list[int] = []
    x_ggg = None  # sg = 1 while set
    success, reason = False, ""
    while True:
        x = trace.points[-1]
        if np.linalg.norm(x - goal) <= params.goal_tolerance:
            success, reason = True, "reached the goal"
            break
        if trace.steps >= params.max_steps:
            reason = f"step budget of {params.max_steps} spent"
            break
        # step (3)
        if x_ggg is None:
            Xg = virtual_target(x, goal, field_, params, rng)
        else:
            Xg, x_ggg = x_ggg, None
        # steps (4)-(7)
        choice = search.best(T, x, Xg)
        if choice is None:
            reason = f"no valid candidate at step {trace.steps + 1}"
            break
        q_next, x_next = choice
        # step (8)
        if np.linalg.norm(x_next - goal) <= params.goal_tolerance:
            T = q_next
            trace.add(T, x_next)
            continue
        # step (9)
        if trace.repeats(x_next, params.repeat_tolerance):
            if len(extreme) >= params.max_jumpouts:
                reason = f"jump-out budget of {params.max_jumpouts} spent"
                break
            extreme.append(trace.steps + 1)
            q_jump = jump_out(search, T, Xg, params, rng)
            if q_jump is not None:
                T = q_jump
                trace.add(T)
            x_ggg = st.grow(trace.points[-1]).target
            continue
        T = q_next
        trace.add(T, x_next)
    result = finish(
        trace,
        success,
        reason,
        "improved",
        seed,
        world,
        scenario,
        goal,
        extreme,
        params,
        st.warnings,
    )
    result.timing["plan_s"] = time.perf_counter() - t0
    return result
