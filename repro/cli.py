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


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    from .urdf import DEFAULT_LINK_RADIUS

    parser = argparse.ArgumentParser(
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
    p.add_argument("--seed", type=int, default=0, help="seed of the planner's rng (default 0)")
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
    except KeyboardInterrupt:
        print("repro: interrupted", file=sys.stderr)
        return 130


def entry() -> None:
    """The console script: run :func:`main`, then exit quietly with its code."""
    sys.exit(main())


if __name__ == "__main__":
    entry()
