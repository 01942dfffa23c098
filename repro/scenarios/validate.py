"""Semantic checks of a scenario: joint limits, collisions and reach (Sec. 2.1, 3.2)."""

from __future__ import annotations

import numpy as np

from ..errors import ReproError
from ..planners.params import PlannerParams
from ..robot.chain import Chain
from ..robot.ik import reach
from ..robot.model import PUMA560, within_limits
from ..world.analytic import AnalyticWorld
from ..world.collision import LINK_NAMES, closest_pair
from ..world.obstacles import Ball
from .model import Scenario

MAX_BALLS = 10_000
"""The most obstacle balls a scenario may have, its boxes' balls included (each collision
check is linear in them; a long thin box alone can cover 65,536)."""
CONTACT = 1e-6
"""A start whose arm is closer than this to a ball (m) touches it: the exact motion
validation cannot prove a move from there free (its halvings stop at 1e-9 rad)."""


def _ball(ball: Ball) -> str:
    centre = ", ".join(f"{x:.4f}" for x in ball.center)
    return f"centre ({centre}) m, radius {ball.radius:.4f} m"


def validate(
    scenario: Scenario,
    robot: Chain = PUMA560,
    params: PlannerParams | None = None,
    check_reach: bool = True,
) -> None:
    """Semantic checks: limits, collisions, reach; raises :class:`ReproError`.

    The reach check (inverse kinematics) does not depend on ``params``; re-validating a
    loaded scenario with new parameters may skip it with ``check_reach=False``."""
    src = scenario.source
    n = len(scenario.obstacles) + sum(len(b) for b in scenario._per_box)
    if n > MAX_BALLS:
        boxed = n - len(scenario.obstacles)
        if boxed:
            why = (
                f"{len(scenario.obstacles):,} balls and {boxed:,} that its boxes cover by "
                "Sec. 3.1; use fewer balls or boxes, or less elongated boxes"
            )
        else:
            why = "give fewer balls"
        raise ReproError(f"{src}: {n:,} obstacle balls, more than {MAX_BALLS:,}: {why}")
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
            f"{src}: 'start' joint {bad + 1} = {start[bad]:.10g} rad is outside its range "
            f"[{robot.lower[bad]:.10g}, {robot.upper[bad]:.10g}]"
        )
    world = AnalyticWorld(scenario.balls, params.link_radius, robot)
    if scenario.balls and world.in_collision(start):
        link, i, clear = closest_pair(
            world.link_points(start), world.centers, world.radii, params.link_radius
        )
        ball = scenario.balls[i]
        raise ReproError(
            f"{src}: 'start' puts the arm in collision: its {LINK_NAMES[link]} enters "
            f"{scenario.ball_name(i)} ({_ball(ball)}), "
            f"clearance {clear:.4f} m with link radius {params.link_radius} m; move the "
            "start or that ball"
        )
    if scenario.balls:
        link, i, clear = closest_pair(
            world.link_points(start), world.centers, world.radii, params.link_radius
        )
        if clear < CONTACT:
            raise ReproError(
                f"{src}: 'start' puts the arm in contact with {scenario.ball_name(i)} "
                f"({_ball(scenario.balls[i])}): its {LINK_NAMES[link]} is {clear:.3g} m from "
                f"it, less than {CONTACT:g} m, so no motion from the start can be proved "
                "free; move the start or that ball"
            )
    goal = np.asarray(scenario.goal)
    for i, ball in enumerate(scenario.balls):
        clear = float(np.linalg.norm(goal - ball.c)) - ball.radius - params.link_radius
        if clear <= 0.0:
            raise ReproError(
                f"{src}: 'goal' lies inside {scenario.ball_name(i)} ({_ball(ball)}, plus the "
                f"link radius {params.link_radius} m): the wrist centre, the forearm's end, "
                f"would have clearance {clear:.4f} m; move the goal or that ball"
            )
    if not check_reach:
        return
    verdict = reach(goal, robot)
    if not verdict.reachable:
        raise ReproError(
            f"{src}: 'goal' {list(scenario.goal)} cannot be reached: {verdict.reason}; "
            "choose a goal the wrist centre can reach within Table 1's limits"
        )
