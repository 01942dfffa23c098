"""Semantic checks of a scenario: joint limits, collisions and reach (Sec. 2.1, 3.2)."""

from __future__ import annotations

import numpy as np

from ..errors import ReproError
from ..planners.params import PlannerParams
from ..robot.ik import reach
from ..robot.model import PUMA560, Robot, within_limits
from ..world.analytic import AnalyticWorld
from .model import Scenario


def validate(
    scenario: Scenario,
    robot: Robot = PUMA560,
    params: PlannerParams | None = None,
    check_reach: bool = True,
) -> None:
    """Semantic checks: limits, collisions, reach; raises :class:`ReproError`.

    The reach check (inverse kinematics) does not depend on ``params``; re-validating a
    loaded scenario with new parameters may skip it with ``check_reach=False``."""
    src = scenario.source
    params = params or scenario.params()
    start = np.asarray(scenario.start)
    if np.any(start[3:] != 0.0):
        raise ReproError(
            f"{src}: 'start' wrist joints 4-6 must be 0 (Sec. 2.1 fixes them), got "
            f"{list(scenario.start[3:])}"
        )
    if not within_limits(start, robot):
        bad = int(np.argmax((start < robot.lower) | (start > robot.upper)))
        raise ReproError(
            f"{src}: 'start' joint {bad + 1} = {start[bad]:.4f} rad is outside its range "
            f"[{robot.lower[bad]:.4f}, {robot.upper[bad]:.4f}]"
        )
    world = AnalyticWorld(scenario.balls, params.link_radius, robot)
    if scenario.balls and world.in_collision(start):
        raise ReproError(
            f"{src}: 'start' puts the arm in collision "
            f"(clearance {float(world.clearance(start)):.4f} m with link radius "
            f"{params.link_radius} m)"
        )
    goal = np.asarray(scenario.goal)
    for i, ball in enumerate(scenario.balls):
        if np.linalg.norm(goal - ball.c) <= ball.radius + params.link_radius:
            kind = f"obstacles[{i}]" if i < len(scenario.obstacles) else "a ball made from boxes"
            raise ReproError(
                f"{src}: 'goal' lies inside {kind} (centre {list(ball.center)}, "
                f"radius {ball.radius} + link radius {params.link_radius})"
            )
    if not check_reach:
        return
    verdict = reach(goal, robot)
    if not verdict.reachable:
        raise ReproError(
            f"{src}: 'goal' {list(scenario.goal)} cannot be reached: {verdict.reason}; "
            "choose a goal the wrist centre can reach within Table 1's limits"
        )
