"""``repro compare`` and ``repro sweep`` with another arm (``--robot``, or arm scenarios):
the arm runner over the request, JSON lines and a Markdown report
(:mod:`repro.studies.arm_compare`)."""

from __future__ import annotations

import argparse
import itertools
import json
import os
import sys
import time
from pathlib import Path

from tqdm import tqdm

from ..atomic import shown, write_text_atomic
from ..errors import ReproError
from ..machine import machine_line
from ..planners.arm.lattice import TIME_LIMIT, WRIST, ArmSettings
from ..planners.arm.registry import PAPER, arm_planners
from ..planners.overrides import parse_set_option
from ..studies.arm_compare import arm_specs, compare_markdown, sweep_markdown
from ..studies.arm_runs import Task, posed, run
from ..studies.sensitivity import MAX_TASKS, parse_seeds
from .args import command_line, output_folder, output_path


def _refuse(args: argparse.Namespace, *options: str) -> None:
    for option in options:
        if option in sys.argv[2:]:
            raise ReproError(
                f"{option} is for the PUMA560's studies; an arm plans among exact primitives "
                f"and draws no figure (leave {option} out with --robot or arm scenarios)"
            )


def _tasks(args, specs, planners, seeds, settings_list) -> list[Task]:
    robot = "" if args.robot is None else args.robot
    readings = WRIST if args.wrist == "both" else (args.wrist,)
    tasks = []
    for spec in specs:
        posed(spec, robot)  # each scenario validated for the arm before any plan
        for overrides in settings_list:
            for name in planners:
                for w in readings if name in PAPER else ("goal",):
                    tasks += [Task(robot, spec, name, s, w, overrides) for s in seeds]
    if len(tasks) > MAX_TASKS:
        raise ReproError(f"{len(tasks)} plans, more than {MAX_TASKS}; split the request")
    return tasks


def _run(args, tasks: list[Task]) -> tuple[list[dict], dict]:
    settings = ArmSettings(args.moved_joints, "goal", args.time_limit or TIME_LIMIT)
    for t in tasks[:1]:
        chain = posed(t.spec, t.robot).world.chain
        settings.moved(chain.name, chain.dof)
    workers = min(args.workers or os.cpu_count() or 1, len(tasks))
    t0 = time.perf_counter()
    with tqdm(total=len(tasks), unit="plan", disable=args.no_progress, file=sys.stderr) as bar:
        results = run(tasks, settings, workers, bar.update)
    meta = {
        "machine": machine_line(),
        "plans": len(results),
        "wall_s": time.perf_counter() - t0,
        "workers": workers,
        "robot": results[0]["robot"] if results else "",
    }
    return results, meta


def _lines(results: list[dict]) -> str:
    return "".join(json.dumps(r) + "\n" for r in results)


def run_arm_compare(args: argparse.Namespace) -> int:
    _refuse(args, "--backend", "--scheduler")
    names = [p.strip() for p in args.planners.split(",") if p.strip()]
    planners = arm_planners(names)
    if not planners:
        raise ReproError(f"--planners {args.planners!r} names no planner")
    seeds = parse_seeds(args.seeds)
    overrides = tuple(sorted(parse_set_option(args.set or []).items()))
    output_folder(args.out)
    tasks = _tasks(args, arm_specs(args.scenarios), planners, seeds, [overrides])
    results, meta = _run(args, tasks)
    meta["command"] = command_line("compare").strip()
    out = Path(args.out)
    labels = list(dict.fromkeys(r["planner"] for r in results))
    write_text_atomic(out / "compare-arm.jsonl", _lines(results))
    write_text_atomic(out / "compare.md", compare_markdown(results, labels, meta))
    for path in (out / "compare-arm.jsonl", out / "compare.md"):
        print(f"wrote {shown(path)}", file=sys.stderr)
    return 0


def run_arm_sweep(args: argparse.Namespace, grid: dict) -> int:
    _refuse(args, "--backend", "--scheduler", "--figure", "--keep-paths")
    arm_planners([args.planner])
    seeds = parse_seeds(args.seeds)
    output_path(args.out)
    output_path(args.markdown)
    keys = list(grid)
    settings_list = [
        tuple(sorted(zip(keys, values, strict=True)))
        for values in itertools.product(*grid.values())
    ]
    tasks = _tasks(args, arm_specs(args.scenarios), [args.planner], seeds, settings_list)
    results, meta = _run(args, tasks)
    meta["command"] = command_line("sweep").strip()
    write_text_atomic(Path(args.out), _lines(results))
    print(f"wrote {shown(args.out)} ({len(results)} plans)", file=sys.stderr)
    if args.markdown:
        write_text_atomic(Path(args.markdown), sweep_markdown(results, grid, meta))
        print(f"wrote {shown(args.markdown)}", file=sys.stderr)
    return 0
