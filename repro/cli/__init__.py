"""The ``repro`` command line.  Library code raises; this package prints and picks exit
codes.  Each command group lives in its own module and registers its own subparser.

Exit codes: 0 success, 1 planning failed (the result is still written), 2 bad input,
130 interrupted (SIGINT or SIGTERM; finished plans are kept).
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
from collections.abc import Sequence

from ..errors import ReproError
from ..runs.workers import STOP_SIGNALS
from . import bench, build, check, compare, identify, plan, scenarios, show, sweep
from .args import Parser

DESCRIPTION = """\
Reproduction of Zhao & Lv (2020), "Improved Manipulator Obstacle Avoidance Path Planning
Based on Potential Field Method": the PUMA560 in a headless PyBullet world, the paper's
improved APF planner and the commonly used APF+RRT method.

SCENARIO is a TOML file or the name of a built-in scenario (paper-5.1, paper-5.2).
Run `repro COMMAND --help` for the options of each command."""

COMMANDS = (check, plan, show, build, identify, bench, sweep, compare, scenarios)
"""The modules that register commands, in the order ``repro --help`` lists them."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = Parser(
        prog="repro", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for module in COMMANDS:
        module.register(sub)
    return parser


def _interrupted(signum, frame) -> None:
    raise KeyboardInterrupt


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``repro`` console script.  SIGINT and SIGTERM stop a command
    (also when it was started with SIGINT ignored, as a shell script's ``&`` starts it):
    finished work is kept, the exit code is 130."""
    try:
        parser = build_parser()  # reads the installed plug-in planners
    except ReproError as exc:
        print(f"repro: error: {exc}", file=sys.stderr)
        return 2
    args = parser.parse_args(argv)
    here = threading.current_thread() is threading.main_thread()
    before = {s: signal.signal(s, _interrupted) for s in STOP_SIGNALS} if here else {}
    cwd = os.getcwd()  # --out-dir moves into its folder for the command's duration
    try:
        return int(args.func(args))
    except ReproError as exc:
        print(f"repro: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # an output that cannot be written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"repro: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("repro: interrupted", file=sys.stderr)
        return 130
    finally:
        os.chdir(cwd)
        for s, handler in before.items():
            signal.signal(s, signal.SIG_DFL if handler is None else handler)


def entry() -> None:
    """The console script: run :func:`main`, then exit quietly with its code."""
    sys.exit(main())


if __name__ == "__main__":
    entry()
