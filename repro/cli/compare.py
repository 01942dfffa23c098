"""``repro compare``: its parser and the checks of its arguments, light (no planner,
kernel or plotting imported), so that a mistyped argument is answered at once;
:mod:`.compare_run` plans once they pass."""

from __future__ import annotations

import argparse

from ..planners.catalogue import planner_names
from ..runs.bounds import MAX_PLANS, parse_seeds
from .args import (
    Once,
    add_arm_options,
    add_backend,
    add_keep_paths,
    add_pool,
    add_time_limit,
    arm_choice,
    backend_of,
    output_folder,
    planner_list,
)
from .commands import HELP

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
    p.set_defaults(func="compare_run:run", check=check)


def check(args: argparse.Namespace) -> None:
    """``repro compare``'s arguments, before anything heavy is imported: every scenario
    readable and of one kind of arm (``args.arm``), the backend (``args.backend_name``),
    the planners (``args.planner_names``), the seeds (``args.seed_list``) and the output
    folder."""
    args.arm, other_arm = arm_choice(args)
    args.backend_name = backend_of(args, other_arm)
    args.planner_names = planner_list(args.planners)
    args.seed_list = parse_seeds(args.seeds)
    output_folder(args.out)
