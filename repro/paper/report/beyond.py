"""REPORT.md's section on other arms: what ``make benchmark-mbm`` found on
MotionBenchMaker's UR5 and Panda problems, read from the summary it writes
(``figures/mbm_summary.json``), with links to the full tables."""

from __future__ import annotations

import json
from pathlib import Path

SUMMARY = "mbm_summary.json"
"""The summary's name in the figures folder."""
SHOWN = (
    "improved",
    "baseline",
    "improved (wrist at start)",
    "baseline (wrist at start)",
    "improved-complete",
    "rrtconnect",
)
"""The planners the section tabulates (BENCHMARK.md has them all)."""


def _cell(row: dict | None) -> str:
    if row is None:
        return "–"
    return f"{row['solved']}/{row['plans']} = {row['rate']:.0%} [{row['lo']:.0%}, {row['hi']:.0%}]"


def beyond_section(figures: Path) -> list[str]:
    """The section, or a line saying how to make it when the summary is missing."""
    L = ["## Beyond the PUMA560: MotionBenchMaker's UR5 and Panda", ""]
    path = Path(figures) / SUMMARY
    if not path.is_file():
        return L + [f"`make benchmark-mbm` writes `{path}`, which this section reads.", ""]
    data = json.loads(path.read_text(encoding="utf-8"))
    robots = list(data["robots"])
    L += [
        "The paper's planners on n joints beside RRT-Connect, on the first "
        f"{data['per_scene']} problems of each of MotionBenchMaker's seven scenes per robot "
        f"(`{data['command'].strip()}`; every planner, the costs and the paired tests are in "
        "[BENCHMARK.md](BENCHMARK.md#motionbenchmaker-problems-ur5-panda); how the paper's "
        "planners read another arm: [docs/arms.md](docs/arms.md)). 'Solved' is reaching "
        "the goal configuration; the paper's planners steer one point, and 'reached X_g0' "
        "counts the plans whose control point reached the goal configuration's.",
        "",
        "| planner | "
        + " | ".join(f"{r}: solved (Wilson 95 %) | {r}: reached X_g0" for r in robots)
        + " |",
        "|---|" + "---|---|" * len(robots),
    ]
    for name in SHOWN:
        cells = []
        for robot in robots:
            row = data["robots"][robot].get(name)
            reached = "–" if row is None or row["reached"] is None else str(row["reached"])
            cells += [_cell(row), reached]
        L.append(f"| {name} | " + " | ".join(cells) + " |")
    L += ["", _verdict(data), ""]
    L += _generated(Path(figures))
    L += [
        "Table 1's PUMA560 itself is checked against an independent model, the Robotics "
        "Toolbox's URDF: the same arm up to joint zeros and three link constants "
        "([docs/puma-crosscheck.md](docs/puma-crosscheck.md)); Table 1 is used as printed.",
        "",
    ]
    return L


def _verdict(data: dict) -> str:
    """One sentence from the numbers: how the paper's planners fare against RRT-Connect
    and whether the improved one beats the baseline, per robot."""
    parts = []
    for robot, rows in data["robots"].items():
        imp, base, rrt = rows.get("improved"), rows.get("baseline"), rows.get("rrtconnect")
        if not (imp and base and rrt):
            continue
        order = "fewer" if imp["solved"] < base["solved"] else "more"
        if imp["solved"] == base["solved"]:
            order = "as many"
        parts.append(
            f"on the {robot} the improved planner solves {order} problems than the baseline "
            f"({imp['solved']} against {base['solved']} of {imp['plans']}), and RRT-Connect "
            f"{rrt['solved']}"
        )
    if not parts:
        return ""
    return (
        "Under the default reading (the wrist joints turned to their goal values first), "
        + "; ".join(parts)
        + ". The paper's claim of fewer failures than the commonly used method (Sec. 5.3) "
        "is tested paired, by problem, in BENCHMARK.md."
    )


def _generated(figures: Path) -> list[str]:
    """The generated families posed to other arms (``repro bench obstacles --robot``,
    ``make benchmark-arms``): each robot's ``bench-arm-ROBOT.json``, the paper's claim of
    fewer failures paired by scenario."""
    files = sorted(figures.glob("bench-arm-*.json"))
    if not files:
        return []
    L = [
        "The paper's own kind of scene on other arms: the generated families of Sec. 5.3's "
        "comparison (1-5 balls), posed to each arm (`make benchmark-arms`; the scene at the "
        "arm's joint 1, X_g0 for its control point). Success, and the difference improved − "
        "baseline paired by scenario with its 95 % bootstrap interval and the sign test's p "
        "(uncorrected; BENCHMARK.md has every planner and Holm's correction):",
        "",
        "| arm | family | scenarios | improved | baseline | improved − baseline | p | "
        "RRT-Connect |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for path in files:
        data = json.loads(path.read_text(encoding="utf-8"))
        for fam, rows in data["families"].items():
            imp, base = rows.get("improved"), rows.get("baseline")
            rrt, diff = rows.get("rrtconnect"), rows.get("difference")
            if not (imp and base and diff):
                continue
            size = f"{diff['mean']:+.2f} [{diff['lo']:+.2f}, {diff['hi']:+.2f}]"
            rrt_cell = f"{rrt['solved']}/{rrt['plans']}" if rrt else "–"
            L.append(
                f"| {data['robot']} | {fam} | {imp['plans']} | {imp['solved']}/{imp['plans']} "
                f"| {base['solved']}/{base['plans']} | {size} | {diff['p']:.2g} | {rrt_cell} |"
            )
    return L + [""]
