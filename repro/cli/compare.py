"""``repro compare``: several planners on the same scenarios and seeds, side by side."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..planners.catalogue import planner_names
from ..planners.overrides import parse_set_option
from ..runs.store import ResultLines
from ..studies.compare import MAX_PLANS, run_comparison, write_markdown
from ..studies.compare_figure import update_figure
from ..studies.sensitivity import parse_seeds
from .args import (
    Once,
    add_arm_options,
    add_backend,
    add_keep_paths,
    add_pool,
    add_time_limit,
    arm_choice,
    backend_of,
    command_line,
    output_folder,
    planner_list,
)
from .commands import HELP
from .warmup import say_compiling

RESULTS = "compare.jsonl"
"""The results file in the output folder (one JSON line per plan; a re-run resumes)."""


def register(sub) -> None:
    p = sub.add_parser(
        "compare",
        help=HELP["compare"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plan every SCENARIO (built-in names, .toml files or folders of them) with\n"
        "every planner of --planners for every seed of --seeds, then write into --out:\n\n"
        "  compare.md     per scenario and pooled: success with its Wilson 95 % interval;\n"
        "                 medians [IQR] of s_sum, Δθ_sum, ΔX_sum, clearance, time, checks\n"
        "                 and motions; paired differences against the first planner over\n"
        "                 the runs both solved, with how many runs each comparison dropped\n"
        "  compare.png    one panel per quantity (and compare.pdf)\n"
        f"  {RESULTS}  every plan, one JSON line each\n\n"
        "  repro compare paper-5.1 paper-5.2 --planners improved,baseline,rrtconnect \\\n"
        "        --seeds 0-4 --out results/compare\n\n"
        "Plans are cached in the results file: running the command again plans only\n"
        "what is missing (a killed run resumes; SIGINT or SIGTERM: exit 130).\n"
        f"At most {MAX_PLANS} plans (scenarios x planners x seeds).  Exit 0 when the files\n"
        "are written (also when plans failed), 2 for bad input.",
    )
    p.add_argument("scenarios", nargs="+", metavar="SCENARIO", help="names, files or folders")
    p.add_argument(
        "--planners",
        action=Once,
        hint="; list every planner in one --planners A,B,...",
        default="improved,baseline",
        metavar="A,B,...",
        help="comma-separated planners, built in or plug-ins, each once; the first is the "
        f"reference of the paired differences (default improved,baseline; installed: "
        f"{', '.join(planner_names())})",
    )
    p.add_argument(
        "--seeds",
        default="0",
        metavar="A-B|A,B,...",
        help="planner seeds, integers in [0, 2147483646] (default 0)",
    )
    add_backend(p, "analytic", "collision world (default analytic)")
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a planner parameter for every plan (repeatable)",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created)")
    add_keep_paths(p, f"DIR/{RESULTS}")
    add_pool(p)
    add_time_limit(p)
    add_arm_options(p, wrist="both")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    arm, other_arm = arm_choice(args)
    backend = backend_of(args, other_arm)
    planners = planner_list(args.planners)
    seeds = parse_seeds(args.seeds)
    overrides = parse_set_option(args.set or [])
    output_folder(args.out)
    out = Path(args.out)
    comparison = run_comparison(
        args.scenarios,
        planners,
        seeds,
        ResultLines(out / RESULTS, keep_paths=args.keep_paths),
        backend,
        overrides,
        args.workers,
        args.scheduler,
        not args.no_progress,
        say_compiling,
        args.time_limit,
        arm,
    )
    md = write_markdown(comparison, out / "compare.md", command_line("compare").strip())
    for path in [out / RESULTS, md]:
        print(f"wrote {path}", file=sys.stderr)
    figure, kept = update_figure(comparison, out / "compare")
    for path in figure:
        print(
            f"{'kept' if kept else 'wrote'} {path}{' (unchanged)' if kept else ''}", file=sys.stderr
        )
    return 0
