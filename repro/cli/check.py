"""``repro check``: validate a scenario and print what it holds."""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..robot.kinematics import reach_shell, wrist_centre
from ..scenarios.load import load_scenario
from ..scenarios.model import Scenario
from ..world.analytic import AnalyticWorld
from ..world.collision import segment_closest
from ..world.obstacles import box_to_balls
from .commands import HELP


def register(sub) -> None:
    p = sub.add_parser(
        "check",
        help=HELP["check"],
        description="Load and validate a scenario (TOML file or built-in name) and print its "
        "balls (including those made from boxes by Sec. 3.1), the start wrist-centre position, "
        "the goal, the arm's reach shell (the least and greatest distance of the wrist centre "
        "from the shoulder), their distance, each ball's distance from the straight "
        "start-goal segment and the start's clearance.  Exit 0 when valid, 2 otherwise; a "
        "start or goal in collision names the ball and the link.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="TOML file or built-in scenario name")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    print(summary(load_scenario(args.scenario)))
    return 0


def _fmt(v) -> str:
    return "(" + ", ".join(f"{x:+.4f}" for x in v) + ")"


def _from_base(x: np.ndarray) -> str:
    return f"{np.linalg.norm(x):.4f} m from the shoulder"


def _line_distances(scenario: Scenario, x0: np.ndarray, goal: np.ndarray, link_radius: float):
    """Each ball's distance from the straight start-goal segment of the wrist centre: where
    the straight path would pass, and how deep a ball blocks it."""
    if not scenario.balls:
        return []
    centers = np.array([b.center for b in scenario.balls])
    dist, where = segment_closest(x0, goal, centers)
    what = "each ball from the straight start-goal segment (gap: to its surface, less the"
    out = [f"  {what} link radius {link_radius} m)"]
    for i, ball in enumerate(scenario.balls):
        gap = dist[i] - ball.radius - link_radius
        note = ": blocks the straight path" if gap <= 0 else ""
        out.append(
            f"    {scenario.ball_name(i):<22} centre {dist[i]:.4f} m away, at {where[i]:.2f} of "
            f"the way; gap {gap:+.4f} m{note}"
        )
    return out


def summary(scenario: Scenario) -> str:
    """A human-readable summary of a validated scenario."""
    params = scenario.params()
    world = AnalyticWorld(scenario.balls, params.link_radius)
    x0 = wrist_centre(np.asarray(scenario.start))
    goal = np.asarray(scenario.goal)
    lines = [f"scenario {scenario.name}  ({scenario.source})"]
    lines.append(f"  balls: {len(scenario.balls)}")
    for i, b in enumerate(scenario.obstacles):
        lines.append(f"    [{i}] centre {_fmt(b.center)} m, radius {b.radius:.4f} m")
    for j, box in enumerate(scenario.boxes):
        made = box_to_balls(box)
        lines.append(
            f"    box[{j}] centre {_fmt(box.center)} size {_fmt(box.size)} -> {len(made)} ball(s)"
        )
        for b in made:
            lines.append(f"        centre {_fmt(b.center)} m, radius {b.radius:.4f} m")
    lines.append(f"  start joints   {_fmt(scenario.start)} rad")
    lines.append(f"  start X0       {_fmt(x0)} m (wrist centre), {_from_base(x0)}")
    lines.append(f"  goal  Xg0      {_fmt(goal)} m, {_from_base(goal)}")
    lo, hi = reach_shell()
    lines.append(
        f"  reach shell    {lo:.4f} m to {hi:.4f} m from the shoulder (the wrist centre over "
        "joint 3's range)"
    )
    lines.append(f"  start-goal     {np.linalg.norm(goal - x0):.4f} m")
    lines += _line_distances(scenario, x0, goal, params.link_radius)
    clear = float(world.clearance(np.asarray(scenario.start)))
    clear_txt = "no obstacles" if math.isinf(clear) else f"{clear:.4f} m"
    lines.append(f"  start clearance {clear_txt} (link radius {params.link_radius} m)")
    if scenario.planner:
        over = ", ".join(f"{k}={v}" for k, v in scenario.planner.items())
        lines.append(f"  planner overrides: {over}")
    return "\n".join(lines)
