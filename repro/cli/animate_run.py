"""``repro animate`` once its arguments are checked (:mod:`.plan`): one plan of one
scenario and the arm's motion along it, written as a GIF or an MP4."""

from __future__ import annotations

import argparse
import sys

from ..atomic import shown
from ..planners.overrides import parse_set_option
from ..runs.execute import run_plan
from ..runs.record import Record
from ..scenarios.load import parse_scenario
from ..viz.animate import animate
from .warmup import ready_kernels


def run_animate(args: argparse.Namespace) -> int:
    """``repro animate``, its arguments checked by :func:`.plan.check_animate`."""
    scenario = parse_scenario(args.text, shown(args.scenario))
    overrides = parse_set_option(args.set or [])
    ready_kernels()
    result = run_plan(scenario, args.planner, args.seed, args.backend_name, overrides)
    path = animate(
        Record.of(result, scenario=scenario), args.out, fps=args.fps, max_frames=args.frames
    )
    status = "reached the goal" if result.success else f"failed: {result.reason}"
    print(f"wrote {shown(path)} ({scenario.name}, {result.planner}, {status})", file=sys.stderr)
    return 0
