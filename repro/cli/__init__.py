"""The ``repro`` command line.  Library code raises; this package prints and picks exit
codes.  Each command group lives in its own module and registers its own subparser.

Exit codes: 0 success, 1 planning failed (the result is still written), 2 bad input,
130 interrupted (SIGINT or SIGTERM; finished plans are kept).
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import threading
from collections.abc import Callable, Sequence

from ..errors import ReproError
from ..runs.stop import STOP_SIGNALS
from .commands import HELP, MODULES, Parser

DESCRIPTION = """\
Reproduction of Zhao & Lv (2020), "Improved Manipulator Obstacle Avoidance Path Planning
Based on Potential Field Method": the PUMA560 in a headless PyBullet world, the paper's
improved APF planner and the commonly used APF+RRT method.

SCENARIO is a TOML file or the name of a built-in scenario (paper-5.1, paper-5.2).
Run `repro COMMAND --help` for the options of each command."""


def _command(argv: Sequence[str]) -> str | None:
    """The command named in ``argv``: its first word that is not an option."""
    for word in argv:
        if not word.startswith("-"):
            return word if word in MODULES else None
    return None


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser.  Only the module of the command named in ``argv`` is imported
    and registers its full parser (``argv`` None: every command's); the others are listed
    by name and help alone (:mod:`.commands`), so that ``repro --help`` imports nothing
    heavy (the commands of the named module come first in its list)."""
    parser = Parser(
        prog="repro", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    if argv is None:
        wanted = list(dict.fromkeys(MODULES.values()))
    else:
        name = _command(argv)
        wanted = [MODULES[name]] if name else []
    for module in wanted:
        importlib.import_module(f"{__name__}.{module}").register(sub)
    for name in MODULES:
        if name not in sub.choices:
            sub.add_parser(name, help=HELP[name], add_help=False)
    return parser


def _runner(args: argparse.Namespace) -> Callable[[argparse.Namespace], int]:
    """The function that runs the parsed command: ``args.func``, or for a command whose
    parser module is light, its ``check`` of the arguments first, then the function that
    ``args.func`` names as ``"module:function"`` of this package, imported only then."""
    if callable(args.func):
        return args.func
    getattr(args, "check", lambda _: None)(args)
    module, name = args.func.split(":")
    return getattr(importlib.import_module(f"{__name__}.{module}"), name)


def _interrupted(signum, frame) -> None:
    raise KeyboardInterrupt


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``repro`` console script.  SIGINT and SIGTERM stop a command
    (also when it was started with SIGINT ignored, as a shell script's ``&`` starts it):
    finished work is kept, the exit code is 130."""
    argv = sys.argv[1:] if argv is None else list(argv)
    for stream in (sys.stdout, sys.stderr):  # a name in any encoding prints, never raises
        if hasattr(stream, "reconfigure"):
            stream.reconfigure(errors="backslashreplace")
    try:
        parser = build_parser(argv)  # a command's parser reads the installed plug-ins
    except ReproError as exc:
        print(f"repro: error: {exc}", file=sys.stderr)
        return 2
    args = parser.parse_args(argv)
    here = threading.current_thread() is threading.main_thread()
    before = {s: signal.signal(s, _interrupted) for s in STOP_SIGNALS} if here else {}
    cwd = os.getcwd()  # --out-dir moves into its folder for the command's duration
    try:
        return int(_runner(args)(args))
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
    """The console script: run :func:`main`, flush its output, then end the process with
    its code at once.  Every command has finished its work, stopped its pools and written
    its files (atomically) before :func:`main` returns, so the interpreter's teardown is
    skipped: freeing every module, numba's compiled kernels and PyBullet's client took
    about 0.2 s of every command's answer."""
    code = main()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (BrokenPipeError, ValueError):  # a reader that left, or a closed stream
            pass
    os._exit(code)


if __name__ == "__main__":
    entry()
