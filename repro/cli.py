"""The ``repro`` command line.  Library code raises; this module prints and picks exit codes.

Exit codes: 0 success, 1 planning failed (the result is still written), 2 bad input.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .errors import ReproError

DESCRIPTION = """\
Reproduction of Zhao & Lv (2020), "Improved Manipulator Obstacle Avoidance Path Planning
Based on Potential Field Method": the PUMA560 in a headless PyBullet world, the paper's
improved APF planner and the commonly used APF+RRT method.

SCENARIO is a TOML file or the name of a built-in scenario (paper-5.1, paper-5.2).
Run `repro COMMAND --help` for the options of each command."""


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit 2), like every other bad input."""

    def error(self, message: str):
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(2)


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def _positive_float(text: str) -> float:
    import math

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text}")
    return value


def _output_folder(path: str) -> None:
    from pathlib import Path

    if not Path(path).is_dir():
        raise ReproError(f"{path}: no such folder; create it first")


def _output_path(path: str | None) -> None:
    """Refuse an output path that cannot be written, before any work is done."""
    from pathlib import Path

    if path is None:
        return
    p = Path(path)
    if p.is_dir():
        raise ReproError(f"{path}: is a folder; give a file name")
    if not p.parent.is_dir():
        raise ReproError(f"{path}: the folder {p.parent} does not exist")


def _cmd_check(args: argparse.Namespace) -> int:
    from .scenario import load_scenario, summary

    print(summary(load_scenario(args.scenario)))
    return 0


def _cmd_urdf(args: argparse.Namespace) -> int:
    from .urdf import write_urdf

    path = (
        write_urdf(args.out, link_radius=args.link_radius)
        if args.out
        else write_urdf(link_radius=args.link_radius)
    )
    print(f"wrote {path}", file=sys.stderr)
    return 0


def _cmd_plan(args: argparse.Namespace) -> int:
    from .experiments import run_plan
    from .io import write_json_atomic
    from .params import parse_set_option
    from .scenario import load_scenario

    _output_path(args.out)
    scenario = load_scenario(args.scenario)
    overrides = parse_set_option(args.set or [])
    result = run_plan(scenario, args.planner, args.seed, args.backend, overrides)
    for w in result.warnings:
        print(f"repro: warning: {w}", file=sys.stderr)
    if args.out:
        write_json_atomic(args.out, result.to_json())
    status = "reached the goal" if result.success else f"FAILED: {result.reason}"
    print(
        f"{scenario.name} {result.planner} seed {result.seed} ({result.backend}): {status}; "
        f"s_sum {result.s_sum}, dtheta_sum {result.dtheta_sum:.4f} rad, "
        f"dx_sum {result.dx_sum:.4f} m, extreme points {result.extreme_points or 'none'}, "
        f"final distance {result.final_distance:.4f} m, {result.timing['plan_s'] * 1e3:.1f} ms",
        file=sys.stderr,
    )
    return 0 if result.success else 1


def _context(args: argparse.Namespace):
    from pathlib import Path

    from .reproduce import Context

    return Context(
        results=Path(args.results),
        figures=Path(args.out),
        scenarios=Path(args.scenarios),
        report=Path(args.report),
        backend=args.backend,
        workers=args.workers,
        progress=not args.no_progress,
    )


def _cmd_build(args: argparse.Namespace) -> int:
    from .reproduce import FIGURES, TABLES, TARGETS

    groups = {
        "figures": FIGURES,
        "tables": TABLES,
        "report": ("report",),
        "reproduce": FIGURES + TABLES + ("animations", "report"),
    }
    names = list(args.names or groups[args.command])
    for name in names:
        if name not in TARGETS:
            raise ReproError(f"unknown target {name!r}; known: {', '.join(TARGETS)}")
    ctx = _context(args)
    for name in names:
        for path in TARGETS[name](ctx):
            print(f"wrote {path}", file=sys.stderr)
    return 0


def _cmd_scenarios(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .generator import TABLE_SETS, write_random, write_set

    if args.set in TABLE_SETS:
        paths = write_set(Path(args.out) / args.set, args.set, args.count, args.seed)
    else:
        if args.balls is None or args.balls < 1:
            raise ReproError("repro scenarios random: give --balls N (N >= 1)")
        paths = write_random(Path(args.out), args.balls, args.count, args.seed, args.prefix)
    for p in paths:
        print(f"wrote {p}", file=sys.stderr)
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    import shlex
    import time
    from pathlib import Path

    from .benchmark import BENCH_PLANNERS, suite_tasks, write_figures, write_markdown
    from .sweep import read_done, run_sweep

    if args.suite != "obstacles":
        raise ReproError(f"unknown suite {args.suite!r}; use obstacles")
    n = args.n if args.n is not None else (10 if args.quick else 200)
    planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    for p in planners:
        if p not in BENCH_PLANNERS:
            raise ReproError(f"--planners: unknown planner {p!r}; use {', '.join(BENCH_PLANNERS)}")
    _output_path(args.report)
    _output_folder(args.figures)
    tasks = suite_tasks(
        n,
        args.seed,
        planners=planners,
        time_budget=args.time_budget,
        rrt_iterations=args.rrt_iterations,
    )
    out = Path(args.results) / f"bench-{args.suite}-n{n}-seed{args.seed}.jsonl"
    finished = read_done(out)
    new = sum(t.task_id not in finished for t in tasks)
    t0 = time.perf_counter()
    records = run_sweep(tasks, out, args.workers, args.scheduler, not args.no_progress)
    wall = time.perf_counter() - t0
    command = "repro bench " + " ".join(shlex.quote(a) for a in sys.argv[2:])
    md = write_markdown(records, Path(args.report), command.strip(), wall, n, new)
    figs = write_figures(records, Path(args.figures))
    for path in [out, md, *figs]:
        print(f"wrote {path}", file=sys.stderr)
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    import shlex
    from pathlib import Path

    from .sweep import (
        expand_scenarios,
        grid_tasks,
        parse_grid,
        parse_seeds,
        run_sweep,
        write_heatmap,
        write_sweep_markdown,
    )  # fmt: skip

    grid = parse_grid(args.param or [])
    _output_path(args.out)
    _output_path(args.markdown)
    _output_path(f"{args.figure}.png" if args.figure else None)
    scenarios = expand_scenarios(args.scenarios)
    tasks = grid_tasks(scenarios, grid, parse_seeds(args.seeds), args.planner, args.backend)
    records = run_sweep(tasks, Path(args.out), args.workers, args.scheduler, not args.no_progress)
    command = "repro sweep " + " ".join(shlex.quote(a) for a in sys.argv[2:])
    print(f"wrote {args.out} ({len(records)} tasks)", file=sys.stderr)
    if args.figure:
        title = f"{args.planner}: success rate over {len(scenarios)} scenarios"
        for p in write_heatmap(records, grid, Path(args.figure), title):
            print(f"wrote {p}", file=sys.stderr)
    if args.markdown:
        print(f"wrote {write_sweep_markdown(records, grid, Path(args.markdown), command.strip())}",
              file=sys.stderr)  # fmt: skip
    return 0


def _cmd_animate(args: argparse.Namespace) -> int:
    from .animate import animate
    from .experiments import run_plan, scenario_data
    from .params import parse_set_option
    from .scenario import load_scenario

    _output_path(args.out)
    scenario = load_scenario(args.scenario)
    result = run_plan(scenario, args.planner, args.seed, args.backend,
                      parse_set_option(args.set or []))  # fmt: skip
    data = result.to_json()
    data["scenario_data"] = scenario_data(scenario)
    path = animate(data, args.out, fps=args.fps, max_frames=args.frames)
    status = "reached the goal" if result.success else f"failed: {result.reason}"
    print(f"wrote {path} ({scenario.name}, {result.planner}, {status})", file=sys.stderr)
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    from .urdf import DEFAULT_LINK_RADIUS

    parser = Parser(
        prog="repro", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    p = sub.add_parser(
        "check",
        help="validate a scenario and print a summary",
        description="Load and validate a scenario (TOML file or built-in name) and print its "
        "balls (including those made from boxes by Sec. 3.1), the start wrist-centre position, "
        "the goal, their distance and the start's clearance.  Exit 0 when valid, 2 otherwise.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="TOML file or built-in scenario name")
    p.set_defaults(func=_cmd_check)

    p = sub.add_parser(
        "plan",
        help="plan a path with the improved planner or the baseline",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plan a path for SCENARIO and print a one-line summary on stderr.\n\n"
        "  improved  the paper's method (Sec. 4.2-4.3): dynamic virtual target, variable\n"
        "            rho0, invisible obstacle, BQGA + RRT extreme-point jump-out\n"
        "  baseline  the commonly used APF+RRT method (Sec. 5.3)\n\n"
        "Exit 0 when the goal is reached, 1 when planning failed (the result is still\n"
        "written), 2 for bad input.  Parameters (see repro/params.py and REPORT.md) can be\n"
        "overridden with --set, e.g. --set b=1.2 --set selection=eq17.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="TOML file or built-in scenario name")
    p.add_argument(
        "--planner",
        choices=("improved", "baseline"),
        default="improved",
        help="which method (default improved)",
    )
    p.add_argument("--seed", type=_seed, default=0, help="seed of the planner's rng (default 0)")
    p.add_argument(
        "--backend",
        choices=("bullet", "analytic"),
        default="bullet",
        help="collision world: PyBullet DIRECT (default) or the numpy one",
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a planner parameter (repeatable)",
    )
    p.add_argument("--out", metavar="FILE.json", help="write the full result as JSON")
    p.set_defaults(func=_cmd_plan)

    for name, text in (
        ("figures", "regenerate Figures 2-14 (figures/figNN.png and .pdf)"),
        ("tables", "regenerate Tables 4-7 (figures/tableN.md and .csv)"),
        ("report", "regenerate REPORT.md (the paper's numbers beside ours)"),
        ("reproduce", "all figures, tables and REPORT.md"),
    ):
        p = sub.add_parser(
            name,
            help=text,
            description=f"{text[0].upper()}{text[1:]}.  Plans are cached in the results folder, "
            "keyed by scenario, planner, seed, backend, parameters and the planning code; only "
            "missing plans are run (in a process pool, with a progress bar on stderr).  "
            "Targets: fig02 ... fig14, table4 ... table7, report.",
        )
        p.add_argument("names", nargs="*", metavar="TARGET", help="only these targets")
        p.add_argument("--results", default="results", help="result cache folder (default results)")
        p.add_argument("--out", default="figures", help="figure and table folder (default figures)")
        p.add_argument(
            "--scenarios",
            default="scenarios",
            help="folder of the table5/6/7 scenario sets (default scenarios)",
        )
        p.add_argument("--report", default="REPORT.md", help="report path (default REPORT.md)")
        p.add_argument(
            "--backend",
            choices=("bullet", "analytic"),
            default="bullet",
            help="collision world for the plans (default bullet)",
        )
        p.add_argument(
            "--workers",
            type=_positive_int,
            default=None,
            help="parallel planning processes (default: number of cores)",
        )
        p.add_argument("--no-progress", action="store_true", help="no progress bar")
        p.set_defaults(func=_cmd_build)

    p = sub.add_parser(
        "bench",
        help="benchmark the planners against OMPL's RRT-Connect (BENCHMARK.md)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Run a benchmark SUITE and write BENCHMARK.md and its figures.\n\n"
        "  obstacles  1-5 balls, N generated scenarios each, solved by the improved planner,\n"
        "             the baseline and RRT-Connect with and without simplification\n\n"
        "Success rates carry Wilson 95 % intervals; paired differences are taken on the\n"
        "scenarios both planners solved.  Plans stream to a JSON-lines file in --results\n"
        "and a re-run resumes where it stopped.  RRT-Connect needs repro[ompl].",
    )
    p.add_argument("suite", metavar="SUITE", help="obstacles")
    p.add_argument("--quick", action="store_true", help="10 scenarios per count (default 200)")
    p.add_argument("--n", type=_positive_int, default=None, help="scenarios per obstacle count")
    p.add_argument(
        "--seed", type=_seed, default=2020, help="scenario generator seed (default 2020)"
    )
    p.add_argument(
        "--planners",
        default="improved,baseline,rrtconnect,rrtconnect-simplify",
        help="comma-separated planners (default all four)",
    )
    p.add_argument(
        "--time-budget",
        type=_positive_float,
        default=10.0,
        help="wall-clock guard per RRT-Connect query, s (default 10)",
    )
    p.add_argument(
        "--rrt-iterations",
        type=_positive_int,
        default=5000,
        help="RRT-Connect iterations per query, its budget (default 5000)",
    )
    p.add_argument(
        "--workers", type=_positive_int, default=None, help="local processes (default: cores)"
    )
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run on an existing Dask scheduler, e.g. tcp://10.0.0.5:8786",
    )
    p.add_argument("--results", default="results", help="folder of the JSON-lines file")
    p.add_argument(
        "--report", default="BENCHMARK.md", help="Markdown output (default BENCHMARK.md)"
    )
    p.add_argument("--figures", default="figures", help="figure folder (default figures)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_bench)

    p = sub.add_parser(
        "sweep",
        help="parameter-sensitivity sweep with a success-rate heatmap",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plan every SCENARIO (names, .toml files or folders of them) for every\n"
        "combination of the --param values and every seed, and map the success rate.\n\n"
        "  repro sweep scenarios/table6 scenarios/table7 --param b=0.5,1,1.5 \\\n"
        "        --param link_radius=0.03,0.05 --seeds 0-2 --figure figures/sweep\n\n"
        "Each finished plan is appended to --out (JSON lines, flushed at once); running\n"
        "the same command again skips what is done, so a killed sweep resumes where it\n"
        "stopped.  --workers N runs N local processes; --scheduler ADDRESS sends the same\n"
        "tasks to a Dask cluster (start one with `dask scheduler` and `dask worker ADDRESS`\n"
        "on each machine; needs repro[dask]).  Results do not depend on where tasks ran.",
    )
    p.add_argument("scenarios", nargs="+", metavar="SCENARIO", help="names, files or folders")
    p.add_argument(
        "--param",
        action="append",
        metavar="KEY=V1,V2,...",
        help="a planner parameter and its values (repeatable); first = heatmap rows",
    )
    p.add_argument("--seeds", default="0", help="seeds, A-B or A,B,C (default 0)")
    p.add_argument("--planner", choices=("improved", "baseline"), default="improved")
    p.add_argument("--backend", choices=("bullet", "analytic"), default="analytic")
    p.add_argument("--out", default="results/sweep.jsonl", help="JSON-lines results file")
    p.add_argument("--figure", default=None, metavar="STEM", help="write STEM.png and STEM.pdf")
    p.add_argument("--markdown", default=None, metavar="FILE.md", help="write a Markdown table")
    p.add_argument(
        "--workers", type=_positive_int, default=None, help="local processes (default: cores)"
    )
    p.add_argument("--scheduler", default=None, metavar="ADDRESS", help="Dask scheduler address")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_sweep)

    p = sub.add_parser(
        "animate",
        help="animate a planned path (GIF or MP4)",
        description="Plan SCENARIO and write the arm's motion along the path, with the end "
        "path traced, as a GIF (Pillow) or MP4 (needs ffmpeg).  Headless.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="TOML file or built-in scenario name")
    p.add_argument("--planner", choices=("improved", "baseline"), default="improved")
    p.add_argument("--seed", type=_seed, default=0, help="planner seed (default 0)")
    p.add_argument("--backend", choices=("bullet", "analytic"), default="bullet")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="planner override")
    p.add_argument("--out", required=True, metavar="FILE.gif|FILE.mp4", help="output file")
    p.add_argument("--fps", type=_positive_int, default=12, help="frames per second (default 12)")
    p.add_argument(
        "--frames", type=_positive_int, default=60, help="at most this many frames (default 60)"
    )
    p.set_defaults(func=_cmd_animate)

    p = sub.add_parser(
        "scenarios",
        help="generate comparison scenarios (Tables 5-7 sets or random ones)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Write seeded scenarios of the kind of Sec. 5.1/5.2 (see repro/generator.py "
        "for the constraints).\n\n"
        "  repro scenarios table5 --seed 2020        the six one-ball scenarios of Table 5\n"
        "  repro scenarios random --balls 3 --count 20 --out my-scenarios\n\n"
        "The same seed gives the same files, byte for byte.",
    )
    p.add_argument(
        "set",
        choices=("table5", "table6", "table7", "random"),
        metavar="SET",
        help="table5, table6, table7 or random",
    )
    p.add_argument("--seed", type=_seed, default=2020, help="generator seed (default 2020)")
    p.add_argument("--count", type=int, default=6, help="how many scenarios (default 6)")
    p.add_argument("--balls", type=int, default=None, help="balls per scenario (random only)")
    p.add_argument(
        "--out",
        default="scenarios",
        help="output folder (default scenarios; table sets go in OUT/SET/)",
    )
    p.add_argument("--prefix", default="random", help="name prefix of random scenarios")
    p.set_defaults(func=_cmd_scenarios)

    p = sub.add_parser(
        "urdf",
        help="regenerate urdf/puma560.urdf from the DH table",
        description="Write the PUMA560 URDF generated from Table 1 (repro/kinematics.py). "
        "The committed file uses the default link radius; a test fails when it is stale.",
    )
    p.add_argument("--out", default=None, help="output path (default: urdf/puma560.urdf)")
    p.add_argument(
        "--link-radius",
        type=float,
        default=DEFAULT_LINK_RADIUS,
        help=f"capsule radius of the links, m (default {DEFAULT_LINK_RADIUS})",
    )
    p.set_defaults(func=_cmd_urdf)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``repro`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except ReproError as exc:
        print(f"repro: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # an output that cannot be written
        print(f"repro: error: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("repro: interrupted", file=sys.stderr)
        return 130


def entry() -> None:
    """The console script: run :func:`main`, then exit quietly with its code."""
    sys.exit(main())


if __name__ == "__main__":
    entry()
