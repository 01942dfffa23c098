"""``repro export``: a results file flattened for pandas and spreadsheets."""

from __future__ import annotations

import argparse
import importlib.metadata as md
import sys
from pathlib import Path

from ..atomic import shown
from ..errors import ReproError
from ..runs.saved import saved_records
from ..studies.export import COLUMNS, experiment, write_csv, write_ompl_logs
from .args import output_folder, output_path
from .commands import HELP


def register(sub) -> None:
    columns = "\n".join(f"  {name:<26} {what}" for name, what in COLUMNS)
    p = sub.add_parser(
        "export",
        help=HELP["export"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Flatten a results file into CSV, one row per plan, the unit in each\n"
        "column's name.  RESULTS is a plan file of `repro plan --out`, or the JSON lines\n"
        "of `repro sweep`, `repro compare` (DIR/compare.jsonl) or `repro bench`.\n\n"
        "  repro compare paper-5.1 paper-5.2 --planners improved,baseline --out c\n"
        "  repro export c/compare.jsonl --csv c.csv\n"
        "  python -c \"import pandas; print(pandas.read_csv('c.csv').groupby('planner')"
        '.dtheta_sum_rad.median())"\n\n'
        "A failed plan has no solution: its s_sum, dtheta_sum_rad and dx_sum_m are empty\n"
        "(NaN in pandas), and what it travelled until it failed is in the travelled_*\n"
        "columns.  `steps` says whether s_sum counts lattice steps or path segments, which\n"
        "do not compare.  A sweep's parameters are set_<name> columns, a benchmark's tags\n"
        "tag_<name>.\n\n"
        "Every arm's plans export alike (repro benchmark-mbm's results/mbm.jsonl too);\n"
        "another arm's OMPL experiments are named ROBOT/SCENARIO.\n\n"
        "--ompl-log writes OMPL's benchmark log format (one experiment per scenario, one\n"
        "run per seed, OMPL's time, solved, status and solution length, and ours):\n"
        "  ompl_benchmark_statistics DIR/*.log -d results.db   # then Planner Arena\n\n"
        f"The CSV columns:\n\n{columns}",
    )
    p.add_argument("results", metavar="RESULTS", help="a plan file or a JSON-lines results file")
    p.add_argument("--csv", metavar="FILE.csv", help="the CSV file to write (- for stdout)")
    p.add_argument(
        "--ompl-log",
        metavar="FILE.log|DIR",
        help="OMPL benchmark log(s): one file for one scenario, else a folder with one "
        "SCENARIO.log each (ompl_benchmark_statistics turns them into Planner Arena's "
        "database)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if not (args.csv or args.ompl_log):
        raise ReproError("repro export: give --csv FILE, --ompl-log FILE|DIR, or both")
    output_path(args.csv)
    for out in (args.csv, args.ompl_log):
        if out and out != "-" and Path(out).resolve() == Path(args.results).resolve():
            raise ReproError(
                f"{shown(out)} is the results file being exported; write the export to "
                "another file"
            )
    records = saved_records(args.results)
    several = len({experiment(r) for r in records}) > 1
    if args.ompl_log:
        (output_folder if several else output_path)(args.ompl_log)
    failed = sum(not r.success for r in records)
    plans = f"{len(records)} plan" + ("" if len(records) == 1 else "s")
    what = f"{plans} ({failed} failed) from {shown(args.results)}"
    if args.csv:
        write_csv(records, args.csv)
        print(f"wrote {shown(args.csv)}: {what}", file=sys.stderr)
    if args.ompl_log:
        logs = write_ompl_logs(records, args.ompl_log, version())
        where = shown(args.ompl_log) + ("/" if several else "")
        print(f"wrote {where}: {len(logs)} OMPL benchmark log(s) of {what}", file=sys.stderr)
    return 0


def version() -> str:
    """This installation's version, as a log's header names it."""
    try:
        return md.version("zhaolv-apf")
    except md.PackageNotFoundError:
        return "unknown"
