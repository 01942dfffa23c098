"""The improved planner's walk of Sec. 4.3 (Fig. 1 steps (3)-(9)), compiled: the steps
between two extreme points in one call.

Each step is the one :func:`repro.planners.improved.walk` takes in Python, in the same
order and with the same kernels: step (3)'s target (the RRT's X_ggg once after a jump-out,
else the dynamic virtual target X_gg of Sec. 4.2.1 with its draw from the planner's own
``numpy.random.Generator``, or the goal); steps (4)-(7)'s ranked neighbours
(:func:`~.step.compiled_step`); the first whose motion is provably free, its ends'
clearances from the checker's memo (:func:`~.checks.motion_memo`); step (8)'s goal test
and step (9)'s repeat test.  The walk returns to Python at every event Python handles: the
goal reached, the step budget spent, no valid candidate, an extreme point (the jump-out of
Sec. 4.2.4 runs in Python), or a full trace buffer.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .checks import motion_memo
from .field import path_point
from .geometry import any_within, distance
from .jit import kernel
from .motion import FREE
from .step import compiled_step

REACHED, BUDGET, NO_CANDIDATE, EXTREME, FULL = 0, 1, 2, 3, 4
"""Why :func:`walk_steps` returned: the goal's tolerance reached (step 8), the step budget
spent, no valid candidate, an extreme point (step 9: the chosen end repeats one passed), or
the trace's buffers full (the caller grows them and calls again)."""

CURRENT = 13
"""The index of the current configuration among the 27 neighbours (offset (0, 0, 0))."""


class WalkParams(NamedTuple):
    """The walk's settings (:class:`repro.planners.params.PlannerParams`): the goal
    tolerance and the repeat tolerance, m, the step budget, the repeat window (0: every
    position passed), and the virtual target's: on or off, the arc-length range of its
    draw and the threshold, m, the point path's step and length limit, m, and its point
    budget."""

    goal_tolerance: float
    repeat_tolerance: float
    max_steps: int
    repeat_window: int
    virtual_target: bool
    vt_range_min: float
    vt_range_max: float
    vt_threshold: float
    vt_point_step: float
    vt_limit: float
    vt_max_points: int


class Lattice(NamedTuple):
    """What a step needs of the world and the field: the :class:`~.step.Neighbours`, the
    :class:`~.geometry.Arm`, the world's compiled :class:`~.geometry.Balls`, the checker's
    :class:`~.checks.Geometry` and :class:`~.checks.Memo`, the
    :class:`~.field.FieldArrays` and the selection :class:`~.step.Rule`."""

    nb: tuple
    arm: tuple
    balls: tuple
    geo: tuple
    memo: tuple
    field: tuple
    rule: tuple


@kernel
def target(x, goal, f, wp, rng):
    """Step (3)'s X_gg of Sec. 4.2.1 for the end point x: the draw first (as
    :func:`repro.planners.improved.virtual_target.virtual_target` draws it), then the
    point path and its point at the drawn arc length; the goal when the path reaches it
    within the threshold or before the drawn length."""
    s = rng.uniform(wp.vt_range_min, wp.vt_range_max)
    reached, length, point = path_point(
        x, goal, f, wp.vt_point_step, wp.vt_limit, wp.vt_max_points, s
    )
    if reached and (length <= wp.vt_threshold or s >= length):
        return goal.copy()
    return point


@kernel
def walk_steps(T, first, pending, goal, joints, points, n, lat, wp, rng, pts, Xg, counts):
    """Walk from joints T (3,) at row n - 1 of the trace ``joints`` / ``points`` (rows, 3)
    until an event, appending each step's joints and end point.  With ``pending``, the
    first step heads for ``first`` (3,), the RRT's X_ggg after a jump-out (sg = 1); else
    every step draws its X_gg (Sec. 4.2.1, with ``wp.virtual_target``) or heads for the
    goal.  The last step's target is left in ``Xg`` (3,), the neighbours' arm points in
    ``pts`` (27, 4, 3); ``lat`` is the :class:`Lattice`, ``wp`` the :class:`WalkParams`,
    ``rng`` the planner's generator and ``counts`` the checker's counters.

    Returns (event code, rows now filled, the current joints, whether ``first`` is still
    unused)."""
    T = T.copy()
    offsets = lat.nb.offsets
    tol2 = wp.repeat_tolerance * wp.repeat_tolerance
    q = np.empty(3)
    while True:
        x = points[n - 1]
        if distance(x, goal) <= wp.goal_tolerance:
            return REACHED, n, T, pending
        if n - 1 >= wp.max_steps:
            return BUDGET, n, T, pending
        if n >= joints.shape[0]:
            return FULL, n, T, pending
        if pending:  # step (3): sg = 1, the RRT's node
            Xg[:] = first
            pending = False
        elif wp.virtual_target:
            Xg[:] = target(x, goal, lat.field, wp, rng)
        else:
            Xg[:] = goal
        order = compiled_step(
            T, lat.nb, lat.arm, lat.balls, lat.field, Xg, x, lat.rule, pts, counts
        )
        chosen = -1
        for i in order:
            for k in range(3):
                q[k] = T[k] + offsets[i, k]
            if i == CURRENT:
                chosen = i
                break
            a, b = pts[CURRENT], pts[i]
            if motion_memo(T, q, a, b, True, True, lat.memo, lat.geo, counts) == FREE:
                chosen = i
                break
        if chosen < 0:
            return NO_CANDIDATE, n, T, pending
        x_next = pts[chosen, 3]
        first_row = 0
        if wp.repeat_window > 0:
            first_row = max(0, n - wp.repeat_window)
        if distance(x_next, goal) > wp.goal_tolerance and any_within(
            points[first_row:], n - first_row, x_next, tol2
        ):
            return EXTREME, n, T, pending
        T[:] = q
        joints[n] = q
        points[n] = x_next
        n += 1
