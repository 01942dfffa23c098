"""The commonly used method, Sec. 5.3 (refs. 15, 16): APF with an RRT virtual target.

The same potential field and neighbour search as the improved planner, towards the fixed
goal X_g0, with no dynamic virtual target and no invisible obstacle.  When the arm is
trapped (the chosen end position repeats one passed before), a workspace RRT from the end
builds a virtual target (a random node of the tree), which the arm must reach (within
``baseline_vt_tolerance``) before it heads for the goal again.  A virtual target not
reached within ``baseline_vt_steps`` steps, or a new trap on the way to it, counts as
another trap and gets a new tree.
"""

from __future__ import annotations

import time

import numpy as np

from ..kinematics import PUMA560, Robot
from ..params import PlannerParams
from .common import PlanResult, finish, setup


def baseline_target(tree, rng: np.random.Generator) -> np.ndarray:
    """The commonly used method's virtual target "near the end" (Sec. 5.3, ref. 16): a
    random node of the tree grown from the end (the root itself only when nothing grew)."""
    if len(tree.nodes) == 1:
        return tree.nodes[0]
    return tree.nodes[int(rng.integers(1, len(tree.nodes)))]


def plan_baseline(
    world,
    goal,
    start=(0.0,) * 6,
    params: PlannerParams | None = None,
    seed: int = 0,
    scenario: str = "",
    robot: Robot = PUMA560,
) -> PlanResult:
    """Plan with the commonly used APF+RRT method on ``world``."""
    t0 = time.perf_counter()
    params = params or PlannerParams()
    st = setup(world, goal, start, params, seed, robot, invisible=None)
    rng, goal, search, trace = st.rng, st.goal, st.search, st.trace
    T = trace.joints[0].copy()
    traps: list[int] = []
    x_vt, vt_steps = None, 0
    success, reason = False, ""
    while True:
        x = trace.points[-1]
        if np.linalg.norm(x - goal) <= params.goal_tolerance:
            success, reason = True, "reached the goal"
            break
        if trace.steps >= params.max_steps:
            reason = f"step budget of {params.max_steps} spent"
            break
        if x_vt is not None and (np.linalg.norm(x - x_vt) <= params.baseline_vt_tolerance):
            x_vt = None  # virtual target reached: head for the goal again
        Xg = goal if x_vt is None else x_vt
        choice = search.best(T, x, Xg)
        if choice is None:
            reason = f"no valid candidate at step {trace.steps + 1}"
            break
        q_next, x_next = choice
        stuck = trace.repeats(x_next, params.repeat_tolerance) and not (
            np.linalg.norm(x_next - goal) <= params.goal_tolerance
        )
        overdue = x_vt is not None and vt_steps >= params.baseline_vt_steps
        if stuck or overdue:
            if len(traps) >= params.max_jumpouts:
                reason = f"trap budget of {params.max_jumpouts} spent"
                break
            traps.append(trace.steps + 1)
            x_vt, vt_steps = baseline_target(st.grow(x), rng), 0
            continue
        T = q_next
        trace.add(T, x_next)
        if x_vt is not None:
            vt_steps += 1
    result = finish(
        trace,
        success,
        reason,
        "baseline",
        seed,
        world,
        scenario,
        goal,
        traps,
        params,
        st.warnings,
    )
    result.timing["plan_s"] = time.perf_counter() - t0
    return result
