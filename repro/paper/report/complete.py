"""The report's section on ``improved-complete`` (not in the paper): the improved planner
with a complete fallback, on both generated families' table scenarios, against its goals."""

from __future__ import annotations

import statistics

from ...planners.extras import ompl_installed
from ...runs.record import Record
from ...runs.task import Task
from ...scenarios.families import TABLE_FAMILY
from ...studies.stats import success_text, t_interval, wilson
from ..config import FAMILY_NAMES, OMPL_COMPARED, SEEDS, TABLES, PaperConfig
from .families import family_runs

COMPLETE = "improved-complete"
SUCCESS_GOAL = 0.99
"""improved-complete's goal: at least this share of the runs of every family solved."""


def complete_tasks(c: PaperConfig) -> list[Task]:
    """improved-complete on every family's table scenarios and seeds; RRT-Connect (with and
    without simplification) on those of the families other than the tables' own, whose
    runs the comparison with RRT-Connect already has (when OMPL is installed)."""
    ompl = ompl_installed()
    tasks = []
    for fam in FAMILY_NAMES:
        planners = [COMPLETE, *(OMPL_COMPARED if ompl and fam != TABLE_FAMILY else ())]
        for t in TABLES:
            for s in c.table_scenarios(t, fam):
                tasks += [c.task(s, p, seed) for p in planners for seed in SEEDS]
    return tasks


def _paired_dtheta(a: list[Record], b: list[Record]) -> str:
    """Mean Delta-theta_sum difference a - b on the runs (scenario, seed) both solved."""
    theirs = {(r.scenario, r.seed): r.dtheta_sum for r in b if r.success}
    d = [
        r.dtheta_sum - theirs[(r.scenario, r.seed)]
        for r in a
        if r.success and (r.scenario, r.seed) in theirs
    ]
    if len(d) < 2:
        return "–"
    m, lo, hi = t_interval(d)
    return f"{m:+.3f} rad [{lo:+.3f}, {hi:+.3f}] (n = {len(d)})"


def complete_section(c: PaperConfig, results: list[Record]) -> list[str]:
    """Success per family with its Wilson interval, and Delta-theta_sum against simplified
    RRT-Connect's, paired; times are machine-dependent and left to BENCHMARK.md."""
    L = [
        "## A planner that does not get stuck: `improved-complete`",
        "",
        "Not in the paper. The improved planner, move for move, until its jump-out fails to "
        "escape (`complete_escapes` extreme points in a row within "
        "`complete_escape_distance` of the first); then a bidirectional search from the "
        "current joints to the goal's inverse-kinematics solutions (RRT-Connect on the same "
        "checker, or the lattice A* without OMPL), shortcut with the exact validator and "
        "followed until the wrist leaves the trap (`repro/planners/complete.py`). "
        f"Its goals: at least {SUCCESS_GOAL:.0%} success on every generated family, and a "
        "median Δθ_sum no worse than simplified RRT-Connect's (its time goal is measured in "
        "`BENCHMARK.md`). Each family's 18 table scenarios × "
        f"{len(SEEDS)} seeds:",
        "",
        "| family | improved | improved-complete | success goal | fallbacks used | "
        "median Δθ_sum [rad]: complete / rrtconnect-simplify | paired difference "
        "(95 % t interval) |",
        "|---|---|---|---|---|---|---|",
    ]
    for fam in FAMILY_NAMES:
        mine = family_runs(c, results, fam, COMPLETE)
        base = family_runs(c, results, fam, "improved")
        rrt = family_runs(c, results, fam, "rrtconnect-simplify")
        k = sum(r.success for r in mine)
        rate = wilson(k, len(mine))[0]
        used = sum(bool(r.fallback and r.fallback.started) for r in mine)
        solved = (
            [r.dtheta_sum for r in mine if r.success],
            [r.dtheta_sum for r in rrt if r.success],
        )
        med = [statistics.median(x) if x else float("nan") for x in solved]
        L.append(
            f"| {fam} | {success_text(sum(r.success for r in base), len(base))} | "
            f"{success_text(k, len(mine))} | {'met' if rate >= SUCCESS_GOAL else 'not met'} | "
            f"{used}/{len(mine)} | {med[0]:.3f} / {med[1]:.3f} | {_paired_dtheta(mine, rrt)} |"
        )
    return L + [
        "",
        "Where no fallback starts, its plan is the improved planner's (tested), so its path "
        "quality is the improved planner's; the paired difference shows how far the APF walk "
        "itself is from a simplified sampling-based path.",
        "",
    ]
