"""``repro scenarios`` and ``repro urdf``: write generated inputs."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import ReproError
from ..robot.model import DEFAULT_LINK_RADIUS
from ..robot.urdf import URDF_PATH, write_urdf
from ..scenarios.families import FAMILIES, TABLE_FAMILY
from ..scenarios.generator import TABLE_SETS, write_random, write_set
from .args import seed


def register(sub) -> None:
    p = sub.add_parser(
        "scenarios",
        help="generate comparison scenarios (Tables 5-7 sets or random ones)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Write seeded scenarios of one of two families (see "
        "repro/scenarios/families.py for their documented ranges):\n\n"
        + "".join(f"  {n:<11} {f.summary}\n" for n, f in FAMILIES.items())
        + "\nTables 5-7 come from the paper-like family.\n\n"
        "  repro scenarios table5 --seed 2020        the six one-ball scenarios of Table 5\n"
        "  repro scenarios table7 --family head-on   the head-on set, into scenarios/head-on/\n"
        "  repro scenarios random --balls 3 --count 20 --out my-scenarios\n\n"
        "The same seed gives the same files, byte for byte.",
    )
    p.add_argument(
        "set",
        choices=(*TABLE_SETS, "random"),
        metavar="SET",
        help="table5, table6, table7 or random",
    )
    p.add_argument(
        "--family",
        choices=tuple(FAMILIES),
        default=TABLE_FAMILY,
        help=f"scenario family (default {TABLE_FAMILY})",
    )
    p.add_argument("--seed", type=seed, default=2020, help="generator seed (default 2020)")
    p.add_argument("--count", type=int, default=6, help="how many scenarios (default 6)")
    p.add_argument("--balls", type=int, default=None, help="balls per scenario (random only)")
    p.add_argument(
        "--out",
        default="scenarios",
        help="output folder (default scenarios; table sets go in OUT/SET/, or "
        "OUT/FAMILY/SET/ for a family other than paper-like)",
    )
    p.add_argument("--prefix", default="random", help="name prefix of random scenarios")
    p.set_defaults(func=run_scenarios)

    p = sub.add_parser(
        "urdf",
        help="regenerate urdf/puma560.urdf from the DH table",
        description="Write the PUMA560 URDF generated from Table 1 (repro/robot/model.py). "
        "The committed file uses the default link radius; a test fails when it is stale.",
    )
    p.add_argument("--out", default=None, help="output path (default: urdf/puma560.urdf)")
    p.add_argument(
        "--link-radius",
        type=float,
        default=DEFAULT_LINK_RADIUS,
        help=f"capsule radius of the links, m (default {DEFAULT_LINK_RADIUS})",
    )
    p.set_defaults(func=run_urdf)


def run_scenarios(args: argparse.Namespace) -> int:
    if args.set in TABLE_SETS:
        out = Path(args.out)
        folder = out / args.set if args.family == TABLE_FAMILY else out / args.family / args.set
        paths = write_set(folder, args.set, args.count, args.seed, args.family)
    else:
        if args.balls is None or args.balls < 1:
            raise ReproError("repro scenarios random: give --balls N (N >= 1)")
        paths = write_random(
            Path(args.out), args.balls, args.count, args.seed, args.prefix, args.family
        )
    for p in paths:
        print(f"wrote {p}", file=sys.stderr)
    return 0


def run_urdf(args: argparse.Namespace) -> int:
    path = write_urdf(args.out or URDF_PATH, link_radius=args.link_radius)
    print(f"wrote {path}", file=sys.stderr)
    return 0
