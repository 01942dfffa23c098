"""``repro bench obstacles --robot ARM``: the PUMA560's generated benchmark scenarios (the
two families, 1-5 balls; :func:`~.benchmark.suite_scenarios`, the same scenarios for the
same seed) posed to another arm (:func:`~repro.scenarios.arm.paper_scene_for`), every arm
planner on them, and BENCHMARK.md's section for that arm: per family, success, costs and
path quality, solved per obstacle count, and the paper's claim of fewer failures paired by
scenario (Holm over the rows)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..atomic import write_text_atomic
from ..planners.arm.registry import COMPLETE
from .arm_runs import Task
from .benchmark import suite_scenarios
from .mbm_report import pairs_table, scene_table, summary_table
from .sections import begin, end
from .stats import cluster_bootstrap, sign_test

PAIRS = (("improved", "baseline"), ("improved", "rrtconnect"), (COMPLETE, "rrtconnect"))
"""The paired comparisons: the paper's claim (Sec. 5.3), then each against RRT-Connect."""


def key(robot: str) -> str:
    """The BENCHMARK.md block of ``robot``'s section."""
    return f"arm-{robot}"


def bench_tasks(n: int, seed: int, robot: str, planners: list[str], folder: Path) -> list[Task]:
    """One task per scenario and planner (the scenario's index its seed, as the PUMA560's
    benchmark), the scenarios written into ``folder`` (the runner reads files)."""
    folder.mkdir(parents=True, exist_ok=True)
    tasks = []
    for fam, c, i, name, text in suite_scenarios(n, seed):
        path = folder / f"{name}.toml"
        if not path.is_file() or path.read_text(encoding="utf-8") != text:
            write_text_atomic(path, text)
        tags = (("family", fam), ("obstacles", c))
        tasks += [Task(robot, str(path), p, i, "goal", (), tags) for p in planners]
    return tasks


def markdown(results: list[dict], robot: str, meta: dict[str, Any]) -> str:
    """The block (markers included) of ``robot``'s section."""
    planners = list(dict.fromkeys(r["planner"] for r in results))
    name = results[0]["robot"] if results else robot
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
        "point, the start its zero configuration (docs/arms.md).  One checker for all, every "
        "path re-checked at 0.01 rad.  OMPL's planners plan to a goal configuration found "
        "by numeric IK.  Medians [IQR]; times and checks over every plan, path measures "
        "over solved plans.",
        "",
    ]
    for fam in dict.fromkeys(r["tags"]["family"] for r in results):
        mine = [r for r in results if r["tags"]["family"] == fam]
        per_count = [dict(r, scene=f"{r['tags']['obstacles']} balls") for r in mine]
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


def summary(results: list[dict], robot: str, meta: dict[str, Any]) -> dict[str, Any]:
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
    for fam in dict.fromkeys(r["tags"]["family"] for r in results):
        mine = [r for r in results if r["tags"]["family"] == fam]
        rows: dict[str, Any] = {}
        for name in SHOWN:
            rs = [r for r in mine if r["planner"] == name]
            if rs:
                rows[name] = {"plans": len(rs), "solved": sum(r["success"] for r in rs)}
        by = {
            name: {r["scenario"]: float(r["success"]) for r in mine if r["planner"] == name}
            for name in ("improved", "baseline")
        }
        common = sorted(set(by["improved"]) & set(by["baseline"]))
        if common:
            d = [by["improved"][k] - by["baseline"][k] for k in common]
            mean, lo, hi = cluster_bootstrap([[x] for x in d])
            rows["difference"] = {"mean": mean, "lo": lo, "hi": hi, "p": sign_test(d)[2]}
        out["families"][fam] = rows
    return out
