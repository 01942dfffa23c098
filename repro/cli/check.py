"""``repro check``: validate a scenario and print what it holds."""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..atomic import shown
from ..errors import ReproError
from ..planners.neighbours import control_reach
from ..robot.kinematics import reach_shell, wrist_centre
from ..runs.task import Task
from ..scenarios.load import load_scenario
from ..scenarios.model import Scenario
from ..scenarios.spec import is_other_arm, read_spec
from ..world.analytic import AnalyticWorld
from ..world.collision import segment_closest
from ..world.obstacles import box_to_balls
from .args import add_arm_options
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
        "start or goal in collision names the ball and the link.  Another arm's scenario "
        "(or --robot ARM): the arm, its lattice's joints and reach, the exact obstacles, "
        "the start and goal with their clearances.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="TOML file or built-in scenario name")
    add_arm_options(p, wrist=None)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    text = read_spec(args.scenario)
    if is_other_arm(text, args.robot or ""):
        task = Task.make(
            args.scenario,
            "improved",
            text=text,
            robot=args.robot or "",
            moved_joints=args.moved_joints,
        )
        lines, collides = arm_summary(task)
        print(lines)
        if collides:
            raise ReproError(f"{shown(args.scenario)}: {collides}")
        return 0
    if args.moved_joints:
        raise ReproError(
            "--moved-joints is for another arm than the PUMA560 (whose lattice moves joints "
            "1-3, Sec. 4.3); leave it out"
        )
    print(summary(load_scenario(args.scenario)))
    return 0


def arm_summary(task: Task) -> tuple[str, str]:
    """Another arm's scenario as its planners take it (:mod:`repro.runs.posed`): the arm,
    the lattice's joints and its control point's reach, the obstacles, the start and the
    goal with their clearances; and why the scenario cannot be planned ("": it can), the
    start or goal configuration in collision, naming the obstacle and the link."""
    p = task.posed()
    chain, world, problem = p.chain, p.world, p.problem
    k = task.settings().moved(chain.name, chain.dof)
    shoulder = chain.shoulder
    lines = [f"scenario {task.scenario_name} on the {task.robot or chain.name}"]
    lines.append(
        f"  arm            {chain.name}: {chain.dof} joints, {len(chain.spheres)} collision "
        f"spheres; the lattice moves joints 1-{k} and steers the origin of link frame {k + 1}"
    )
    lines.append(f"  joint 1        {_fmt(shoulder)} m")
    lines.append(
        f"  obstacles: {len(world.obstacles)} (exact), {len(world.field_balls())} "
        "balls in the field's Sec. 3.1 cover"
    )
    for i, o in enumerate(world.obstacles):
        lines.append(
            f"    [{i}] {o.kind:<8} {o.name:<16} centre {_fmt(o.center)} m, dims {_fmt(o.dims)} m"
        )
    lines.append(f"  start joints   {_fmt(problem.start)} rad")
    if problem.goal is not None:
        lines.append(f"  goal joints    {_fmt(problem.goal)} rad")
        goal_point = chain.control_point(np.asarray(problem.goal), k)
    else:
        goal_point = np.asarray(problem.goal_point, dtype=float)
    lines.append(
        f"  goal  Xg0      {_fmt(goal_point)} m, "
        f"{np.linalg.norm(goal_point - shoulder):.4f} m from joint 1"
    )
    reach = control_reach(chain, k)
    far = float(np.linalg.norm(goal_point - shoulder))
    beyond = "; the goal lies beyond it: the walks cannot reach it" if far > reach else ""
    lines.append(
        f"  reach          {reach:.4f} m from joint 1 (the control point's greatest "
        f"distance){beyond}"
    )
    collides = ""
    ends = [("start", problem.start)] + ([("goal", problem.goal)] if problem.goal else [])
    for what, q in ends:
        line, why = _end_collision(world, what, np.asarray(q, dtype=float))
        lines.append(line)
        collides = collides or why
    lines.append(f"  {chain.self_collision_text}")
    return "\n".join(lines), collides


def _end_collision(world, what: str, q: np.ndarray) -> tuple[str, str]:
    """The clearance line of the end ``what`` at ``q``, and why it collides ("" if it
    does not): a sphere inside an obstacle, else two of the arm's own links overlapping."""
    chain = world.chain
    per = world.sphere_clearances(q)[0]
    c = float(per.min()) if per.size else math.inf
    line = f"  {what} clearance {'no obstacles' if math.isinf(c) else f'{c:.4f} m'}"
    if c <= 0:
        s = int(np.argmin(per))
        centre = chain.sphere_centres(q)[0][s]
        hit = int(np.argmin([o.distance(centre)[0] for o in world.obstacles]))
        name = world.obstacles[hit].name or f"obstacles[{hit}]"
        return line, (
            f"the {what} configuration collides: a sphere of link "
            f"{chain.links[chain.spheres[s].frame]} is {-c:.4f} m inside {name} "
            f"({world.obstacles[hit].kind})"
        )
    own = world.self_clearances(q)[0]
    if own.size and own.min() <= 0:
        i, j = chain.self_pairs[int(np.argmin(own))]
        return line, (
            f"the {what} configuration collides with itself: spheres of links "
            f"{chain.sphere_link(i)} and {chain.sphere_link(j)} overlap by "
            f"{-float(own.min()):.4f} m"
        )
    return line, ""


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
