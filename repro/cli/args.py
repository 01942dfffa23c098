"""Argument types and output checks shared by the commands."""

from __future__ import annotations

import argparse
import math
import os
import shlex
import sys
from collections.abc import Callable
from pathlib import Path

from ..atomic import STDOUT, shown, written_through
from ..errors import ReproError
from ..numbers import read_float, read_int
from ..planners.catalogue import PAPER_PLANNERS, canonical, planner_names
from ..planners.problem import MAX_MOVED, WRIST
from ..runs.bounds import MAX_TIME_LIMIT, SEED_END, WORKERS_PER_CORE
from ..runs.choice import ArmChoice
from ..scenarios.spec import PUMA, is_arm_scenario, read_spec
from ..world import BACKENDS


def _integer_at_least(text: str, lo: int, hi: int | None = None) -> int:
    try:
        value = read_int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < lo:
        raise argparse.ArgumentTypeError(f"must be >= {lo}, got {value}")
    if hi is not None and value > hi:
        raise argparse.ArgumentTypeError(f"must be <= {hi}, got {value}")
    return value


def seed(text: str) -> int:
    """A seed: an integer in [0, 2**31 - 2] (:data:`repro.runs.bounds.SEED_END`)."""
    return _integer_at_least(text, 0, SEED_END - 1)


def positive_int(text: str) -> int:
    """An integer >= 1."""
    return _integer_at_least(text, 1)


def int_in(lo: int, hi: int) -> Callable[[str], int]:
    """The argument type of an integer in [lo, hi]."""

    def read(text: str) -> int:
        return _integer_at_least(text, lo, hi)

    read.__name__ = f"integer in [{lo}, {hi}]"
    return read


def positive_float(text: str, hi: float = math.inf) -> float:
    """A positive finite number (at most ``hi``)."""
    try:
        value = read_float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text}")
    if value > hi:
        raise argparse.ArgumentTypeError(f"must be at most {hi:g}, got {text}")
    return value


def float_up_to(hi: float) -> Callable[[str], float]:
    """The argument type of a positive finite number at most ``hi``."""

    def read(text: str) -> float:
        return positive_float(text, hi)

    read.__name__ = f"number in (0, {hi:g}]"
    return read


def _nearest_existing(p: Path) -> Path:
    """``p`` itself or its nearest ancestor that exists (``.`` for a relative path)."""
    for q in (p, *p.parents):
        if q.exists():
            return q
    return Path(".")


def _writable_folder(path: str, folder: Path, what: str) -> None:
    """Refuse when ``folder`` cannot be made or written: its nearest existing ancestor
    must be a writable folder (missing folders are created when the output is written)."""
    base = _nearest_existing(folder)
    if not base.is_dir():
        kind = "a file" if base.is_file() else "a FIFO or device"
        if base == Path(path):
            raise ReproError(f"{shown(path)}: is {kind}, not a folder; {what}")
        raise ReproError(f"{shown(path)}: {shown(base)} is {kind}, not a folder; {what}")
    if not os.access(base, os.W_OK | os.X_OK):
        raise ReproError(f"{shown(path)}: the folder {shown(base)} is not writable; {what}")


def output_folder(path: str) -> None:
    """Refuse an output folder that cannot be written or created, before any work is done
    (a missing one is created, with its parents, when the first file is written)."""
    _writable_folder(path, Path(path), "give another output folder")


def output_path(path: str | None) -> None:
    """Refuse an output path that cannot be written, before any work is done (missing
    folders on the way are created when the file is written).  What is written through
    (``-``, a device, a FIFO) needs only to be writable; a symbolic link is judged by its
    target."""
    if path is None or path == STDOUT:
        return
    if str(path) == "":
        raise ReproError("an empty output path; give a file name")
    if written_through(path):
        if not os.access(path, os.W_OK):
            raise ReproError(f"{shown(path)}: not writable; give another output file")
        return
    p = Path(os.path.realpath(path)) if Path(path).is_symlink() else Path(path)
    if p.is_dir():
        raise ReproError(f"{shown(path)}: is a folder; give a file name")
    if p.exists() and not os.access(p, os.W_OK):
        raise ReproError(f"{shown(path)}: the file is read-only; give another output file")
    _writable_folder(path, p.parent, "give another output file")


PICTURES = (".png", ".gif", ".pdf", ".svg", ".jpg", ".jpeg")
"""Suffixes of pictures, which a JSON output is not."""


def json_output(path: str | None, command: str) -> None:
    """:func:`output_path` for a JSON output, refusing a picture's name: ``repro plan
    --out p.png`` once wrote JSON into ``p.png``."""
    if path is not None and Path(path).suffix.lower() in PICTURES:
        stem = Path(path).with_suffix(".json")
        raise ReproError(
            f"--out {shown(path)}: repro {command} writes its plan as JSON; give "
            f"{shown(stem)}, then draw it with repro show {shown(stem)} --out {shown(path)}"
        )
    output_path(path)


class Once(argparse.Action):
    """An option that may be given once: a second one is refused with ``hint``."""

    def __init__(self, *args, hint: str = "", **kwargs) -> None:
        self.hint = hint
        super().__init__(*args, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        if getattr(namespace, f"_{self.dest}_given", False):
            parser.error(f"{option_string} given twice{self.hint}")
        setattr(namespace, f"_{self.dest}_given", True)
        setattr(namespace, self.dest, values)


def add_planner(p: argparse.ArgumentParser, paper_only: bool = True, twice: str = "") -> None:
    """--planner with the registry's names (the paper's two, or every planner, plug-ins
    included, as installed when the parser is built); ``twice``: the hint of the error
    when it is given twice (empty: the last one given counts)."""
    names = PAPER_PLANNERS if paper_only else planner_names()
    extra = {"action": Once, "hint": twice} if twice else {}
    aliases = "" if paper_only else "; OMPL's own names (RRTConnect, KPIECE1, ...) also do"
    p.add_argument(
        "--planner",
        choices=names,
        type=canonical,
        default="improved",
        help=f"which method (default improved{aliases})",
        **extra,
    )


def planner_list(text: str, option: str = "--planners") -> list[str]:
    """Comma-separated planner names, each known (built in or plug-in) and given once;
    :class:`ReproError` otherwise."""
    names = [canonical(p.strip()) for p in text.split(",") if p.strip()]
    known = planner_names()
    if not names:
        raise ReproError(
            f"{option} {text!r}: names no planner; give one or more of {', '.join(known)}, "
            "comma-separated"
        )
    for name in names:
        if name not in known:
            raise ReproError(f"{option}: unknown planner {name!r}; use {', '.join(known)}")
        if names.count(name) > 1:
            raise ReproError(f"{option}: {name!r} is given twice")
    return names


def time_limit(text: str) -> float:
    """--time-limit: seconds in (0, 3600]."""
    return positive_float(text, MAX_TIME_LIMIT)


def add_time_limit(p: argparse.ArgumentParser) -> None:
    """--time-limit SECONDS: one plan's limit (a plug-in has 60 s without it)."""
    p.add_argument(
        "--time-limit",
        type=time_limit,
        default=0.0,
        metavar="SECONDS",
        help="stop a plan after this many seconds, in (0, 3600], and record it as failed "
        "with reason 'time limit' (the run goes on). Default: 60 s for a plug-in planner, "
        "which plans in a process of its own; none for the built-ins, which their step and "
        "jump-out budgets bound",
    )


def add_backend(p: argparse.ArgumentParser, default: str, text: str) -> None:
    """--backend, one of the PUMA560's worlds (``default`` when it is not given, read by
    :func:`backend_of`; another arm has one world and refuses the option)."""
    p.add_argument("--backend", choices=BACKENDS, default=None, help=text)
    p.set_defaults(backend_default=default)


def backend_of(args: argparse.Namespace, other_arm: bool) -> str | None:
    """The backend the command plans on: ``--backend`` or the command's default for the
    PUMA560; None for another arm, which refuses ``--backend`` (however it was typed)."""
    if not other_arm:
        return args.backend or args.backend_default
    if args.backend is not None:
        raise ReproError(
            f"--backend {args.backend}: chooses the PUMA560's collision world; another arm "
            "plans among its scenario's exact primitives (leave --backend out)"
        )
    return None


def workers(text: str) -> int:
    """--workers: an integer >= 1, capped (with a one-line note on stderr) at
    :data:`repro.runs.bounds.WORKERS_PER_CORE` per core."""
    value = positive_int(text)
    cap = WORKERS_PER_CORE * (os.cpu_count() or 1)
    if value > cap:
        print(
            f"repro: note: --workers {value} capped at {cap} ({WORKERS_PER_CORE} per core)",
            file=sys.stderr,
        )
    return min(value, cap)


def add_pool(p: argparse.ArgumentParser, dask: bool = True) -> None:
    """--workers, --scheduler and --no-progress of the runner."""
    p.add_argument(
        "--workers",
        type=workers,
        default=None,
        help="parallel planning processes (default: number of cores; at most 4 per core, "
        "and never more than there are plans to make)",
    )
    if dask:
        p.add_argument(
            "--scheduler",
            default=None,
            metavar="ADDRESS",
            help="run on an existing Dask scheduler, e.g. tcp://10.0.0.5:8786",
        )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def add_keep_paths(p: argparse.ArgumentParser, results: str) -> None:
    """--keep-paths of a command writing the results file ``results``."""
    p.add_argument(
        "--keep-paths",
        action="store_true",
        help="also store each plan's path (joints, control point's points) in the results, "
        f"so that `repro show {results} --index N --out FILE.png` can draw it (records "
        "already there from a run without it keep none)",
    )


def printable(text: str) -> str:
    """``text`` with the bytes an argument or file name may hold that are not UTF-8 (a
    ``surrogateescape``'d byte) shown as ``\\xNN``, so that it can be written anywhere."""
    return text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")


def command_line(name: str) -> str:
    """The command as typed, for the record in an output file (bytes that are not UTF-8
    shown as ``\\xNN``)."""
    return printable(f"repro {name} " + " ".join(shlex.quote(a) for a in sys.argv[2:]))


def arm_choice(args: argparse.Namespace) -> tuple[ArmChoice, bool]:
    """The arm a study plans on, from --robot, --wrist and --moved-joints, and whether it
    is another arm than the PUMA560 (named, or the scenarios' own: arm scenarios)."""
    robot = args.robot or ""
    choice = ArmChoice(robot, getattr(args, "wrist", "goal"), args.moved_joints)
    specs = [str(f) for s in args.scenarios for f in _scenario_files(s)]
    kinds = {is_arm_scenario(read_spec(s)) for s in specs}
    if not robot and kinds == {True, False}:
        raise ReproError(
            "the scenarios mix arm scenarios and the PUMA560's; give --robot ARM to pose the "
            "PUMA's to that arm, or run them apart"
        )
    return choice, robot not in ("", PUMA) or kinds == {True}


def _scenario_files(spec: str) -> list[Path | str]:
    p = Path(spec)
    return sorted(p.glob("*.toml")) if p.is_dir() else [spec]


def add_arm_options(
    p: argparse.ArgumentParser, wrist: str | None = "goal", robot: bool = True
) -> None:
    """--robot (unless ``robot`` is false), --moved-joints and --wrist (default ``wrist``:
    ``goal``, or ``both`` to run each reading; None: no --wrist): another arm than the
    PUMA560 (:func:`repro.planners.lattice_walk.plan_on_chain`)."""
    if robot:
        p.add_argument(
            "--robot",
            default=None,
            metavar="ARM|FILE.urdf|FILE.toml",
            help="the arm: puma560 (Table 1), ur5, panda, iiwa, a URDF of revolute joints "
            "(its <sphere> collisions, else spheres along its links) or a DH table "
            "(standard or modified, repro/robot/dh.py). Default: the scenario's own arm. "
            "Another arm plans an arm scenario (robot, joint start and goal, primitives: "
            "scenarios/mbm/ROBOT/...) or one of the PUMA's: its scene placed at the arm's "
            "joint 1, its goal for the arm's control point, from the arm's zero configuration",
        )
    p.add_argument(
        "--moved-joints",
        type=int_in(0, MAX_MOVED),
        default=0,
        metavar="K",
        help=f"another arm: the joints the paper's lattice moves, 1-{MAX_MOVED} (default 0: "
        "the arm's default, UR5 3, Panda and iiwa 4, else 3)",
    )
    if wrist is None:
        return
    both = wrist == "both"
    p.add_argument(
        "--wrist",
        choices=(*WRIST, "both") if both else WRIST,
        default=wrist,
        help="another arm: the joints off the lattice turn to their goal values first (goal)"
        " or stay at their start values until the last move (start)"
        + ("; both (default) runs the paper's planners under each" if both else " (default goal)"),
    )
