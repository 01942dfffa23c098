"""``repro bench SUITE`` / ``make benchmark``: the improved planner, the baseline and OMPL's
RRT-Connect (with and without path simplification) on many generated scenarios.

Suite ``obstacles``: for 1, 2, 3, 4 and 5 balls, N scenarios each from the seeded generator
(:mod:`repro.generator`; scenario i of count c from ``SeedSequence([seed, c]).spawn(N)[i]``),
every scenario solved by every planner with planner seed i.  Reported per planner and count:
success with a Wilson 95 % interval; median and interquartile range of s_sum (path states
for RRT-Connect), Delta-theta_sum, Delta-X_sum and planning time; the rate of extreme points;
and paired differences on the scenarios both planners of a pair solved, with a 95 % t
interval.
"""

from __future__ import annotations

import math
import platform
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .generator import generate, to_toml
from .io import write_text_atomic
from .sweep import SweepTask

COUNTS = (1, 2, 3, 4, 5)
BENCH_PLANNERS = ("improved", "baseline", "rrtconnect", "rrtconnect-simplify")
PAIRS = (("improved", "baseline"), ("improved", "rrtconnect-simplify"), ("improved", "rrtconnect"))


def suite_tasks(
    n: int,
    seed: int = 2020,
    counts: Sequence[int] = COUNTS,
    planners: Sequence[str] = BENCH_PLANNERS,
    backend: str = "analytic",
    time_budget: float = 10.0,
    rrt_iterations: int = 5000,
) -> list[SweepTask]:
    """The ``obstacles`` suite as sweep tasks."""
    from .experiments import code_hash

    code = code_hash()
    tasks = []
    for c in counts:
        for i, ss in enumerate(np.random.SeedSequence([seed, c]).spawn(n)):
            name = f"bench-{c}b-{i}"
            sc, _ = generate(c, np.random.default_rng(ss), name)
            text = to_toml(sc)
            for p in planners:
                tasks.append(
                    SweepTask(
                        text,
                        name,
                        p,
                        i,
                        backend,
                        (),
                        (("obstacles", c),),
                        time_budget,
                        rrt_iterations,
                        code,
                    )
                )
    return tasks


def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float, float]:
    """Success rate and its Wilson score interval."""
    if n == 0:
        return (math.nan, math.nan, math.nan)
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return p, max(0.0, centre - half), min(1.0, centre + half)


def t_interval(x: Sequence[float]) -> tuple[float, float, float]:
    """Mean and its 95 % t interval."""
    from scipy import stats

    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        return (float(x.mean()) if len(x) else math.nan, math.nan, math.nan)
    m = float(x.mean())
    h = float(stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x)))
    return m, m - h, m + h


def _quart(v: Sequence[float]) -> str:
    if not len(v):
        return "–"
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    return f"{med:.3g} [{q1:.3g}, {q3:.3g}]"


def group(records: list[dict]) -> dict[tuple[str, int], list[dict]]:
    out: dict[tuple[str, int], list[dict]] = {}
    for r in records:
        key = (r["task"]["planner"], r["task"]["tags"]["obstacles"])
        out.setdefault(key, []).append(r)
    return out


def paired(records: list[dict], a: str, b: str, metric: str, count: int):
    """Differences a - b of ``metric`` on scenarios of ``count`` balls both solved."""
    by = {}
    for r in records:
        t = r["task"]
        if t["tags"]["obstacles"] == count and r["result"]["success"]:
            by[(t["planner"], t["scenario_name"])] = r["result"][metric]
    names = sorted({n for p, n in by if p == a} & {n for p, n in by if p == b})
    return [by[(a, n)] - by[(b, n)] for n in names]


def versions() -> str:
    import importlib.metadata as md

    out = []
    for pkg in ("numpy", "scipy", "pybullet", "matplotlib", "ompl", "distributed"):
        try:
            out.append(f"{pkg} {md.version(pkg)}")
        except md.PackageNotFoundError:
            out.append(f"{pkg} (not installed)")
    return ", ".join(out)


def write_markdown(
    records: list[dict], path: Path, command: str, wall_s: float, n: int, new: int
) -> Path:
    g = group(records)
    planners = [p for p in BENCH_PLANNERS if any(k[0] == p for k in g)]
    counts = sorted({k[1] for k in g})
    import os

    L = [
        "# Benchmark: the improved planner, the baseline and RRT-Connect",
        "",
        f"Command: `{command}` ({n} scenarios per obstacle count, {len(records)} plans whose "
        f"planning times add up to {sum(r['result']['plan_s'] for r in records):.0f} s; this run "
        f"planned {new} of them in {wall_s:.0f} s of wall clock, the rest came from the "
        f"results file). Date {time.strftime('%Y-%m-%d')}. Machine: "
        f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; "
        f"{versions()}.",
        "",
        "Scenarios from `repro.generator` (goals in front of and above the start, balls between "
        "start and goal); planners on the analytic backend with the default parameters; "
        "RRT-Connect from OMPL in the same three-joint space with the same collision checker, "
        f"motions checked every λ/10, a fixed budget of {records[0]['task']['rrt_iterations']} "
        f"iterations per query with a wall-clock guard of {records[0]['task']['time_budget']:g} s "
        f"(reached in {sum(bool(r['result'].get('time_guard_hit')) for r in records)} queries), "
        "OMPL's seed reset for every query: RRT-Connect results are reproducible too. Its "
        "planning time includes the inverse kinematics that turns the workspace goal into goal "
        "configurations. RRT-Connect's 's_sum' is its number of path segments and its ΔX_sum "
        "the wrist's path along the joint-space segments.",
        "",
        "## Success rate (Wilson 95 % interval)",
        "",
        "| planner | " + " | ".join(f"{c} ball{'s' if c > 1 else ''}" for c in counts) + " |",
        "|---|" + "---|" * len(counts),
    ]
    for p in planners:
        cells = []
        for c in counts:
            rs = g.get((p, c), [])
            k = sum(r["result"]["success"] for r in rs)
            rate, lo, hi = wilson(k, len(rs))
            cells.append(f"{k}/{len(rs)} = {rate:.0%} [{lo:.0%}, {hi:.0%}]")
        L.append(f"| {p} | " + " | ".join(cells) + " |")
    L += ["", "## Path quality and time of successful plans: median [IQR]", ""]
    for c in counts:
        L += [
            f"### {c} ball{'s' if c > 1 else ''}",
            "",
            "| planner | s_sum | Δθ_sum [rad] | ΔX_sum [m] | time [ms] | runs with extreme points |",
            "|---|---|---|---|---|---|",
        ]
        for p in planners:
            rs = g.get((p, c), [])
            ok = [r["result"] for r in rs if r["result"]["success"]]
            ext = sum(bool(r["result"]["extreme_points"]) for r in rs)
            ext_txt = f"{ext}/{len(rs)}" if not p.startswith("rrt") else "–"
            L.append(
                f"| {p} | {_quart([o['s_sum'] for o in ok])} | "
                f"{_quart([o['dtheta_sum'] for o in ok])} | {_quart([o['dx_sum'] for o in ok])} | "
                f"{_quart([1e3 * o['plan_s'] for o in ok])} | {ext_txt} |"
            )
        L.append("")
    L += [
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
            for metric, scale in (("dtheta_sum", 1), ("dx_sum", 1), ("plan_s", 1e3)):
                d = [scale * v for v in paired(records, a, b, metric, c)]
                n_pair = len(d)
                m, lo, hi = t_interval(d)
                cells.append(f"{m:+.3f} [{lo:+.3f}, {hi:+.3f}]" if n_pair > 1 else "–")
            L.append(f"| {a} − {b} | {c} | {n_pair} | " + " | ".join(cells) + " |")
    total = sum(r["result"]["plan_s"] for r in records)
    full = total * 200 / n / (os.cpu_count() or 1)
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


def write_figures(records: list[dict], folder: Path) -> list[Path]:
    from .figures import _plt, save

    plt = _plt()
    g = group(records)
    planners = [p for p in BENCH_PLANNERS if any(k[0] == p for k in g)]
    counts = sorted({k[1] for k in g})
    colours = {
        "improved": "#1f77b4",
        "baseline": "#ff7f0e",
        "rrtconnect": "#2ca02c",
        "rrtconnect-simplify": "#9467bd",
    }
    fig, ax = plt.subplots(figsize=(6.4, 4))
    for j, p in enumerate(planners):
        rates = [
            wilson(sum(r["result"]["success"] for r in g.get((p, c), [])), len(g.get((p, c), [])))
            for c in counts
        ]
        x = np.array(counts) + (j - 1.5) * 0.08
        y = np.array([r[0] for r in rates])
        err = np.clip(np.array([[r[0] - r[1] for r in rates], [r[2] - r[0] for r in rates]]), 0, 1)
        ax.errorbar(x, 100 * y, yerr=100 * err, marker="o", capsize=3, label=p, color=colours[p])
    ax.set_xlabel("number of balls")
    ax.set_ylabel("success rate [%] (Wilson 95 % CI)")
    ax.set_xticks(counts)
    ax.set_ylim(0, 105)
    ax.set_title("Success against the number of obstacles", fontsize=10)
    ax.legend(fontsize=8)
    out = save(fig, folder / "benchmark_success")
    fig, axs = plt.subplots(1, 2, figsize=(9, 3.8))
    for ax, (metric, label, scale) in zip(
        axs,
        (
            ("dx_sum", "end-point path length ΔX_sum [m]", 1.0),
            ("plan_s", "planning time [ms]", 1e3),
        ),
        strict=True,
    ):
        data = [
            [
                scale * r["result"][metric]
                for k, rs in g.items()
                if k[0] == p
                for r in rs
                if r["result"]["success"]
            ]
            for p in planners
        ]
        ax.boxplot(data, tick_labels=[p.replace("-simplify", "\n+simplify") for p in planners])
        ax.set_ylabel(label)
        if metric == "plan_s":
            ax.set_yscale("log")
    fig.suptitle("Successful plans, all obstacle counts pooled", fontsize=10)
    out += save(fig, folder / "benchmark_distributions")
    return out
