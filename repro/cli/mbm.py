"""``repro benchmark-mbm``: every arm planner on MotionBenchMaker's problems."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from tqdm import tqdm

from ..atomic import shown, write_json_atomic
from ..errors import ReproError
from ..machine import machine_line
from ..planners.catalogue import ARM_PLANNERS, arm_planners
from ..planners.problem import WRIST
from ..runs.bounds import parse_seeds
from ..runs.choice import ArmChoice
from ..runs.execute import execute
from ..runs.store import ResultLines
from ..runs.task import Task
from ..scenarios.spec import read_spec
from ..studies.mbm import (
    DEFAULT_PER_SCENE,
    DEFAULT_PLANNERS,
    ROBOTS,
    SCENES,
    problem_files,
    time_ik,
)
from ..studies.mbm_report import markdown, summary_data
from ..studies.sections import replace_block
from ..studies.sensitivity import MAX_TASKS
from .args import add_arm_options, add_pool, command_line, int_in, output_path, positive_float
from .commands import HELP
from .warmup import say_compiling

SUMMARY = "figures/mbm_summary.json"
"""Where ``make benchmark-mbm`` writes what REPORT.md quotes of it."""


def register(sub) -> None:
    p = sub.add_parser(
        "benchmark-mbm",
        help=HELP["benchmark-mbm"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Run every arm planner on MotionBenchMaker's problems (the converted\n"
        "sets of scenarios/mbm/ROBOT: " + ", ".join(SCENES) + ")\n"
        "and write BENCHMARK.md's MotionBenchMaker section (the rest of the file is kept).\n\n"
        "  repro benchmark-mbm                      # 10 problems per scene, UR5 and Panda\n"
        "  repro benchmark-mbm --per-scene 100      # the full sets\n"
        "  repro benchmark-mbm --robots ur5 --planners improved,rrtconnect --per-scene 5\n\n"
        "The subset is the first N problems of each scene in file order, fixed before any\n"
        "run.  One checker for all: the arm's spheres against the exact primitives, exact\n"
        "motion tests; every path is re-checked densely.  Planners: "
        + ", ".join(ARM_PLANNERS)
        + " (OMPL's need the [ompl] extra).",
    )
    p.add_argument(
        "--robots",
        default=",".join(ROBOTS),
        help=f"comma-separated robots with converted sets (default: {','.join(ROBOTS)})",
    )
    p.add_argument(
        "--per-scene",
        type=int_in(1, 100),
        default=DEFAULT_PER_SCENE,
        metavar="N",
        help=f"problems per scene, 1-100 (default {DEFAULT_PER_SCENE}; 100: the full sets)",
    )
    p.add_argument(
        "--planners",
        default=None,
        help="comma-separated, or all (default: all installed but OMPL's three RRT* "
        "variants, about 2.5 s a plan here)",
    )
    p.add_argument(
        "--seeds", default="0", help="seeds, e.g. 0 or 0-4 or 0,3 (default 0; each plan's rng)"
    )
    add_arm_options(p, wrist="both", robot=False)
    p.add_argument(
        "--time-limit",
        type=lambda t: positive_float(t, 3600),
        default=60.0,
        metavar="SECONDS",
        help="wall-clock guard of one plan of the paper's planners, in (0, 3600] "
        "(default 60; their step and jump-out budgets end plans first)",
    )
    p.add_argument("--out", default="BENCHMARK.md", help="the file whose section is written")
    p.add_argument(
        "--results",
        default="results/mbm.jsonl",
        help="every plan's result as JSON lines (default results/mbm.jsonl)",
    )
    p.add_argument(
        "--summary",
        default=SUMMARY,
        metavar="FILE.json",
        help=f"what REPORT.md quotes of the run (default {SUMMARY}; empty: none)",
    )
    p.add_argument(
        "--no-ik",
        action="store_true",
        help="leave out the numeric IK's table (one IK of each goal's tip pose)",
    )
    add_pool(p, dask=False)
    p.set_defaults(func=run_command)


def run_command(args: argparse.Namespace) -> int:
    robots = [r.strip() for r in args.robots.split(",") if r.strip()]
    for r in robots:
        if r not in ROBOTS:
            raise ReproError(f"--robots: no converted sets for {r!r}; use {', '.join(ROBOTS)}")
        if robots.count(r) > 1:
            raise ReproError(f"--robots: {r!r} is given twice (each robot's problems plan once)")
    if not robots:
        raise ReproError(f"--robots {args.robots!r} names no robot; use {', '.join(ROBOTS)}")
    if args.planners is None:
        planners = [n for n in arm_planners() if n in DEFAULT_PLANNERS]
    elif args.planners.strip() == "all":
        planners = arm_planners()
    else:
        planners = arm_planners([p.strip() for p in args.planners.split(",") if p.strip()])
    if not planners:
        raise ReproError(f"--planners {args.planners!r} names no planner")
    readings = WRIST if args.wrist == "both" else (args.wrist,)
    seeds = parse_seeds(args.seeds)
    output_path(args.out)
    output_path(args.results)
    output_path(args.summary or None)
    arm = ArmChoice("", args.wrist, args.moved_joints)
    n_files = sum(len(problem_files(r, args.per_scene)) for r in robots)
    n = n_files * len(planners) * len(readings) * len(seeds)
    if n > MAX_TASKS:  # before a task is built
        raise ReproError(
            f"benchmark-mbm: {n_files} problems x {len(planners)} planners x {len(readings)} "
            f"wrist readings x {len(seeds)} seeds: up to {n} plans, more than {MAX_TASKS}; "
            "give fewer --seeds or --per-scene"
        )
    tasks, iks = [], []
    for robot in robots:
        files = problem_files(robot, args.per_scene)
        if not files:
            raise ReproError(f"no problems under scenarios/mbm/{robot}; see its SOURCE.md")
        for f in files:
            text = read_spec(f)
            tags = {"scene": f.parent.name}
            for name in planners:
                for kw in arm.readings(text, name):
                    tasks += [
                        Task.make(
                            str(f),
                            name,
                            s,
                            None,
                            text=text,
                            tags=tags,
                            time_limit=args.time_limit,
                            **kw,
                        )
                        for s in seeds
                    ]
            if not args.no_ik:
                iks.append(Task.make(str(f), "improved", seeds[0], None, text=text))
    workers = args.workers or 2
    t0 = time.perf_counter()
    store = ResultLines(args.results)
    new = len({t.task_id for t in tasks} - set(store.load()))
    records = execute(
        tasks, store, workers, None, not args.no_progress, "benchmark-mbm", notify=say_compiling
    )
    ik_rows = [
        time_ik(t)
        for t in tqdm(
            iks, desc="numeric IK", unit="goal", disable=args.no_progress, file=sys.stderr
        )
    ]
    wall = time.perf_counter() - t0
    meta = {
        "command": command_line("benchmark-mbm").strip(),
        "machine": machine_line(),
        "plans": len(records),
        "new": new,
        "wall_s": wall,
        "workers": workers,
        "per_scene": args.per_scene,
        "seeds": args.seeds,
        "moved": args.moved_joints or "the arm's default (UR5 3, Panda 4)",
        "wrist": " and ".join(readings),
        "time_limit": args.time_limit,
    }
    replace_block(Path(args.out), markdown(records, ik_rows, meta))
    if args.summary:
        write_json_atomic(args.summary, summary_data(records, meta))
    what = f"{len(records)} plans in {wall:.0f} s"
    print(f"wrote {shown(args.out)} and {shown(args.results)}: {what}", file=sys.stderr)
    return 0
