"""``repro plan`` and ``repro animate``: their parsers and the checks of their arguments,
light (no planner, kernel or plotting imported), so that a mistyped argument is answered
at once; :mod:`.plan_run` plans once they pass."""

from __future__ import annotations

import argparse

from ..atomic import shown
from ..errors import ReproError
from ..planners.catalogue import CATALOGUE, plugin_names
from ..scenarios.spec import is_arm_scenario, is_other_arm, read_spec
from .args import (
    add_arm_options,
    add_backend,
    add_planner,
    add_time_limit,
    backend_of,
    json_output,
    output_path,
    positive_int,
    seed,
)
from .commands import HELP

_WIDTH = max(len(name) for name in CATALOGUE) + 2
_PLANNER_LINES = "\n".join(
    f"  {name:<{_WIDTH}}{spec.description}" for name, spec in CATALOGUE.items()
)


def planner_lines() -> str:
    """The built-in planners with their descriptions, then the installed plug-ins by name
    (entry-point group ``repro.planners``; not loaded to list them)."""
    plugins = plugin_names()
    if not plugins:
        return _PLANNER_LINES
    return f"{_PLANNER_LINES}\n  plug-ins (entry point repro.planners): {', '.join(plugins)}"


def register(sub) -> None:
    p = sub.add_parser(
        "plan",
        help=HELP["plan"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plan a path for SCENARIO and print a one-line summary on stderr.\n\n"
        f"{planner_lines()}\n\n"
        "Exit 0 when the goal is reached, 1 when planning failed (the result is still\n"
        "written), 2 for bad input.  Parameters (see repro/planners/params.py and REPORT.md)\n"
        "can be overridden with --set, e.g. --set b=1.2 --set selection=eq17.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="TOML file or built-in scenario name")
    add_planner(p, paper_only=False)
    p.add_argument("--seed", type=seed, default=0, help="seed of the planner's rng (default 0)")
    add_backend(
        p,
        "bullet",
        "collision world: bullet, PyBullet DIRECT (default: the reproduction's world, as "
        "figures and tables use it), or analytic, the compiled Table 2 test (the same plan, "
        "tested, about 8x faster; repro sweep's default)",
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a planner parameter (repeatable)",
    )
    p.add_argument(
        "--out",
        metavar="FILE.json",
        help="write the full result as JSON, with the scenario it was planned on "
        "(`repro show FILE.json --out FILE.png` draws it)",
    )
    add_time_limit(p)
    add_arm_options(p)
    p.set_defaults(func="plan_run:run_plan_command", check=check_plan)

    p = sub.add_parser(
        "animate",
        help=HELP["animate"],
        description="Plan SCENARIO and write the arm's motion along the path, with the end "
        "path traced, as a GIF (Pillow) or MP4 (needs ffmpeg).  Headless.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="TOML file or built-in scenario name")
    add_planner(p, paper_only=False)
    p.add_argument("--seed", type=seed, default=0, help="planner seed (default 0)")
    add_backend(p, "bullet", "collision world (default bullet)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="planner override")
    p.add_argument("--out", required=True, metavar="FILE.gif|FILE.mp4", help="output file")
    p.add_argument("--fps", type=positive_int, default=12, help="frames per second (default 12)")
    p.add_argument(
        "--frames", type=positive_int, default=60, help="at most this many frames (default 60)"
    )
    p.set_defaults(func="animate_run:run_animate", check=check_animate)


def check_plan(args: argparse.Namespace) -> None:
    """``repro plan``'s arguments, before anything heavy is imported: the output, the
    scenario (read into ``args.text``; whose arm, into ``args.other_arm``), the backend
    (``args.backend_name``) and the PUMA560's refusal of another arm's options."""
    json_output(args.out, "plan")
    args.text = read_spec(args.scenario)
    args.other_arm = is_other_arm(args.text, args.robot or "")
    args.backend_name = backend_of(args, args.other_arm)
    if not args.other_arm and (args.moved_joints or args.wrist != "goal"):
        raise ReproError(
            "--wrist and --moved-joints are for another arm than the PUMA560 (whose lattice "
            "moves joints 1-3, Sec. 4.3); leave them out"
        )


def check_animate(args: argparse.Namespace) -> None:
    """``repro animate``'s arguments, before anything heavy is imported: the output, the
    scenario (read into ``args.text``), one of the PUMA560's, and the backend
    (``args.backend_name``)."""
    output_path(args.out)
    args.text = read_spec(args.scenario)
    if is_arm_scenario(args.text):
        raise ReproError(
            f"{shown(args.scenario)}: an arm scenario; repro animate plans the PUMA560's "
            f"scenarios (e.g. paper-5.1). For another arm: repro plan {shown(args.scenario)} "
            "--out p.json, then repro show p.json --out p.gif"
        )
    args.backend_name = backend_of(args, False)
