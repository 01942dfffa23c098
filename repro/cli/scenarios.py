"""``repro scenarios`` and ``repro urdf``: write generated inputs."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tqdm import tqdm

from ..atomic import shown
from ..errors import ReproError
from ..robot.model import DEFAULT_LINK_RADIUS
from ..robot.urdf import DEFAULT_OUT, MAX_LINK_RADIUS, write_urdf
from ..scenarios.families import FAMILIES, TABLE_FAMILY
from ..scenarios.generator import (
    MAX_BALLS,
    MAX_COUNT,
    TABLE_SETS,
    check_request,
    write_random,
    write_set,
)
from ..scenarios.mbm import read_problems, write_sets
from .args import float_up_to, int_in, output_folder, output_path, positive_int, seed
from .commands import HELP

LIST_UP_TO = 20
"""Up to this many scenarios each written file is listed; more get a progress bar."""


def register(sub) -> None:
    p = sub.add_parser(
        "scenarios",
        help=HELP["scenarios"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Write seeded scenarios of one of two families (see "
        "repro/scenarios/families.py for their documented ranges):\n\n"
        + "".join(f"  {n:<11} {f.summary}\n" for n, f in FAMILIES.items())
        + "\nTables 5-7 come from the paper-like family.\n\n"
        "  repro scenarios table5 --seed 2020        the six one-ball scenarios of Table 5\n"
        "  repro scenarios table7 --family head-on   the head-on set, into scenarios/head-on/\n"
        "  repro scenarios random --balls 3 --count 20 --out my-scenarios\n\n"
        "The same seed gives the same files, byte for byte.\n\n"
        "import-mbm converts MotionBenchMaker's problems (a tarball of MoveIt scenes and\n"
        "requests, as VAMP ships them) into arm scenarios, OUT/SET/SET-NNNN.toml:\n\n"
        "  repro scenarios import-mbm ur5/problems.tar.bz2 --robot ur5 --out mbm/ur5",
    )
    p.add_argument(
        "set",
        choices=(*TABLE_SETS, "random", "import-mbm"),
        metavar="SET",
        help="table5, table6, table7, random or import-mbm",
    )
    p.add_argument(
        "tarball", nargs="?", default=None, metavar="TARBALL", help="import-mbm: the problems"
    )
    p.add_argument("--robot", default=None, help="import-mbm: ur5 or panda")
    p.add_argument(
        "--family",
        choices=tuple(FAMILIES),
        default=None,
        help=f"scenario family (default {TABLE_FAMILY})",
    )
    p.add_argument("--seed", type=seed, default=None, help="generator seed (default 2020)")
    p.add_argument(
        "--count",
        type=int_in(1, MAX_COUNT),
        default=None,
        help=f"how many scenarios, 1 to {MAX_COUNT} (default 6)",
    )
    most = ", ".join(f"{n} for {f}" for f, n in MAX_BALLS.items())
    p.add_argument(
        "--balls",
        type=positive_int,
        default=None,
        help=f"balls per scenario (random only): 1 to {most}",
    )
    p.add_argument(
        "--out",
        default="scenarios",
        help="output folder (default scenarios; table sets go in OUT/SET/, or "
        "OUT/FAMILY/SET/ for a family other than paper-like; import-mbm's in "
        "OUT/mbm/ROBOT/SET/ by default, else OUT/SET/)",
    )
    p.add_argument(
        "--prefix",
        default=None,
        help="name prefix of random scenarios: letters, digits, '.', '_', '-' (default random)",
    )
    p.set_defaults(func=run_scenarios)
    _register_urdf(sub)


def run_import_mbm(args: argparse.Namespace) -> int:
    """``repro scenarios import-mbm TARBALL --robot R --out DIR``."""
    given = [
        f
        for f, v in (
            ("--family", args.family),
            ("--seed", args.seed),
            ("--count", args.count),
            ("--balls", args.balls),
            ("--prefix", args.prefix),
        )
        if v is not None
    ]
    if given:
        raise ReproError(f"{given[0]} does not apply to import-mbm; drop it")
    if args.tarball is None or args.robot is None:
        raise ReproError("repro scenarios import-mbm: give TARBALL and --robot ur5|panda")
    out = Path(args.out) / "mbm" / args.robot if args.out == "scenarios" else Path(args.out)
    output_folder(str(out))
    converted = read_problems(args.tarball, args.robot)
    paths = write_sets(converted, out)
    sets = ", ".join(f"{c.name} ({len(c.scenarios)})" for c in converted)
    print(
        f"wrote {len(paths)} scenarios of {args.robot} into {shown(str(out))}/: {sets}",
        file=sys.stderr,
    )
    return 0


def _register_urdf(sub) -> None:
    p = sub.add_parser(
        "urdf",
        help=HELP["urdf"],
        description="Write the PUMA560 URDF generated from Table 1 (repro/robot/model.py). "
        "The committed file uses the default link radius; a test fails when it is stale.",
    )
    p.add_argument(
        "--out",
        default=str(DEFAULT_OUT),
        help=f"output path, folders created if missing (default: {DEFAULT_OUT} "
        "under the current folder)",
    )
    p.add_argument(
        "--link-radius",
        type=float_up_to(MAX_LINK_RADIUS),
        default=DEFAULT_LINK_RADIUS,
        help=f"capsule radius of the links, m, at most {MAX_LINK_RADIUS:g} "
        f"(default {DEFAULT_LINK_RADIUS})",
    )
    p.set_defaults(func=run_urdf)


def run_scenarios(args: argparse.Namespace) -> int:
    output_folder(args.out)
    if args.set == "import-mbm":
        return run_import_mbm(args)
    if args.tarball is not None or args.robot is not None:
        raise ReproError("TARBALL and --robot apply to `repro scenarios import-mbm` only")
    args.family = TABLE_FAMILY if args.family is None else args.family
    args.seed = 2020 if args.seed is None else args.seed
    args.count = 6 if args.count is None else args.count
    if args.set in TABLE_SETS:
        for flag, value in (("--balls", args.balls), ("--prefix", args.prefix)):
            if value is not None:
                raise ReproError(f"{flag} applies to `repro scenarios random` only; drop it")
        check_request(args.count, args.family)
        out = Path(args.out)
        folder = out / args.set if args.family == TABLE_FAMILY else out / args.family / args.set
        with _Progress(args.count) as report:
            write_set(folder, args.set, args.count, args.seed, args.family, report)
    else:
        if args.balls is None:
            raise ReproError("repro scenarios random: give --balls N (how many per scenario)")
        if args.prefix == "":
            raise ReproError("--prefix: an empty prefix; give one, or leave it out (random)")
        check_request(args.count, args.family, args.balls)
        with _Progress(args.count) as report:
            write_random(
                Path(args.out),
                args.balls,
                args.count,
                args.seed,
                args.prefix or "random",
                args.family,
                report,
            )
    return 0


class _Progress:
    """Lists each written file, or for many a progress bar on stderr and one line at the end."""

    def __init__(self, count: int) -> None:
        self.count, self.last, self.bar = count, None, None

    def __enter__(self):
        if self.count > LIST_UP_TO:
            self.bar = tqdm(total=self.count, desc="scenarios", unit="file", file=sys.stderr)
        return self

    def __call__(self, path: Path) -> None:
        self.last = path
        if self.bar is None:
            print(f"wrote {shown(path)}", file=sys.stderr)
        else:
            self.bar.update()

    def __exit__(self, *exc) -> None:
        if self.bar is not None:
            self.bar.close()
            if self.last is not None:
                print(
                    f"wrote {self.bar.n} scenarios into {shown(self.last.parent)}", file=sys.stderr
                )


def run_urdf(args: argparse.Namespace) -> int:
    output_path(args.out)
    path = write_urdf(args.out, link_radius=args.link_radius)
    print(f"wrote {shown(path)}", file=sys.stderr)
    return 0
