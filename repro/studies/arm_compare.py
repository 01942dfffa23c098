"""``repro compare`` and ``repro sweep`` on another arm than the PUMA560: the arm runner
(:mod:`.arm_runs`) over the scenarios, planners, seeds and settings asked for, and their
Markdown reports, built from the MotionBenchMaker report's tables
(:mod:`.mbm_report`).  The PUMA560's compare and sweep (records, cache, figures) are
:mod:`.compare` and :mod:`.sensitivity`; an arm run writes JSON lines and Markdown."""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

from ..atomic import shown
from ..errors import ReproError
from ..scenarios.arm import is_arm_scenario
from ..scenarios.load import read_spec
from .mbm_report import pairs_table, scene_table, summary_table
from .stats import quartiles, success_text

PER_SCENARIO = 12
"""Up to this many scenarios, compare.md counts the solved plans per scenario; beyond,
per scene (the scenarios' folder)."""


def arm_specs(specs: list[str]) -> list[str]:
    """Scenario names, files and folders (their .toml files, sorted) as a list of specs,
    each given once."""
    out: list[str] = []
    for spec in specs:
        p = Path(spec)
        files = [str(f) for f in sorted(p.glob("*.toml"))] if p.is_dir() else [str(spec)]
        if p.is_dir() and not files:
            raise ReproError(f"{shown(spec)}: no .toml files in this folder")
        for f in files:
            if f in out:
                raise ReproError(f"{shown(f)}: given twice; give each scenario once")
            out.append(f)
    return out


def wants_arm(specs: list[str], robot: str | None) -> bool:
    """Whether a compare or sweep of ``specs`` runs on the arm runner: another arm than
    the PUMA560 is asked for, or a scenario is an arm scenario.  A mix of arm scenarios
    and the PUMA's without ``--robot`` is refused (they plan on different arms)."""
    if robot == "puma560":
        return False
    kinds = {is_arm_scenario(read_spec(s)) for s in arm_specs(specs)}
    if robot is None and kinds == {True, False}:
        raise ReproError(
            "the scenarios mix arm scenarios and the PUMA560's; give --robot ARM to pose the "
            "PUMA's to that arm, or compare them apart"
        )
    return robot is not None or kinds == {True}


def _header(title: str, meta: dict[str, Any]) -> list[str]:
    return [
        f"# {title}",
        "",
        f"Command: `{meta['command']}`; {meta['machine']}; {meta['plans']} plans in "
        f"{meta['wall_s']:.0f} s on {meta['workers']} worker(s).  One checker: the arm's "
        "collision spheres against the exact primitives, exact motion tests; every path "
        "re-checked at 0.01 rad (last column).  Medians [IQR]; times and checks over every "
        "plan, path measures over solved plans.  No figure is drawn for an arm.",
        "",
    ]


def compare_markdown(results: list[dict], planners: list[str], meta: dict[str, Any]) -> str:
    """compare.md for an arm: success, costs and quality per planner, solved per
    scenario, and paired differences by scenario against the first planner (Holm)."""
    pairs = tuple((planners[0], p) for p in planners[1:])
    L = _header(f"Comparison on {results[0]['robot'] if results else 'an arm'}", meta)
    L += ["## Success, costs and path quality", ""] + summary_table(results, planners)
    if len({r["scenario"] for r in results}) <= PER_SCENARIO:
        by_name = [dict(r, scene=r["scenario"]) for r in results]
        L += ["", "## Solved per scenario", ""] + scene_table(by_name, planners, ())
    else:
        L += ["", "## Solved per scene (scenario folder)", ""] + scene_table(results, planners)
    table = pairs_table(results, planners, pairs)
    if table:
        L += ["", "## Paired by scenario, against the first planner", ""] + table
    return "\n".join(L) + "\n"


def sweep_markdown(results: list[dict], grid: dict[str, list[Any]], meta: dict[str, Any]) -> str:
    """The sweep's table for an arm: per setting and planner (each reading of the wrist
    joints apart), success with its Wilson interval and the medians of checks, time and
    path length."""
    keys = list(grid)
    L = _header(f"Sweep of {', '.join(keys) or 'no parameter'} on {meta['robot']}", meta)
    head = " | ".join(keys) if keys else "setting"
    L += [
        f"| {head} | planner | solved (Wilson 95 %) | checks | time s | path length (L2, rad) |",
        "|" + "---|" * (max(1, len(keys)) + 5),
    ]
    labels = list(dict.fromkeys(r["planner"] for r in results))
    for values in itertools.product(*grid.values()) if keys else [()]:
        want = dict(zip(keys, values, strict=True))
        cells = " | ".join(str(v) for v in values) if keys else "the scenarios' own"
        for label in labels:
            rs = [r for r in results if r["set"] == want and r["planner"] == label]
            ok = [r for r in rs if r["success"]]
            L.append(
                f"| {cells} | {label} | {success_text(len(ok), len(rs))} | "
                f"{quartiles([r['checks'] for r in rs])} | {quartiles([r['plan_s'] for r in rs])}"
                f" | {quartiles([r['joint_length'] for r in ok])} |"
            )
    return "\n".join(L) + "\n"
