"""``repro bench``: the paper's planners against OMPL's on generated scenarios."""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from ..atomic import write_json_atomic
from ..errors import ReproError
from ..machine import machine_line
from ..planners.catalogue import arm_planners, plugin_names
from ..planners.params import PlannerParams
from ..planners.registry import require
from ..robot.arms import robot_of
from ..runs.execute import execute
from ..runs.store import ResultLines
from ..studies import mbm_report
from ..studies.benchmark import BENCH_PLANNERS, suite_tasks
from ..studies.benchmark_figures import write_figures
from ..studies.benchmark_report import write_markdown
from ..studies.mbm import DEFAULT_PLANNERS
from ..studies.sections import replace_block
from .args import (
    Once,
    add_arm_options,
    add_pool,
    add_time_limit,
    command_line,
    output_folder,
    output_path,
    planner_list,
    positive_float,
    positive_int,
    seed,
)
from .commands import HELP
from .outdir import add_out_dir, enter_out_dir
from .warmup import say_compiling, warm_kernels

DEFAULTS = PlannerParams()


MAX_N = 1000
"""The most scenarios per obstacle count and family (``--n``): five times the full
benchmark, about 100,000 plans; more is almost surely a typo."""


def register(sub) -> None:
    p = sub.add_parser(
        "bench",
        help=HELP["bench"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Run a benchmark SUITE and write BENCHMARK.md and its figures.\n\n"
        "  obstacles  1-5 balls, N generated scenarios each in both families (head-on and\n"
        "             paper-like), solved by every planner:\n"
        "             the improved planner, the baseline and OMPL's (RRT-Connect with and\n"
        "             without simplification, RRT, RRT*, BIT*, KPIECE, FMT*, ...)\n\n"
        "All planners share one checker and its exact motion validation, and every result\n"
        "counts its configuration checks and motion validations.  Success rates carry\n"
        "Wilson 95 % intervals; paired differences are taken on the scenarios both planners\n"
        "solved; success is also drawn against time and check budgets.  Plans stream to a\n"
        "JSON-lines file in --results and a re-run resumes where it stopped.  The OMPL\n"
        "planners need the [ompl] extra.\n\n"
        "--robot ARM poses the suite's scenarios to another arm (docs/arms.md) and runs\n"
        "the arm planners on them (default: all installed but OMPL's RRT* variants); it\n"
        "writes that arm's own section of --report, keeping the rest of the file, and\n"
        "what REPORT.md quotes of it, --figures/bench-arm-ROBOT.json.",
    )
    p.add_argument("suite", metavar="SUITE", help="obstacles")
    p.add_argument(
        "--quick", action="store_true", help="40 scenarios per count and family (default 200)"
    )
    p.add_argument(
        "--n",
        type=positive_int,
        default=None,
        help=f"scenarios per obstacle count and family, 1 to {MAX_N} (default 200)",
    )
    p.add_argument("--seed", type=seed, default=2020, help="scenario generator seed (default 2020)")
    p.add_argument(
        "--planners",
        action=Once,
        hint="; list every planner in one --planners A,B,...",
        default=None,
        help=f"comma-separated planners (default every built-in one: "
        f"{', '.join(BENCH_PLANNERS)}; installed plug-ins: "
        f"{', '.join(plugin_names()) or 'none'})",
    )
    p.add_argument(
        "--ompl-time-guard",
        type=positive_float,
        default=None,
        help="wall-clock guard per OMPL query, s; ends only runaway queries "
        f"(default {DEFAULTS.ompl_time_guard:g})",
    )
    p.add_argument(
        "--ompl-iterations",
        type=positive_int,
        default=None,
        help="termination polls per OMPL query (about one per iteration), its budget "
        f"(default {DEFAULTS.ompl_iterations})",
    )
    add_pool(p)
    add_time_limit(p)
    p.add_argument("--results", default="results", help="folder of the JSON-lines file")
    p.add_argument(
        "--report", default="BENCHMARK.md", help="Markdown output (default BENCHMARK.md)"
    )
    p.add_argument("--figures", default="figures", help="figure folder (default figures)")
    add_out_dir(p)
    add_arm_options(p, wrist=None)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.suite != "obstacles":
        raise ReproError(f"unknown suite {args.suite!r}; use obstacles")
    n = args.n if args.n is not None else (40 if args.quick else 200)
    if n > MAX_N:
        raise ReproError(f"--n {n}: give at most {MAX_N} scenarios per obstacle count and family")
    if args.robot not in (None, "puma560"):
        return run_arm_bench(args, n)
    given = args.planners if args.planners is not None else ",".join(BENCH_PLANNERS)
    planners = planner_list(given)
    require(planners)  # an OMPL planner without OMPL is refused before any work
    enter_out_dir(args.out_dir)
    output_path(args.report)
    output_folder(args.figures)
    output_folder(args.results)
    rrt = {
        "ompl_iterations": args.ompl_iterations or DEFAULTS.ompl_iterations,
        "ompl_time_guard": args.ompl_time_guard or DEFAULTS.ompl_time_guard,
    }
    tasks = suite_tasks(n, args.seed, planners=planners, rrt=rrt, time_limit=args.time_limit)
    store = ResultLines(Path(args.results) / f"bench-{args.suite}-n{n}-seed{args.seed}.jsonl")
    finished = store.load()
    new = sum(t.task_id not in finished for t in tasks)
    if new:
        warm_kernels()  # before the clock of BENCHMARK.md's wall time
    t0 = time.perf_counter()
    records = execute(tasks, store, args.workers, args.scheduler, not args.no_progress, "bench")
    wall = time.perf_counter() - t0
    md = write_markdown(records, Path(args.report), command_line("bench").strip(), wall, n, new)
    figs = write_figures(records, Path(args.figures))
    for path in [store.path, md, *figs]:
        print(f"wrote {path}", file=sys.stderr)
    return 0


def run_arm_bench(args: argparse.Namespace, n: int) -> int:
    """The suite posed to the arm ``args.robot`` (:func:`~repro.studies.benchmark.
    suite_tasks`), its section written by :func:`~repro.studies.mbm_report.suite_markdown`."""
    given = {
        "--scheduler": args.scheduler,
        "--ompl-iterations": args.ompl_iterations,
        "--ompl-time-guard": args.ompl_time_guard,
    }
    for option, value in given.items():  # however it was typed (--scheduler=..., a prefix)
        if value is not None:
            raise ReproError(f"{option} is for the PUMA560's benchmark; leave it out with --robot")
    chain = robot_of(args.robot)
    if args.planners is not None:
        planners = arm_planners([p.strip() for p in args.planners.split(",") if p.strip()])
        if not planners:
            raise ReproError(f"--planners {args.planners!r} names no planner")
    else:
        planners = [p for p in arm_planners() if p in DEFAULT_PLANNERS]
    enter_out_dir(args.out_dir)
    output_path(args.report)
    output_folder(args.results)
    output_folder(args.figures)
    key = mbm_report.suite_key(chain.name)
    stem = f"bench-{args.suite}-{key}-n{n}-seed{args.seed}"
    tasks = suite_tasks(
        n,
        args.seed,
        planners=planners,
        time_limit=args.time_limit,
        robot=args.robot,
        moved_joints=args.moved_joints,
    )
    workers = min(args.workers or os.cpu_count() or 1, len(tasks))
    t0 = time.perf_counter()
    lines = Path(args.results) / f"{stem}.jsonl"
    new = len({t.task_id for t in tasks} - set(ResultLines(lines).load()))
    results = execute(
        tasks, ResultLines(lines), workers, None, not args.no_progress, "bench", say_compiling
    )  # cached in the results file: a second run plans nothing
    meta = {
        "command": command_line("bench").strip(),
        "machine": machine_line(),
        "plans": len(results),
        "new": new,
        "wall_s": time.perf_counter() - t0,
        "workers": workers,
        "n": n,
        "seed": args.seed,
    }
    replace_block(Path(args.report), mbm_report.suite_markdown(results, chain.name, meta), key)
    quoted = Path(args.figures) / f"bench-{key}.json"
    write_json_atomic(quoted, mbm_report.suite_summary(results, chain.name, meta))
    for path in (lines, args.report, quoted):
        print(f"wrote {path}", file=sys.stderr)
    return 0
