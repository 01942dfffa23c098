"""``repro plan`` and ``repro animate``: one plan of one scenario."""

from __future__ import annotations

import argparse
import sys

from ..atomic import shown, write_json_atomic
from ..errors import ReproError
from ..planners.applies import refuse_unused
from ..planners.catalogue import plugin_names
from ..planners.overrides import parse_set_option
from ..planners.registry import PLANNERS
from ..planners.result import PlanResult
from ..runs.execute import run_plan, run_task
from ..runs.record import Record
from ..runs.saved import plan_json
from ..runs.task import Task, resolve_params
from ..scenarios.load import load_scenario
from ..scenarios.spec import PUMA, is_other_arm, read_spec
from ..viz.animate import animate
from .args import (
    add_arm_options,
    add_backend,
    add_planner,
    add_time_limit,
    backend_of,
    json_output,
    output_path,
    positive_int,
    seed,
)
from .commands import HELP
from .warmup import ready_kernels

_WIDTH = max(len(name) for name in PLANNERS) + 2
_PLANNER_LINES = "\n".join(
    f"  {name:<{_WIDTH}}{spec.description}" for name, spec in PLANNERS.items()
)


def planner_lines() -> str:
    """The built-in planners with their descriptions, then the installed plug-ins by name
    (entry-point group ``repro.planners``; not loaded to list them)."""
    plugins = plugin_names()
    if not plugins:
        return _PLANNER_LINES
    return f"{_PLANNER_LINES}\n  plug-ins (entry point repro.planners): {', '.join(plugins)}"


def register(sub) -> None:
    p = sub.add_parser(
        "plan",
        help=HELP["plan"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plan a path for SCENARIO and print a one-line summary on stderr.\n\n"
        f"{planner_lines()}\n\n"
        "Exit 0 when the goal is reached, 1 when planning failed (the result is still\n"
        "written), 2 for bad input.  Parameters (see repro/planners/params.py and REPORT.md)\n"
        "can be overridden with --set, e.g. --set b=1.2 --set selection=eq17.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="TOML file or built-in scenario name")
    add_planner(p, paper_only=False)
    p.add_argument("--seed", type=seed, default=0, help="seed of the planner's rng (default 0)")
    add_backend(
        p,
        "bullet",
        "collision world: bullet, PyBullet DIRECT (default: the reproduction's world, as "
        "figures and tables use it), or analytic, the compiled Table 2 test (the same plan, "
        "tested, about 8x faster; repro sweep's default)",
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a planner parameter (repeatable)",
    )
    p.add_argument(
        "--out",
        metavar="FILE.json",
        help="write the full result as JSON, with the scenario it was planned on "
        "(`repro show FILE.json --out FILE.png` draws it)",
    )
    add_time_limit(p)
    add_arm_options(p)
    p.set_defaults(func=run_plan_command)

    p = sub.add_parser(
        "animate",
        help=HELP["animate"],
        description="Plan SCENARIO and write the arm's motion along the path, with the end "
        "path traced, as a GIF (Pillow) or MP4 (needs ffmpeg).  Headless.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="TOML file or built-in scenario name")
    add_planner(p, paper_only=False)
    p.add_argument("--seed", type=seed, default=0, help="planner seed (default 0)")
    add_backend(p, "bullet", "collision world (default bullet)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="planner override")
    p.add_argument("--out", required=True, metavar="FILE.gif|FILE.mp4", help="output file")
    p.add_argument("--fps", type=positive_int, default=12, help="frames per second (default 12)")
    p.add_argument(
        "--frames", type=positive_int, default=60, help="at most this many frames (default 60)"
    )
    p.set_defaults(func=run_animate)


def clearance_text(c: float | None) -> str:
    """The summary's "min clearance" part (no balls: none to keep)."""
    return "no balls" if c is None else f"min clearance {c * 1e3:.1f} mm"


def steps_text(result: PlanResult) -> str:
    """The summary's s_sum part: lattice steps, or for a planner whose path is a few states
    joined by straight joint-space segments (OMPL's, a plug-in's), those segments."""
    states = result.details.path_states
    if states is None:
        return f"s_sum {result.s_sum}"
    spec = PLANNERS.get(result.planner)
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
    json_output(args.out, "plan")
    text = read_spec(args.scenario)
    other_arm = is_other_arm(text, args.robot or "")
    backend = backend_of(args, other_arm)
    if other_arm:
        return run_arm_plan(args, text)
    if args.moved_joints or args.wrist != "goal":
        raise ReproError(
            "--wrist and --moved-joints are for another arm than the PUMA560 (whose lattice "
            "moves joints 1-3, Sec. 4.3); leave them out"
        )
    scenario = load_scenario(args.scenario)
    overrides = parse_set_option(args.set or [])
    refuse_unused(args.planner, PUMA, resolve_params(scenario, overrides), "--set")
    ready_kernels()
    result = run_plan(scenario, args.planner, args.seed, backend, overrides, args.time_limit)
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


def run_animate(args: argparse.Namespace) -> int:
    output_path(args.out)
    scenario = load_scenario(args.scenario)
    overrides = parse_set_option(args.set or [])
    ready_kernels()
    result = run_plan(scenario, args.planner, args.seed, backend_of(args, False), overrides)
    path = animate(
        Record.of(result, scenario=scenario), args.out, fps=args.fps, max_frames=args.frames
    )
    status = "reached the goal" if result.success else f"failed: {result.reason}"
    print(f"wrote {shown(path)} ({scenario.name}, {result.planner}, {status})", file=sys.stderr)
    return 0
