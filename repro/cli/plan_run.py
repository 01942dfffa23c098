"""``repro plan`` once its arguments are checked (:mod:`.plan`): one plan of one
scenario, its summary and its file."""

from __future__ import annotations

import argparse
import sys

from ..atomic import shown, write_json_atomic
from ..planners.applies import refuse_unused
from ..planners.catalogue import CATALOGUE
from ..planners.overrides import parse_set_option
from ..planners.result import PlanResult
from ..runs.execute import run_plan, run_task
from ..runs.record import Record
from ..runs.saved import plan_json
from ..runs.task import Task, resolve_params
from ..scenarios.load import parse_scenario
from ..scenarios.spec import PUMA
from .warmup import ready_kernels


def clearance_text(c: float | None) -> str:
    """The summary's "min clearance" part (no balls: none to keep)."""
    return "no balls" if c is None else f"min clearance {c * 1e3:.1f} mm"


def steps_text(result: PlanResult) -> str:
    """The summary's s_sum part: lattice steps, or for a planner whose path is a few states
    joined by straight joint-space segments (OMPL's, a plug-in's), those segments."""
    states = result.details.path_states
    if states is None:
        return f"s_sum {result.s_sum}"
    spec = CATALOGUE.get(result.planner)
    whose = "OMPL path" if spec is not None and spec.extra == "ompl" else "path"
    return f"s_sum {counted(result.s_sum, 'path segment')} (between {states} {whose} states)"


def counted(n: int, noun: str) -> str:
    """``1 move``, ``2 moves``: ``n`` and ``noun``, plural but for one."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def dx_text(result: PlanResult) -> str:
    """The summary's dx_sum part, with the densely sampled length where moves are long."""
    dense = result.dense_dx_sum
    more = "" if dense is None else f" (point to point; densely sampled {dense:.4f} m)"
    return f"dx_sum {result.dx_sum:.4f} m{more}"


def run_plan_command(args: argparse.Namespace) -> int:
    """``repro plan``, its arguments checked by :func:`.plan.check_plan`."""
    if args.other_arm:
        return run_arm_plan(args, args.text)
    scenario = parse_scenario(args.text, shown(args.scenario))
    overrides = parse_set_option(args.set or [])
    refuse_unused(args.planner, PUMA, resolve_params(scenario, overrides), "--set")
    ready_kernels()
    result = run_plan(
        scenario, args.planner, args.seed, args.backend_name, overrides, args.time_limit
    )
    for w in result.warnings:
        print(f"repro: warning: {w}", file=sys.stderr)
    if args.out:
        write_json_atomic(args.out, plan_json(result, scenario))
    status = "reached the goal" if result.success else f"FAILED: {result.reason}"
    print(
        f"{scenario.name} {result.planner} seed {result.seed} ({result.backend}): {status}; "
        f"{steps_text(result)}, dtheta_sum {result.dtheta_sum:.4f} rad, "
        f"{dx_text(result)}, extreme points {result.extreme_points or 'none'}, "
        f"final distance {result.final_distance:.4f} m, {clearance_text(result.min_clearance)}, "
        f"{result.timing['plan_s'] * 1e3:.1f} ms",
        file=sys.stderr,
    )
    return 0 if result.success else 1


def run_arm_plan(args: argparse.Namespace, text: str) -> int:
    """One plan of another arm than the PUMA560 (:mod:`repro.runs.posed`), through the
    task and the record every run makes: timed without compilation, its path re-checked
    densely, summarised on stderr and written to ``args.out`` as its record (``repro
    show`` draws it, ``repro export`` reads it); exit 0 when it reached the goal."""
    task = Task.make(
        args.scenario,
        args.planner,
        args.seed,
        None,
        parse_set_option(args.set or []),
        text=text,
        time_limit=args.time_limit,
        robot=args.robot or "",
        wrist=args.wrist,
        moved_joints=args.moved_joints,
    )
    ready_kernels()
    record = run_task(task)
    if args.out:
        write_json_atomic(args.out, record.to_json())
    chain = task.posed().chain
    print(f"{chain.name}: {chain.self_collision_text}", file=sys.stderr)
    print(arm_summary(record), file=sys.stderr)
    if args.out:
        print(f"wrote {shown(args.out)}", file=sys.stderr)
    return 0 if record.success else 1


def arm_summary(r: Record) -> str:
    """The one-line summary of another arm's plan: the PUMA560's measures, over the
    lattice's joints and its control point, with the joint path (a simplified one's raw
    length and cost beside) and the tool's travel."""
    goal = "goal configuration" if r.scenario_data.goal_q is not None else "goal"
    status = f"reached the {goal}" if r.success else f"FAILED: {r.reason}"
    check = "free" if r.dense_valid else "COLLIDES"
    d = r.details
    raw = (
        ""
        if d.raw_joint_length is None
        else f"; simplified from {d.raw_joint_length:.3f} rad in "
        f"{(d.simplify_s or 0.0) * 1e3:.1f} ms, {d.simplify_motion_checks} motion checks"
    )
    return (
        f"{r.scenario} {r.planner} seed {r.seed} ({r.robot}, {r.joints.shape[1]} joints, "
        f"lattice joints 1-{r.moved_joints}): {status}; s_sum {counted(r.s_sum, 'move')}, "
        f"dtheta_sum {r.dtheta_sum:.4f} rad (joints 1-{r.moved_joints}), dx_sum "
        f"{r.dense_dx_sum:.4f} m (control point, densely sampled), joint path "
        f"{r.joint_length:.3f} rad (L2{raw}), tip travel {r.tip_travel:.3f} m, extreme points "
        f"{list(r.extreme_points) or 'none'}, "
        f"final distance {r.final_distance:.4f} m, {clearance_text(r.min_clearance)} (dense "
        f"re-check: {check}), {r.checks} checks, {r.motion_checks} motion checks, "
        f"{r.plan_s * 1e3:.1f} ms"
    )
