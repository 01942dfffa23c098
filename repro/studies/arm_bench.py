"""``repro bench obstacles --robot ARM``: the PUMA560's generated benchmark scenarios (the
two families, 1-5 balls; :func:`~.benchmark.suite_scenarios`, the same scenarios for the
same seed) posed to another arm (:func:`~repro.scenarios.arm.paper_scene_for`), every arm
planner on them, and BENCHMARK.md's section for that arm: per family, success, costs and
path quality, solved per obstacle count, and the paper's claim of fewer failures paired by
scenario (Holm over the rows)."""

from __future__ import annotations

import dataclasses
from typing import Any

from ..planners.registry import COMPLETE
from ..runs.record import Record
from ..runs.task import Task
from .benchmark import suite_scenarios
from .mbm_report import pairs_table, scene_table, summary_table
from .sections import begin, end
from .stats import cluster_bootstrap, sign_test

PAIRS = (("improved", "baseline"), ("improved", "rrtconnect"), (COMPLETE, "rrtconnect"))
"""The paired comparisons: the paper's claim (Sec. 5.3), then each against RRT-Connect."""


def key(robot: str) -> str:
    """The BENCHMARK.md block of ``robot``'s section."""
    return f"arm-{robot}"


def bench_tasks(
    n: int,
    seed: int,
    robot: str,
    planners: list[str],
    time_limit: float = 0.0,
    moved_joints: int = 0,
) -> list[Task]:
    """One task per scenario and planner (the scenario's index its seed, as the PUMA560's
    benchmark) on the arm ``robot``, its lattice moving ``moved_joints`` (0: its default)."""
    tasks = []
    for fam, c, i, name, text in suite_scenarios(n, seed):
        tags = {"family": fam, "obstacles": c}
        tasks += [
            Task.make(
                name,
                p,
                i,
                None,
                text=text,
                tags=tags,
                time_limit=time_limit,
                robot=robot,
                moved_joints=moved_joints,
            )
            for p in planners
        ]
    return tasks


def markdown(results: list[Record], robot: str, meta: dict[str, Any]) -> str:
    """The block (markers included) of ``robot``'s section."""
    planners = list(dict.fromkeys(r.planner for r in results))
    name = results[0].robot if results else robot
    L = [
        begin(key(robot)),
        "",
        f"# The generated scenarios on the {name}",
        "",
        f"Command: `{meta['command']}`; {meta['machine']}; {meta['plans']} plans in "
        f"{meta['wall_s']:.0f} s of wall clock on {meta['workers']} worker(s).",
        "",
        f"The `obstacles` suite above ({meta['n']} scenarios per obstacle count and family, "
        f"generator seed {meta['seed']}), each posed to the {name}: the scene with its origin "
        "at the arm's joint 1, the balls exact spheres, the goal X_g0 for the arm's control "
        "point, the start its zero configuration or, where that collides with the arm "
        "itself, its SRDF's nearest named one (docs/arms.md).  One checker for all, "
        "self-collision included (the arm's SRDF), every path re-checked at 0.01 rad.  "
        "OMPL's planners plan to a goal configuration found "
        "by numeric IK.  Medians [IQR]; times and checks over every plan, path measures "
        "over solved plans.",
        "",
    ]
    for fam in dict.fromkeys(r.tags["family"] for r in results):
        mine = [r for r in results if r.tags["family"] == fam]
        per_count = [
            dataclasses.replace(r, tags={**r.tags, "scene": f"{r.tags['obstacles']} balls"})
            for r in mine
        ]
        L += [f"## Family `{fam}` on the {name}", "", "### Success, costs and path quality", ""]
        L += summary_table(mine, planners) + ["", "### Solved per obstacle count", ""]
        L += scene_table(per_count, planners, ()) + [""]
        table = pairs_table(mine, planners, PAIRS)
        if table:
            L += ["### Paired by scenario", ""] + table + [""]
    L.append(end(key(robot)))
    return "\n".join(L)


SHOWN = ("improved", "baseline", COMPLETE, "rrtconnect")
"""The planners the summary keeps."""


def summary(results: list[Record], robot: str, meta: dict[str, Any]) -> dict[str, Any]:
    """What REPORT.md quotes of the run (``figures/bench-arm-ROBOT.json``): per family,
    each of :data:`SHOWN`'s plans and successes, and the paper's claim of fewer failures
    paired by scenario: the mean difference in success (improved − baseline) with its
    cluster-bootstrap interval and the sign test's p."""
    out: dict[str, Any] = {
        "command": meta["command"],
        "robot": robot,
        "n": meta["n"],
        "seed": meta["seed"],
        "families": {},
    }
    for fam in dict.fromkeys(r.tags["family"] for r in results):
        mine = [r for r in results if r.tags["family"] == fam]
        rows: dict[str, Any] = {}
        for name in SHOWN:
            rs = [r for r in mine if r.planner == name]
            if rs:
                rows[name] = {"plans": len(rs), "solved": sum(r.success for r in rs)}
        by = {
            name: {r.scenario: float(r.success) for r in mine if r.planner == name}
            for name in ("improved", "baseline")
        }
        common = sorted(set(by["improved"]) & set(by["baseline"]))
        if common:
            d = [by["improved"][k] - by["baseline"][k] for k in common]
            mean, lo, hi = cluster_bootstrap([[x] for x in d])
            rows["difference"] = {"mean": mean, "lo": lo, "hi": hi, "p": sign_test(d)[2]}
        out["families"][fam] = rows
    return out
