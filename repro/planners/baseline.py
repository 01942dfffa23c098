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

import numpy as np

from ..kernels.geometry import distance
from ..robot.chain import Chain
from ..robot.model import PUMA560
from ..world.base import World
from .lattice_walk import Setup, plan_on_lattice
from .params import PlannerParams
from .problem import Problem
from .result import PlanResult
from .rrt import Tree, workspace_tree


def baseline_target(tree: Tree, rng: np.random.Generator) -> np.ndarray:
    """The commonly used method's virtual target "near the end" (Sec. 5.3, ref. 16): a
    random node of the tree grown from the end (the root itself only when nothing grew)."""
    if len(tree.nodes) == 1:
        return tree.nodes[0]
    return tree.nodes[int(rng.integers(1, len(tree.nodes)))]


def plan_baseline(
    world: World, problem: Problem, params: PlannerParams, seed: int, robot: Chain = PUMA560
) -> PlanResult:
    """Plan with the commonly used APF+RRT method on ``world``."""
    return plan_on_lattice("baseline", baseline_walk, world, problem, params, seed, robot, None)


def baseline_walk(st: Setup) -> tuple[bool, str, list[int]]:
    """Head for the goal, or for the current RRT virtual target, on any arm; returns
    (success, reason, trap steps)."""
    params, goal, search, trace = st.params, st.goal, st.search, st.trace
    T = trace.joints[-1].copy()
    traps: list[int] = []
    x_vt, vt_steps = None, 0
    while True:
        x = trace.points[-1]
        if distance(x, goal) <= params.goal_tolerance:
            return True, "reached the goal", traps
        if trace.steps >= params.max_steps:
            return False, f"step budget of {params.max_steps} spent", traps
        if st.out_of_time():
            return False, st.timed_out(), traps
        if x_vt is not None and (distance(x, x_vt) <= params.baseline_vt_tolerance):
            x_vt = None  # virtual target reached: head for the goal again
        Xg = goal if x_vt is None else x_vt
        choice = search.best(T, x, Xg)
        if choice is None:
            return False, f"no valid candidate at step {trace.steps + 1}", traps
        q_next, x_next = choice
        stuck = trace.repeats(x_next, params.repeat_tolerance, params.repeat_window) and not (
            distance(x_next, goal) <= params.goal_tolerance
        )
        overdue = x_vt is not None and vt_steps >= params.baseline_vt_steps
        if stuck or overdue:
            if len(traps) >= params.max_jumpouts:
                return False, f"trap budget of {params.max_jumpouts} spent", traps
            traps.append(trace.steps + 1)
            x_vt, vt_steps = baseline_target(workspace_tree(st, x), st.rng), 0
            continue
        T = q_next
        trace.add(T, x_next)
        if x_vt is not None:
            vt_steps += 1
