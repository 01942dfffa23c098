"""``repro sweep``: success rates over a grid of planner parameters."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ..atomic import shown
from ..errors import ReproError
from ..runs.bounds import parse_seeds
from ..runs.execute import execute
from ..runs.store import ResultLines
from ..scenarios.load import expand_specs
from ..studies.sensitivity import (
    check_size,
    grid_tasks,
    parse_grid,
    settings,
    write_heatmap,
    write_sweep_markdown,
)
from .args import (
    add_arm_options,
    add_backend,
    add_keep_paths,
    add_planner,
    add_pool,
    add_time_limit,
    arm_choice,
    backend_of,
    command_line,
    output_path,
)
from .commands import HELP
from .warmup import say_compiling


def register(sub) -> None:
    p = sub.add_parser(
        "sweep",
        help=HELP["sweep"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plan every SCENARIO (names, .toml files or folders of them) for every\n"
        "combination of the --param values and every seed, and map the success rate.\n\n"
        "  repro sweep scenarios/table6 scenarios/table7 --param b=0.5,1,1.5 \\\n"
        "        --param link_radius=0.03,0.05 --seeds 0-2 --figure figures/sweep\n\n"
        "Each finished plan is appended to --out (JSON lines, flushed at once); running\n"
        "the same command again skips what is done, so a killed sweep resumes where it\n"
        "stopped (SIGINT or SIGTERM: exit 130); one sweep at a time may write --out.\n"
        "--workers N runs N local processes; --scheduler ADDRESS sends the same tasks to\n"
        "a Dask cluster (start one with `dask scheduler` and `dask worker ADDRESS` on\n"
        "each machine; needs the [dask] extra).  Results do not depend on where tasks ran.",
    )
    p.add_argument("scenarios", nargs="+", metavar="SCENARIO", help="names, files or folders")
    p.add_argument(
        "--param",
        action="append",
        metavar="KEY=V1,V2,...",
        help="a planner parameter and its values (repeatable); first = heatmap rows; "
        "none: one setting, the scenarios' own parameters",
    )
    p.add_argument("--seeds", default="0", help="seeds, A-B or A,B,C (default 0)")
    add_planner(
        p,
        paper_only=False,
        twice="; a sweep plans one planner: compare planners with "
        "`repro compare SCENARIO... --planners A,B,...`",
    )
    add_backend(
        p,
        "analytic",
        "collision world (default analytic: the same plans as bullet, tested, about 8x "
        "faster over a sweep's many plans; repro plan defaults to bullet, the reproduction's "
        "world)",
    )
    p.add_argument("--out", default="results/sweep.jsonl", help="JSON-lines results file")
    p.add_argument(
        "--figure",
        default=None,
        metavar="STEM",
        help="write STEM.png and STEM.pdf (a name ending in .png or .pdf is taken as its stem)",
    )
    p.add_argument("--markdown", default=None, metavar="FILE.md", help="write a Markdown table")
    add_keep_paths(p, "RESULTS.jsonl")
    add_pool(p)
    add_time_limit(p)
    add_arm_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    grid = parse_grid(args.param or [])  # the whole grid is checked before any file is made
    arm, other_arm = arm_choice(args)
    backend = backend_of(args, other_arm)
    seeds = parse_seeds(args.seeds)
    output_path(args.out)
    output_path(args.markdown)
    if args.figure is not None and (
        args.figure.endswith(("/", os.sep)) or Path(args.figure).is_dir()
    ):
        raise ReproError(f"--figure {shown(args.figure)}: a folder; give a file stem (STEM.png)")
    if args.figure is not None and Path(args.figure).suffix.lower() in (".png", ".pdf"):
        args.figure = str(Path(args.figure).with_suffix(""))  # sw.png: the stem sw, not sw.png.png
    output_path(f"{args.figure}.png" if args.figure else None)
    scenarios = expand_specs(args.scenarios)
    check_size(settings(grid), len(scenarios), len(seeds))
    tasks = grid_tasks(scenarios, grid, seeds, args.planner, backend, args.time_limit, arm)
    # held by execute: a second sweep on it is refused
    store = ResultLines(args.out, keep_paths=args.keep_paths)
    progress = not args.no_progress
    records = execute(
        tasks, store, args.workers, args.scheduler, progress, "sweep", notify=say_compiling
    )
    print(f"wrote {args.out} ({len(records)} tasks)", file=sys.stderr)
    if args.figure:
        title = f"{args.planner} over {len(scenarios)} scenarios, {len(seeds)} seed(s) each"
        for p in write_heatmap(records, grid, Path(args.figure), title):
            print(f"wrote {p}", file=sys.stderr)
    if args.markdown:
        md = write_sweep_markdown(records, grid, Path(args.markdown), command_line("sweep").strip())
        print(f"wrote {md}", file=sys.stderr)
    return 0
