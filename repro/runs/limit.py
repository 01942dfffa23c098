"""One plan in a child process of its own, stopped at a time limit.

A plug-in planner is code this package cannot vouch for: it may loop for ever, call
``os._exit`` or crash the interpreter.  :func:`run_limited` forks, plans in the child and
reads its :class:`~repro.planners.result.PlanResult` back through a pipe; a child still
planning at the limit is killed and the plan is a failure with reason "time limit", and a
child that ends without a result is a failure naming how it ended.  Either way the run of
many plans goes on.  The child dies with its parent (``PR_SET_PDEATHSIG``), so killing a
run leaves no orphan planning.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..child import in_child
from ..planners.motion import Checker
from ..planners.params import PlannerParams
from ..planners.registry import PLANNERS
from ..planners.result import PlanResult, min_clearance
from ..robot.kinematics import wrist_centre
from ..scenarios.model import Scenario
from ..world import open_world

PLUGIN_TIME_LIMIT = 60.0
"""Seconds a plug-in's plan may take when no ``--time-limit`` is given."""


def effective_limit(planner: str, time_limit: float) -> float:
    """The time limit a plan of ``planner`` runs under, s, when ``time_limit`` is asked
    (0: none for a built-in planner, bounded by its own budgets; :data:`PLUGIN_TIME_LIMIT`
    for a plug-in)."""
    return time_limit or (0.0 if planner in PLANNERS else PLUGIN_TIME_LIMIT)


def failed_result(
    scenario: Scenario, planner: str, seed: int, backend: str, params: PlannerParams, why: str
) -> PlanResult:
    """A plan that failed before it could say anything: the start alone, ``why`` its
    reason, its clearance the start's (on the analytic world of the scenario's balls)."""
    q = np.zeros((1, 6))
    q[0, : len(scenario.start)] = scenario.start
    end = wrist_centre(q[:, :3])
    result = PlanResult(
        success=False,
        reason=why,
        planner=planner,
        seed=seed,
        backend=backend,
        scenario=scenario.name,
        joints=q,
        end_points=end,
        extreme_points=[],
        params=params,
        final_distance=float(np.linalg.norm(end[-1] - np.asarray(scenario.goal, dtype=float))),
    )
    with open_world("analytic", scenario.balls, params.link_radius) as world:
        result.min_clearance = min_clearance(q, Checker(world))
    return result


def run_limited(plan: Callable[[], Any], limit: float, fail: Callable[[str], PlanResult]) -> Any:
    """``plan()`` in a child process of its own (:func:`repro.child.in_child`), what it
    returned read back; ``fail(reason)`` when the child is still planning after ``limit``
    seconds (it is killed) or ends without a result."""
    outcome = in_child(plan, limit)
    if outcome.returned:
        return outcome.value
    if outcome.timed_out:
        return fail(f"time limit of {limit:g} s reached (the plan was stopped)")
    return fail(f"the planner's process {outcome.why} before returning a plan")
