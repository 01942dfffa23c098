"""BENCHMARK.md's figures, from the benchmark's records (:mod:`.benchmark`): success against
the obstacle count, success against time and check budgets, and the distributions."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..runs.record import Record
from ..viz.style import planner_colour, pyplot, save
from .benchmark import group, metric, ran, solved_within
from .benchmark_report import main_planners
from .stats import wilson

TIME_BUDGETS = np.geomspace(1e-4, 1.0, 81)
"""Planning-time budgets of the success curves, s (0.1 ms to 1 s)."""
CHECK_BUDGETS = np.geomspace(10, 1e5, 61)
"""Check budgets of the success curves, configurations."""


def write_figures(records: list[Record], folder: Path) -> list[Path]:
    """Success against the obstacle count, success against time and check budgets, and the
    distributions of path length and time."""
    g = group(records)
    planners = ran(records)
    counts = sorted({k[1] for k in g})
    out = _success_figure(g, planners, counts, folder)
    out += _budget_figure(records, planners, folder)
    return out + _distribution_figure(g, planners, folder)


def _style(p: str) -> dict:
    main = bool(main_planners([p]))
    return {"color": planner_colour(p), "lw": 2.0 if main else 1.0, "ls": "-" if main else "--"}


def _success_figure(g, planners, counts, folder: Path) -> list[Path]:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for j, p in enumerate(planners):
        rates = [
            wilson(sum(r.success for r in g.get((p, c), [])), len(g.get((p, c), [])))
            for c in counts
        ]
        x = np.array(counts) + (j - (len(planners) - 1) / 2) * 0.03
        y = np.array([r[0] for r in rates])
        err = np.clip(np.array([[r[0] - r[1] for r in rates], [r[2] - r[0] for r in rates]]), 0, 1)
        ax.errorbar(x, 100 * y, yerr=100 * err, marker="o", ms=3, capsize=2, label=p, **_style(p))
    ax.set_xlabel("number of balls")
    ax.set_ylabel("success rate [%] (Wilson 95 % CI)")
    ax.set_xticks(counts)
    ax.set_ylim(0, 105)
    ax.set_title("Success against the number of obstacles", fontsize=10)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    return save(fig, folder / "benchmark_success")


def _budget_figure(records, planners, folder: Path) -> list[Path]:
    plt = pyplot()
    fig, axs = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    for ax, (name, budgets, label) in zip(
        axs,
        (
            ("plan_s", TIME_BUDGETS, "planning-time budget [s]"),
            ("checks", CHECK_BUDGETS, "budget of configuration checks"),
        ),
        strict=True,
    ):
        for p in planners:
            rs = [r for r in records if r.planner == p]
            share = solved_within(rs, name, budgets)
            ax.step(budgets, 100 * np.array(share), where="post", label=p, **_style(p))
        ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axs[0].set_ylabel("queries solved within the budget [%]")
    axs[0].set_ylim(0, 102)
    axs[1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.suptitle("Success against a budget, all obstacle counts pooled", fontsize=10)
    return save(fig, folder / "benchmark_budget")


def _distribution_figure(g, planners, folder: Path) -> list[Path]:
    plt = pyplot()
    fig, axs = plt.subplots(1, 3, figsize=(12, 0.35 * len(planners) + 1.6), sharey=True)
    for ax, (name, label, scale) in zip(
        axs,
        (
            ("dx_sum", "end-point path length ΔX_sum [m]", 1.0),
            ("plan_s", "planning time [ms]", 1e3),
            ("checks", "configurations checked", 1.0),
        ),
        strict=True,
    ):
        data = [
            [scale * metric(r, name) for k, rs in g.items() if k[0] == p for r in rs if r.success]
            for p in planners
        ]
        ax.boxplot(data, orientation="horizontal", tick_labels=planners, widths=0.6)
        ax.invert_yaxis()
        ax.set_xlabel(label)
        if name != "dx_sum":
            ax.set_xscale("log")
    fig.suptitle("Successful plans, all obstacle counts pooled", fontsize=10)
    return save(fig, folder / "benchmark_distributions")
