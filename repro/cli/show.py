"""``repro show``: draw a saved plan (a plan file or one record of a results file) without
planning."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..atomic import shown
from ..errors import ReproError
from ..runs.saved import saved_plan
from ..viz.animate import animate
from ..viz.plan import plan_figure
from ..viz.style import save_file
from .args import output_path, positive_int
from .commands import HELP

KINDS = (".png", ".gif", ".mp4")
"""What ``--out`` may be: a picture, or an animation (``.mp4`` needs ffmpeg)."""


def register(sub) -> None:
    p = sub.add_parser(
        "show",
        help=HELP["show"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Draw a plan that was saved: the balls of its scenario, the wrist\n"
        "centre's path and the arm, as a picture (.png: the arm at six steps) or an\n"
        "animation (.gif, or .mp4 with ffmpeg).  Nothing is planned.\n\n"
        "  repro plan paper-5.2 --out plan.json && repro show plan.json --out plan.png\n"
        "  repro sweep scenarios/table6 --param b=1 --keep-paths --out s.jsonl\n"
        "  repro show s.jsonl --index 3 --out s3.gif\n\n"
        "A cached plan of a reproduction (results/*/*.json) is a plan file too.  A results\n"
        "file holds a path only when its sweep ran with --keep-paths.",
    )
    p.add_argument(
        "file", metavar="RESULT.json|RESULTS.jsonl", help="a plan file or a results file"
    )
    p.add_argument(
        "--index",
        type=int,
        default=None,
        metavar="N",
        help="which record of a results file, 0 for the first (needed when it holds several)",
    )
    p.add_argument("--out", required=True, metavar="FILE.png|.gif|.mp4", help="output file")
    p.add_argument("--fps", type=positive_int, default=12, help="animation frames per second")
    p.add_argument(
        "--frames", type=positive_int, default=60, help="at most this many animation frames"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    out = Path(args.out)
    if out.suffix.lower() not in KINDS:
        raise ReproError(f"{shown(args.out)}: give a file ending in {', '.join(KINDS)}")
    output_path(args.out)
    record = saved_plan(args.file, args.index)
    if out.suffix.lower() == ".png":
        which = "" if args.index is None else f", record {args.index}"
        if record.overrides:
            which += ": " + ", ".join(f"{k}={v}" for k, v in record.overrides.items())
        title = f"{record.scenario_data.name} ({Path(args.file).name}{which})"
        save_file(plan_figure(record, title), out, "png")
    else:
        animate(record, out, fps=args.fps, max_frames=args.frames)
    status = "reached the goal" if record.success else f"failed: {record.reason}"
    print(
        f"wrote {shown(out)} ({record.scenario_data.name}, {record.planner}, seed "
        f"{record.seed}, {status})",
        file=sys.stderr,
    )
    return 0
