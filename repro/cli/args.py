"""Argument types and output checks shared by the commands."""

from __future__ import annotations

import argparse
import math
import shlex
import sys
from pathlib import Path

from ..errors import ReproError
from ..planners.registry import PAPER_PLANNERS, PLANNERS
from ..world import BACKENDS


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit 2), like every other bad input."""

    def error(self, message: str):
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(2)


def _integer_at_least(text: str, lo: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < lo:
        raise argparse.ArgumentTypeError(f"must be >= {lo}, got {value}")
    return value


def seed(text: str) -> int:
    """A seed: an integer >= 0."""
    return _integer_at_least(text, 0)


def positive_int(text: str) -> int:
    """An integer >= 1."""
    return _integer_at_least(text, 1)


def positive_float(text: str) -> float:
    """A positive finite number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text}")
    return value


def output_folder(path: str) -> None:
    """Refuse a missing output folder before any work is done."""
    if not Path(path).is_dir():
        raise ReproError(f"{path}: no such folder; create it first")


def output_path(path: str | None) -> None:
    """Refuse an output path that cannot be written, before any work is done."""
    if path is None:
        return
    p = Path(path)
    if p.is_dir():
        raise ReproError(f"{path}: is a folder; give a file name")
    if not p.parent.is_dir():
        raise ReproError(f"{path}: the folder {p.parent} does not exist")


def add_planner(p: argparse.ArgumentParser, paper_only: bool = True) -> None:
    """--planner with the registry's names (the paper's two, or every planner)."""
    names = PAPER_PLANNERS if paper_only else tuple(PLANNERS)
    p.add_argument(
        "--planner", choices=names, default="improved", help="which method (default improved)"
    )


def add_backend(p: argparse.ArgumentParser, default: str, text: str) -> None:
    """--backend, one of the worlds."""
    p.add_argument("--backend", choices=BACKENDS, default=default, help=text)


def add_pool(p: argparse.ArgumentParser, dask: bool = True) -> None:
    """--workers, --scheduler and --no-progress of the runner."""
    p.add_argument(
        "--workers",
        type=positive_int,
        default=None,
        help="parallel planning processes (default: number of cores)",
    )
    if dask:
        p.add_argument(
            "--scheduler",
            default=None,
            metavar="ADDRESS",
            help="run on an existing Dask scheduler, e.g. tcp://10.0.0.5:8786",
        )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def command_line(name: str) -> str:
    """The command as typed, for the record in an output file."""
    return f"repro {name} " + " ".join(shlex.quote(a) for a in sys.argv[2:])
