"""``repro compare`` once its arguments are checked (:mod:`.compare`): several planners
on the same scenarios and seeds, planned, then written side by side."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..planners.overrides import parse_set_option
from ..runs.store import ResultLines
from ..studies.compare import run_comparison, write_markdown
from ..studies.compare_figure import update_figure
from .args import command_line
from .compare import RESULTS
from .warmup import say_compiling


def run(args: argparse.Namespace) -> int:
    """``repro compare``, its arguments checked by :func:`.compare.check`."""
    overrides = parse_set_option(args.set or [])
    out = Path(args.out)
    comparison = run_comparison(
        args.scenarios,
        args.planner_names,
        args.seed_list,
        ResultLines(out / RESULTS, keep_paths=args.keep_paths),
        args.backend_name,
        overrides,
        args.workers,
        args.scheduler,
        not args.no_progress,
        say_compiling,
        args.time_limit,
        args.arm,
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
