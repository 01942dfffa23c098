"""BENCHMARK.md and its figures, from the benchmark's records (:mod:`.benchmark`)."""

from __future__ import annotations

import os
import platform
import time
from pathlib import Path

import numpy as np

from ..atomic import write_text_atomic
from ..planners.params import PlannerParams
from ..planners.registry import PLANNERS
from ..runs.record import Record
from ..viz.style import PLANNER_COLOURS, pyplot, save
from .benchmark import BENCH_PLANNERS, PAIRS, group, metric, paired, solved_within, versions
from .stats import quartiles, success_text, t_interval, wilson

MAIN = ("improved", "baseline", "rrtconnect", "rrtconnect-simplify")
"""The planners with a table per obstacle count; the others appear pooled."""
TIME_BUDGETS = np.geomspace(1e-4, 1.0, 81)
"""Planning-time budgets of the success curves, s (0.1 ms to 1 s)."""
CHECK_BUDGETS = np.geomspace(10, 1e5, 61)
"""Check budgets of the success curves, configurations."""


def _balls(c: int) -> str:
    return f"{c} ball{'s' if c > 1 else ''}"


def _ompl_params(records: list[Record]) -> PlannerParams:
    ompl = [r for r in records if PLANNERS[r.planner].extra == "ompl"]
    return ompl[0].params if ompl else PlannerParams()


def _header(records: list[Record], command: str, wall_s: float, n: int, new: int) -> list[str]:
    p = _ompl_params(records)
    ompl = [name for name in BENCH_PLANNERS if PLANNERS[name].extra == "ompl"]
    return [
        "# Benchmark: the paper's planners and OMPL's on one checker",
        "",
        f"Command: `{command}` ({n} scenarios per obstacle count, {len(records)} plans whose "
        f"planning times add up to {sum(r.plan_s for r in records):.0f} s; this run "
        f"planned {new} of them in {wall_s:.0f} s of wall clock, the rest came from the "
        f"results file). Date {time.strftime('%Y-%m-%d')}. Machine: "
        f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; "
        f"{versions()}.",
        "",
        "Scenarios from `repro.scenarios.generator` (goals in front of and above the start, "
        "balls between start and goal), never chosen or dropped by any planner's outcome; "
        "every planner on the analytic backend with its default parameters and on the same "
        "checker (`repro.planners.motion.Checker`): the same single-configuration verdict "
        "(plain floats, a few µs; `make bench` prints its cost) and the same exact adaptive "
        "motion validation (Schwarzer, Saha & Latombe), which OMPL calls through a Python "
        "`MotionValidator`. `checks` counts configurations whose verdict or clearance was "
        "computed, `motions` the motion validations: machine-independent costs.",
        "",
        f"OMPL planners ({', '.join(ompl)}): goal configurations from closed-form inverse "
        "kinematics (every collision-free solution within the limits; its time, "
        "`timing.ik_s`, is part of the planning time and is well under a millisecond), "
        "each planner stopped at its first exact solution, a fixed budget of "
        f"{p.ompl_iterations} termination polls per query with a wall-clock guard of "
        f"{p.ompl_time_guard:g} s (reached in "
        f"{sum(bool(r.extra.get('time_guard_hit')) for r in records)} queries), OMPL's seed "
        "reset for every query, so their results are reproducible too. Their 's_sum' is "
        "the number of path segments and their ΔX_sum the wrist's path along the joint-space "
        "segments. Left out: PRM and PRM* (their threaded roadmap construction deadlocks on "
        "Python callbacks), AORRTC (did not return) and BFMT* (the query after it crashed "
        "the process).",
        "",
    ]


def _success(g, planners: list[str], counts: list[int]) -> list[str]:
    L = [
        "## Success rate (Wilson 95 % interval)",
        "",
        "| planner | " + " | ".join(_balls(c) for c in counts) + " | all |",
        "|---|" + "---|" * (len(counts) + 1),
    ]
    for p in planners:
        cells = []
        for c in [*counts, None]:
            rs = [r for (q, k), v in g.items() if q == p and c in (None, k) for r in v]
            cells.append(success_text(sum(r.success for r in rs), len(rs)))
        L.append(f"| {p} | " + " | ".join(cells) + " |")
    return L


QUALITY = (
    ("s_sum", 1),
    ("dtheta_sum", 1),
    ("dx_sum", 1),
    ("plan_s", 1e3),
    ("checks", 1),
    ("motion_checks", 1),
)
QUALITY_HEAD = (
    "| planner | s_sum | Δθ_sum [rad] | ΔX_sum [m] | time [ms] | checks | motions | "
    "runs with extreme points |"
)


def _row(p: str, rs: list[Record]) -> str:
    ok = [r for r in rs if r.success]
    ext = sum(bool(r.extreme_points) for r in rs)
    ext_txt = f"{ext}/{len(rs)}" if PLANNERS[p].paper else "–"
    cells = [quartiles([metric(o, m) * scale for o in ok]) for m, scale in QUALITY]
    return f"| {p} | " + " | ".join(cells) + f" | {ext_txt} |"


def _quality(g, planners: list[str], counts: list[int]) -> list[str]:
    L = ["", "## Path quality and cost of successful plans: median [IQR]", ""]
    L += ["### All obstacle counts pooled", "", QUALITY_HEAD, "|---|" + "---|" * 7]
    for p in planners:
        L.append(_row(p, [r for (q, _), v in g.items() if q == p for r in v]))
    L.append("")
    for c in counts:
        L += [f"### {_balls(c)}", "", QUALITY_HEAD, "|---|" + "---|" * 7]
        L += [_row(p, g.get((p, c), [])) for p in planners if p in MAIN]
        L.append("")
    return L


def _pairs(records: list[Record], planners: list[str], counts: list[int]) -> list[str]:
    L = [
        "## Paired comparisons on scenarios both planners solved",
        "",
        "Mean difference (first − second) with its 95 % t interval; negative means the first "
        "is shorter, faster or cheaper.",
        "",
        "| pair | balls | n | Δθ_sum [rad] | ΔX_sum [m] | time [ms] | checks |",
        "|---|---|---|---|---|---|---|",
    ]
    for a, b in PAIRS:
        if a not in planners or b not in planners:
            continue
        for c in counts:
            cells = []
            n_pair = 0
            for name, scale in (("dtheta_sum", 1), ("dx_sum", 1), ("plan_s", 1e3), ("checks", 1)):
                d = [scale * v for v in paired(records, a, b, name, c)]
                n_pair = len(d)
                m, lo, hi = t_interval(d)
                cells.append(f"{m:+.4g} [{lo:+.4g}, {hi:+.4g}]" if n_pair > 1 else "–")
            L.append(f"| {a} − {b} | {c} | {n_pair} | " + " | ".join(cells) + " |")
    return L


def _budgets(records: list[Record], planners: list[str]) -> list[str]:
    L = [
        "",
        "## Success against a budget (all obstacle counts pooled)",
        "",
        "The share of all queries solved within a planning-time budget, and within a budget "
        "of configuration checks (`figures/benchmark_budget.png`).",
        "",
        "| planner | 10 ms | 30 ms | 100 ms | 1 s | 300 checks | 1,000 checks | 10,000 checks |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for p in planners:
        rs = [r for r in records if r.planner == p]
        t = solved_within(rs, "plan_s", (0.01, 0.03, 0.1, 1.0))
        c = solved_within(rs, "checks", (300, 1000, 10000))
        L.append(f"| {p} | " + " | ".join(f"{v:.0%}" for v in [*t, *c]) + " |")
    return L


def write_markdown(
    records: list[Record], path: Path, command: str, wall_s: float, n: int, new: int
) -> Path:
    """BENCHMARK.md: success with Wilson intervals, quality and costs, success against
    budgets, paired differences."""
    g = group(records)
    planners = [p for p in BENCH_PLANNERS if any(k[0] == p for k in g)]
    counts = sorted({k[1] for k in g})
    total = sum(r.plan_s for r in records)
    full = total * 200 / n / (os.cpu_count() or 1)
    L = _header(records, command, wall_s, n, new) + _success(g, planners, counts)
    L += _quality(g, planners, counts) + _pairs(records, planners, counts)
    L += _budgets(records, planners)
    L += [
        "",
        f"The full run (`repro bench obstacles`, 200 scenarios per count, "
        f"{len(records) * 200 // n} plans) costs about {full / 60:.0f} minutes of wall clock on "
        "this machine, scaled from these planning times.",
        "",
        "![success](figures/benchmark_success.png)",
        "",
        "![budget](figures/benchmark_budget.png)",
        "",
        "![distributions](figures/benchmark_distributions.png)",
        "",
    ]
    write_text_atomic(Path(path), "\n".join(L) + "\n")
    return Path(path)


def write_figures(records: list[Record], folder: Path) -> list[Path]:
    """Success against the obstacle count, success against time and check budgets, and the
    distributions of path length and time."""
    g = group(records)
    planners = [p for p in BENCH_PLANNERS if any(k[0] == p for k in g)]
    counts = sorted({k[1] for k in g})
    out = _success_figure(g, planners, counts, folder)
    out += _budget_figure(records, planners, folder)
    return out + _distribution_figure(g, planners, folder)


def _style(p: str) -> dict:
    main = p in MAIN
    return {"color": PLANNER_COLOURS[p], "lw": 2.0 if main else 1.0, "ls": "-" if main else "--"}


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
