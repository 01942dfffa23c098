"""``repro show``: draw a saved plan (a plan file or one record of a results file) without
planning."""

from __future__ import annotations

import argparse
import sys
import textwrap
from pathlib import Path

from ..atomic import shown
from ..errors import ReproError
from ..runs.saved import saved_plan
from ..viz.animate import animate
from ..viz.plan import plan_figure
from ..viz.playback import RATE, SPEEDS
from ..viz.replay import replay
from ..viz.style import save_file
from ..viz.window import CONTROLS, need_display
from .args import float_up_to, output_path, positive_int
from .commands import HELP

KINDS = (".png", ".gif", ".mp4")
"""What ``--out`` may be: a picture, or an animation (``.mp4`` needs ffmpeg)."""
MAX_GUI_SECONDS = 86400.0
"""The longest ``--gui-seconds``, s (a day)."""


def register(sub) -> None:
    p = sub.add_parser(
        "show",
        help=HELP["show"],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Draw a plan that was saved: the balls of its scenario, the wrist\n"
        "centre's path and the arm, as a picture (.png: the arm at six steps) or an\n"
        "animation (.gif, or .mp4 with ffmpeg), or replay it in PyBullet's window (--gui).\n"
        "Nothing is planned.\n\n"
        "  repro plan paper-5.2 --out plan.json && repro show plan.json --out plan.png\n"
        "  repro sweep scenarios/table6 --param b=1 --keep-paths --out s.jsonl\n"
        "  repro show s.jsonl --index 3 --out s3.gif\n"
        "  repro show plan.json --gui\n"
        "  xvfb-run -a repro show plan.json --gui --gui-seconds 3 --screenshot shot.png\n\n"
        "A cached plan of a reproduction (results/*/*.json) is a plan file too.  A results\n"
        "file holds a path only when its sweep ran with --keep-paths.\n\n"
        "--gui plays the arm along the path (sampled every 0.01 rad), the wrist centre's\n"
        "path as a red line, the closest approach in magenta, until it is quit or its\n"
        "window closed.  It needs a display (a desktop, or xvfb-run).\n"
        + textwrap.fill(f"Keys: {CONTROLS}.", 84),
    )
    p.add_argument(
        "file", metavar="RESULT.json|RESULTS.jsonl", help="a plan file or a results file"
    )
    p.add_argument(
        "--index",
        type=int,
        default=None,
        metavar="N",
        help="which record of a results file, 0 for the first (needed when it holds several)",
    )
    p.add_argument("--out", metavar="FILE.png|.gif|.mp4", help="output file (needed unless --gui)")
    p.add_argument(
        "--fps", type=positive_int, default=12, help="animation frames per second (default 12)"
    )
    p.add_argument(
        "--frames",
        type=positive_int,
        default=60,
        help="at most this many animation frames (default 60)",
    )
    _gui_options(p.add_argument_group("replay in PyBullet's window"))
    p.set_defaults(func=run)


def _gui_options(gui) -> None:
    """The options of ``show --gui``."""
    gui.add_argument(
        "--gui",
        action="store_true",
        help="replay the plan in PyBullet's GUI window instead of writing --out",
    )
    gui.add_argument(
        "--gui-speed",
        type=_speed,
        default=1.0,
        metavar="X",
        help=f"the replay's speed, {SPEEDS[0]:g} to {SPEEDS[1]:g} times {RATE:g} configurations "
        "(0.01 rad apart) a second (default 1)",
    )
    gui.add_argument(
        "--gui-seconds",
        type=float_up_to(MAX_GUI_SECONDS),
        default=None,
        metavar="S",
        help=f"end the replay after S seconds, at most {MAX_GUI_SECONDS:g} (default: when "
        "it is quit or its window closed)",
    )
    gui.add_argument(
        "--screenshot",
        metavar="FILE.png",
        default=None,
        help="when --gui-seconds runs out, write what the window shows to FILE.png",
    )


def _speed(text: str) -> float:
    """A replay speed within :data:`~repro.viz.playback.SPEEDS`."""
    value = float_up_to(SPEEDS[1])(text)
    if value < SPEEDS[0]:
        raise argparse.ArgumentTypeError(f"must be at least {SPEEDS[0]:g}, got {text}")
    return value


def _replay(args: argparse.Namespace) -> int:
    """``show --gui``: the plan replayed in PyBullet's window."""
    if args.out is not None:
        raise ReproError("give --out FILE or --gui, not both")
    if args.screenshot is not None:
        if Path(args.screenshot).suffix.lower() != ".png":
            raise ReproError(f"{shown(args.screenshot)}: give a screenshot file ending in .png")
        if args.gui_seconds is None:
            raise ReproError("--screenshot is taken when the replay ends; give --gui-seconds S")
        output_path(args.screenshot)
    record = saved_plan(args.file, args.index)
    need_display("show --gui")
    done = replay(
        record,
        speed=args.gui_speed,
        seconds=args.gui_seconds,
        screenshot_to=None if args.screenshot is None else Path(args.screenshot),
        opened=lambda: print(f"repro show --gui: keys: {CONTROLS}", file=sys.stderr),
    )
    what = f"{shown(args.file)} ({record.scenario_data.name}, {record.planner}, seed {record.seed})"
    if done.why == "closed" and done.frames is None:
        print(f"replayed {what} until the window was closed", file=sys.stderr)
        return 0
    how = {"time": "", "quit": ", until quit", "closed": ", until the window was closed"}
    wrote = "" if done.screenshot is None else f"; wrote {shown(done.screenshot)}"
    print(
        f"replayed {what}: {done.frames} frames in {done.seconds:.1f} s{how[done.why]}{wrote}",
        file=sys.stderr,
    )
    return 0


def run(args: argparse.Namespace) -> int:
    if args.gui:
        return _replay(args)
    for option, value in (("--gui-seconds", args.gui_seconds), ("--screenshot", args.screenshot)):
        if value is not None:
            raise ReproError(f"{option} needs --gui")
    if args.out is None:
        raise ReproError("give --out FILE.png|.gif|.mp4, or --gui to replay the plan in a window")
    out = Path(args.out)
    if out.suffix.lower() not in KINDS:
        raise ReproError(f"{shown(args.out)}: give a file ending in {', '.join(KINDS)}")
    output_path(args.out)
    record = saved_plan(args.file, args.index)
    if out.suffix.lower() == ".png":
        which = "" if args.index is None else f", record {args.index}"
        if record.overrides:
            which += ": " + ", ".join(f"{k}={v}" for k, v in record.overrides.items())
        title = f"{record.scenario_data.name} ({Path(args.file).name}{which})"
        save_file(plan_figure(record, title), out, "png")
    else:
        animate(record, out, fps=args.fps, max_frames=args.frames)
    status = "reached the goal" if record.success else f"failed: {record.reason}"
    print(
        f"wrote {shown(out)} ({record.scenario_data.name}, {record.planner}, seed "
        f"{record.seed}, {status})",
        file=sys.stderr,
    )
    return 0
