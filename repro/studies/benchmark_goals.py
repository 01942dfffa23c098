"""improved-complete against its three goals (success, Δθ_sum against rrtconnect-simplify,
time against rrtconnect), measured in a benchmark's records: BENCHMARK.md's section on them
(:mod:`.benchmark_report`)."""

from __future__ import annotations

import numpy as np

from ..runs.record import Record
from .benchmark import metric
from .stats import wilson

COMPLETE_GOALS = 0.99
"""improved-complete's goal: at least this share of queries solved."""


def _median_of(records: list[Record], planner: str, name: str) -> float:
    ok = [metric(r, name) for r in records if r.planner == planner and r.success]
    return float(np.median(ok)) if ok else float("nan")


def complete_goals(records: list[Record]) -> list[str]:
    """improved-complete against its three goals, measured in this run."""
    mine = [r for r in records if r.planner == "improved-complete"]
    if not mine or not {"rrtconnect", "rrtconnect-simplify"} <= {r.planner for r in records}:
        return []
    k = sum(r.success for r in mine)
    rate, lo, hi = wilson(k, len(mine))
    th, th_s = (
        _median_of(records, p, "dtheta_sum") for p in ("improved-complete", "rrtconnect-simplify")
    )
    t, t_r = (1e3 * _median_of(records, p, "plan_s") for p in ("improved-complete", "rrtconnect"))
    fallbacks = sum(bool(r.fallback and r.fallback.started) for r in mine)
    if lo >= COMPLETE_GOALS:
        success = "met"
    elif rate >= COMPLETE_GOALS:
        success = "not shown: the point estimate meets it, the interval reaches below"
    else:
        success = "not met"
    rows = (
        (
            f"success ≥ {COMPLETE_GOALS:.0%}",
            f"{k}/{len(mine)} = {rate:.1%} [Wilson {lo:.1%}, {hi:.1%}]",
            success,
        ),
        (
            "median Δθ_sum ≤ rrtconnect-simplify's",
            f"{th:.3f} rad against {th_s:.3f} rad",
            "met" if th <= th_s else "not met",
        ),
        (
            "median time ≤ rrtconnect's",
            f"{t:.2f} ms against {t_r:.2f} ms",
            "met" if t <= t_r else "not met",
        ),
    )
    L = [
        "",
        "## improved-complete against its goals",
        "",
        "The improved planner with a complete fallback (RRT-Connect on the same checker, or "
        "the lattice A* without OMPL) where its jump-out fails to escape; "
        f"{fallbacks} of its {len(mine)} plans used the fallback. Medians over successful "
        "plans, all obstacle counts pooled, measured in this run.",
        "",
        "| goal | measured | |",
        "|---|---|---|",
    ]
    L += [f"| {g} | {m} | {status} |" for g, m, status in rows]
    L += [
        "",
        "The paired comparisons above (improved-complete − rrtconnect-simplify, "
        "− rrtconnect) give the same differences per obstacle count with their t intervals, "
        "on the scenarios both solved.",
    ]
    return L
