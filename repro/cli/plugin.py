"""``repro plugin new NAME``: a plug-in planner's distribution, written from a template."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..atomic import shown
from ..planners.catalogue import planner_names
from ..toolkit.template import check_name, module_name, write_template
from .commands import HELP, Parser


def register(sub) -> None:
    p = sub.add_parser(
        "plugin",
        help=HELP["plugin"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plug-in planners: distributions that register a planner under the\n"
        "entry-point group repro.planners (docs/plugins.md).\n\n"
        "  repro plugin new my-rrt\n"
        "  pip install -e my-rrt\n"
        "  repro compare paper-5.1 paper-5.2 --planners improved,my-rrt --out c",
    )
    verbs = p.add_subparsers(dest="verb", metavar="VERB", parser_class=Parser)
    verbs.required = True
    new = verbs.add_parser(
        "new",
        help="write a plug-in's distribution (pyproject.toml, the planner, a README)",
        description="Write the distribution of plug-in planner NAME into the folder NAME\n"
        "(or --folder): a pyproject.toml registering the entry point, a module whose\n"
        "solve() is a small RRT built on repro.toolkit, and a README.  Install it with\n"
        "`pip install -e NAME` into repro's environment.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    new.add_argument(
        "name", metavar="NAME", help="the planner's name: lower-case words and hyphens"
    )
    new.add_argument(
        "--folder", default=None, metavar="DIR", help="where to write it (default: ./NAME; new)"
    )
    new.set_defaults(func=run_new)


def run_new(args: argparse.Namespace) -> int:
    check_name(args.name, planner_names())
    folder = Path(args.folder or args.name)
    written = write_template(folder, args.name)
    print(
        f"wrote {shown(folder)}/ ({', '.join(p.name for p in written)}): the planner "
        f"{args.name!r} in {module_name(args.name)}.py; install it with "
        f"`pip install -e {shown(folder)}`",
        file=sys.stderr,
    )
    return 0
