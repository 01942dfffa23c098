"""``repro figures|tables|report|reproduce``: the reproduction's targets."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ..errors import ReproError
from ..paper.config import PaperConfig
from ..paper.resources import resources_text, write_resources
from ..paper.targets import FIGURES, TABLE_TARGETS, TARGETS, build
from .args import add_backend, add_pool, backend_of, output_folder
from .commands import HELP
from .outdir import add_out_dir, enter_out_dir
from .warmup import say_compiling

GROUPS = {
    "figures": FIGURES,
    "tables": TABLE_TARGETS,
    "report": ("report",),
    "calibrate": ("calibration",),
    "reproduce": tuple(TARGETS),
}
"""The targets each command builds when none are named, and the only ones it takes
(``reproduce`` takes every target)."""


def register(sub) -> None:
    for name in GROUPS:
        text = HELP[name]
        targets = "\n".join(f"  {t:<11} {TARGETS[t].caption}" for t in GROUPS[name])
        p = sub.add_parser(
            name,
            help=text,
            formatter_class=argparse.RawDescriptionHelpFormatter,
            description=f"{text[0].upper()}{text[1:]}.\n\nPlans are cached in the results "
            "folder, keyed by scenario, planner, seed, backend,\nparameters and the planning "
            "code; only missing plans are run (in a process pool,\nwith a progress bar on "
            f"stderr).  Targets:\n\n{targets}",
        )
        p.add_argument("names", nargs="*", metavar="TARGET", help="only these targets")
        add_out_dir(p)
        p.add_argument("--results", default="results", help="result cache folder (default results)")
        p.add_argument("--out", default="figures", help="figure and table folder (default figures)")
        p.add_argument(
            "--scenarios",
            default="scenarios",
            help="folder of the table5/6/7 scenario sets (default scenarios; missing sets "
            "are generated there first, as `repro scenarios` writes them)",
        )
        p.add_argument("--report", default="REPORT.md", help="report path (default REPORT.md)")
        add_backend(p, "bullet", "collision world for the plans (default bullet)")
        add_pool(p, dask=False)
        p.set_defaults(func=run)


def check_targets(command: str, names: list[str]) -> None:
    """Refuse a target that ``repro COMMAND`` does not build, naming the command that does."""
    for name in names:
        if name in GROUPS[command]:
            continue
        if name not in TARGETS:
            raise ReproError(
                f"repro {command}: unknown target {name!r}; it builds "
                f"{', '.join(GROUPS[command])} (repro reproduce --help lists every target)"
            )
        owner = next(c for c, group in GROUPS.items() if name in group)
        how = f"repro {owner}" if GROUPS[owner] == (name,) else f"repro {owner} {name}"
        raise ReproError(
            f"repro {command}: {name!r} is not one of its targets; build it with `{how}` "
            f"(`repro {command}` builds {', '.join(GROUPS[command])})"
        )


def run(args: argparse.Namespace) -> int:
    check_targets(args.command, list(args.names))
    enter_out_dir(args.out_dir)
    output_folder(args.results)  # before the first plan
    config = PaperConfig(
        results=Path(args.results),
        figures=Path(args.out),
        scenarios=Path(args.scenarios),
        report=Path(args.report),
        backend=backend_of(args, False),
        workers=args.workers,
        progress=not args.no_progress,
        notify=say_compiling,
    )
    spent: dict[str, float] = {}
    start = time.perf_counter()
    for path in build(config, list(args.names or GROUPS[args.command]), spent):
        print(f"wrote {path}", file=sys.stderr)
    if args.command == "reproduce" and not args.names:  # the whole run: what it cost
        text = resources_text(
            "repro reproduce", time.perf_counter() - start, spent, config.results, args.workers
        )
        print(f"wrote {write_resources(config.figures, text)}", file=sys.stderr)
    return 0
