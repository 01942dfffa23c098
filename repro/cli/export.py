"""``repro export``: a results file flattened for pandas and spreadsheets."""

from __future__ import annotations

import argparse
import sys

from ..atomic import shown
from ..runs.saved import saved_records
from ..studies.export import COLUMNS, write_csv
from .args import output_path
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
        f"tag_<name>.  The columns:\n\n{columns}",
    )
    p.add_argument("results", metavar="RESULTS", help="a plan file or a JSON-lines results file")
    p.add_argument(
        "--csv", required=True, metavar="FILE.csv", help="the CSV file to write (- for stdout)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    output_path(args.csv)
    records = saved_records(args.results)
    write_csv(records, args.csv)
    failed = sum(not r.success for r in records)
    print(
        f"wrote {shown(args.csv)}: {len(records)} plans ({failed} failed) from "
        f"{shown(args.results)}",
        file=sys.stderr,
    )
    return 0
