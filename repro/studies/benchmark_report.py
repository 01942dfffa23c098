"""BENCHMARK.md and its two figures, from the benchmark's records (:mod:`.benchmark`)."""

from __future__ import annotations

import os
import platform
import time
from pathlib import Path

import numpy as np

from ..atomic import write_text_atomic
from ..planners.params import PlannerParams
from ..runs.record import Record
from ..viz.style import PLANNER_COLOURS, pyplot, save
from .benchmark import BENCH_PLANNERS, PAIRS, group, metric, paired, versions
from .stats import quartiles, t_interval, wilson


def _balls(c: int) -> str:
    return f"{c} ball{'s' if c > 1 else ''}"


def _rrt_params(records: list[Record]) -> PlannerParams:
    rrt = [r for r in records if r.planner.startswith("rrtconnect")]
    return rrt[0].params if rrt else PlannerParams()


def _header(records: list[Record], command: str, wall_s: float, n: int, new: int) -> list[str]:
    p = _rrt_params(records)
    return [
        "# Benchmark: the improved planner, the baseline and RRT-Connect",
        "",
        f"Command: `{command}` ({n} scenarios per obstacle count, {len(records)} plans whose "
        f"planning times add up to {sum(r.plan_s for r in records):.0f} s; this run "
        f"planned {new} of them in {wall_s:.0f} s of wall clock, the rest came from the "
        f"results file). Date {time.strftime('%Y-%m-%d')}. Machine: "
        f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; "
        f"{versions()}.",
        "",
        "Scenarios from `repro.scenarios.generator` (goals in front of and above the start, "
        "balls between start and goal); planners on the analytic backend with the default "
        "parameters; RRT-Connect from OMPL in the same three-joint space with the same "
        f"collision checker, motions checked every λ/10, a fixed budget of "
        f"{p.rrtconnect_iterations} iterations per query with a wall-clock guard of "
        f"{p.rrtconnect_time_guard:g} s (reached in "
        f"{sum(bool(r.extra.get('time_guard_hit')) for r in records)} queries), "
        "OMPL's seed reset for every query: RRT-Connect results are reproducible too. Its "
        "planning time includes the inverse kinematics that turns the workspace goal into goal "
        "configurations. RRT-Connect's 's_sum' is its number of path segments and its ΔX_sum "
        "the wrist's path along the joint-space segments.",
        "",
    ]


def _success(g, planners: list[str], counts: list[int]) -> list[str]:
    L = [
        "## Success rate (Wilson 95 % interval)",
        "",
        "| planner | " + " | ".join(_balls(c) for c in counts) + " |",
        "|---|" + "---|" * len(counts),
    ]
    for p in planners:
        cells = []
        for c in counts:
            rs = g.get((p, c), [])
            k = sum(r.success for r in rs)
            rate, lo, hi = wilson(k, len(rs))
            cells.append(f"{k}/{len(rs)} = {rate:.0%} [{lo:.0%}, {hi:.0%}]")
        L.append(f"| {p} | " + " | ".join(cells) + " |")
    return L


def _quality(g, planners: list[str], counts: list[int]) -> list[str]:
    L = ["", "## Path quality and time of successful plans: median [IQR]", ""]
    for c in counts:
        L += [
            f"### {_balls(c)}",
            "",
            "| planner | s_sum | Δθ_sum [rad] | ΔX_sum [m] | time [ms] | runs with extreme points |",
            "|---|---|---|---|---|---|",
        ]
        for p in planners:
            rs = g.get((p, c), [])
            ok = [r for r in rs if r.success]
            ext = sum(bool(r.extreme_points) for r in rs)
            ext_txt = f"{ext}/{len(rs)}" if not p.startswith("rrt") else "–"
            cells = [
                quartiles([metric(o, m) * scale for o in ok])
                for m, scale in (("s_sum", 1), ("dtheta_sum", 1), ("dx_sum", 1), ("plan_s", 1e3))
            ]
            L.append(f"| {p} | " + " | ".join(cells) + f" | {ext_txt} |")
        L.append("")
    return L


def _pairs(records: list[Record], planners: list[str], counts: list[int]) -> list[str]:
    L = [
        "## Paired comparisons on scenarios both planners solved",
        "",
        "Mean difference (first − second) with its 95 % t interval; negative means the first "
        "is shorter or faster.",
        "",
        "| pair | balls | n | Δθ_sum [rad] | ΔX_sum [m] | time [ms] |",
        "|---|---|---|---|---|---|",
    ]
    for a, b in PAIRS:
        if a not in planners or b not in planners:
            continue
        for c in counts:
            cells = []
            n_pair = 0
            for name, scale in (("dtheta_sum", 1), ("dx_sum", 1), ("plan_s", 1e3)):
                d = [scale * v for v in paired(records, a, b, name, c)]
                n_pair = len(d)
                m, lo, hi = t_interval(d)
                cells.append(f"{m:+.3f} [{lo:+.3f}, {hi:+.3f}]" if n_pair > 1 else "–")
            L.append(f"| {a} − {b} | {c} | {n_pair} | " + " | ".join(cells) + " |")
    return L


def write_markdown(
    records: list[Record], path: Path, command: str, wall_s: float, n: int, new: int
) -> Path:
    """BENCHMARK.md: success with Wilson intervals, quality and time, paired differences."""
    g = group(records)
    planners = [p for p in BENCH_PLANNERS if any(k[0] == p for k in g)]
    counts = sorted({k[1] for k in g})
    total = sum(r.plan_s for r in records)
    full = total * 200 / n / (os.cpu_count() or 1)
    L = _header(records, command, wall_s, n, new) + _success(g, planners, counts)
    L += _quality(g, planners, counts) + _pairs(records, planners, counts)
    L += [
        "",
        f"The full run (`repro bench obstacles`, 200 scenarios per count, "
        f"{len(records) * 200 // n} plans) costs about {full / 60:.0f} minutes of wall clock on "
        "this machine, scaled from these planning times; the RRT-Connect queries dominate.",
        "",
        "![success](figures/benchmark_success.png)",
        "",
        "![distributions](figures/benchmark_distributions.png)",
        "",
    ]
    write_text_atomic(Path(path), "\n".join(L) + "\n")
    return Path(path)


def write_figures(records: list[Record], folder: Path) -> list[Path]:
    """The success rates against the obstacle count, and the distributions of path length
    and time."""
    plt = pyplot()
    g = group(records)
    planners = [p for p in BENCH_PLANNERS if any(k[0] == p for k in g)]
    counts = sorted({k[1] for k in g})
    fig, ax = plt.subplots(figsize=(6.4, 4))
    for j, p in enumerate(planners):
        rates = [
            wilson(sum(r.success for r in g.get((p, c), [])), len(g.get((p, c), [])))
            for c in counts
        ]
        x = np.array(counts) + (j - 1.5) * 0.08
        y = np.array([r[0] for r in rates])
        err = np.clip(np.array([[r[0] - r[1] for r in rates], [r[2] - r[0] for r in rates]]), 0, 1)
        ax.errorbar(x, 100 * y, yerr=100 * err, marker="o", capsize=3, label=p, color=PLANNER_COLOURS[p])
    ax.set_xlabel("number of balls")
    ax.set_ylabel("success rate [%] (Wilson 95 % CI)")
    ax.set_xticks(counts)
    ax.set_ylim(0, 105)
    ax.set_title("Success against the number of obstacles", fontsize=10)
    ax.legend(fontsize=8)
    out = save(fig, folder / "benchmark_success")
    fig, axs = plt.subplots(1, 2, figsize=(9, 3.8))
    for ax, (name, label, scale) in zip(
        axs,
        (
            ("dx_sum", "end-point path length ΔX_sum [m]", 1.0),
            ("plan_s", "planning time [ms]", 1e3),
        ),
        strict=True,
    ):
        data = [
            [
                scale * metric(r, name)
                for k, rs in g.items()
                if k[0] == p
                for r in rs
                if r.success
            ]
            for p in planners
        ]
        ax.boxplot(data, tick_labels=[p.replace("-simplify", "\n+simplify") for p in planners])
        ax.set_ylabel(label)
        if name == "plan_s":
            ax.set_yscale("log")
    fig.suptitle("Successful plans, all obstacle counts pooled", fontsize=10)
    out += save(fig, folder / "benchmark_distributions")
    return out
