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
from .benchmark import (
    BENCH_PLANNERS,
    OPTIMUM,
    gap,
    group,
    metric,
    optima,
    paired,
    pairs_of,
    ran,
    solved_within,
    unpaired,
    versions,
)
from .benchmark_goals import complete_goals
from .sections import kept_block
from .stats import quartiles, success_text
from .tables import difference_cell, markdown_table

MAIN: tuple[str, ...] = (
    "improved",
    "baseline",
    "improved-complete",
    "rrtconnect",
    "rrtconnect-simplify",
)
"""The built-in planners with a table per obstacle count; the other built-in ones appear
pooled (:func:`main_planners`: every plug-in that ran has its tables too)."""


def main_planners(planners: list[str]) -> list[str]:
    """Those of ``planners`` with a table per obstacle count: :data:`MAIN` and plug-ins."""
    return [p for p in planners if p in MAIN or p not in PLANNERS]


def _extra(name: str) -> str | None:
    """The optional extra planner ``name`` needs (None for a plug-in)."""
    spec = PLANNERS.get(name)
    return spec.extra if spec else None


def _balls(c: int) -> str:
    return f"{c} ball{'s' if c > 1 else ''}"


def _ompl_params(records: list[Record]) -> PlannerParams:
    ompl = [r for r in records if _extra(r.planner) == "ompl"]
    return ompl[0].params if ompl else PlannerParams()


def _header(records: list[Record], command: str, wall_s: float, n: int, new: int) -> list[str]:
    p = _ompl_params(records)
    ompl = [name for name in BENCH_PLANNERS if PLANNERS[name].extra == "ompl"]
    return [
        "# Benchmark: the paper's planners and OMPL's on one checker",
        "",
        "Written by `make benchmark` (or `make benchmark-full`), not by `make reproduce`: its "
        "numbers, timings included, are those of the run named here, on the machine and date "
        "it gives.",
        "",
        f"Command: `{command}` ({n} scenarios per obstacle count and family, {len(records)} plans whose "
        f"planning times add up to {sum(r.plan_s for r in records):.0f} s; this run "
        f"planned {new} of them in {wall_s:.0f} s of wall clock, the rest came from the "
        f"results file). Date {time.strftime('%Y-%m-%d')}. Machine: "
        f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; "
        f"{versions()}.",
        "",
        "Scenarios from `repro.scenarios.generator` in both generated families (`head-on`: "
        "balls on or near the straight start–goal line; `paper-like`: placed by the features "
        "of the paper's two published scenarios), never chosen or dropped by any planner's "
        "outcome; "
        "every planner on the analytic backend with its default parameters and on the same "
        "checker (`repro.planners.motion.Checker`): the same single-configuration verdict "
        "(plain floats, a few µs; `make bench` prints its cost) and the same exact adaptive "
        "motion validation (Schwarzer, Saha & Latombe), which OMPL calls through a Python "
        "`MotionValidator`. `checks` counts configurations whose verdict or clearance was "
        "computed, `motions` the motion validations: machine-independent costs, counted for "
        "every planner by the same compiled kernels into its checker's one counts array "
        "(`repro.kernels.checks`). The yardstick `lattice-astar` runs those kernels inside "
        "its compiled search loop (configuration verdicts analytic there, as every motion "
        "is), so its counts mean what the others' mean (tested on the same queries), but its "
        "time, free of the checker's per-call cost, is not comparable with theirs.",
        "",
        f"OMPL planners ({', '.join(ompl)}): goal configurations from closed-form inverse "
        "kinematics (every collision-free solution within the limits; its time, "
        "`timing.ik_s`, is part of the planning time and is well under a millisecond), "
        "each planner stopped at its first exact solution, a fixed budget of "
        f"{p.ompl_iterations} termination polls per query with a wall-clock guard of "
        f"{p.ompl_time_guard:g} s (reached in "
        f"{sum(bool(r.details.time_guard_hit) for r in records)} queries), OMPL's seed "
        "reset for every query, so their results are reproducible too. Their 's_sum' is "
        "the number of path segments and their ΔX_sum the wrist's path along the joint-space "
        "segments. Left out: PRM and PRM* (their threaded roadmap construction deadlocks on "
        "Python callbacks), AORRTC (did not return) and BFMT* (the query after it crashed "
        "the process).",
        "",
    ]


def _success(g, planners: list[str], counts: list[int]) -> list[str]:
    rows = []
    for p in planners:
        cells = [p]
        for c in [*counts, None]:
            rs = [r for (q, k), v in g.items() if q == p and c in (None, k) for r in v]
            cells.append(success_text(sum(r.success for r in rs), len(rs)))
        rows.append(cells)
    head = ["planner", *(_balls(c) for c in counts), "all"]
    return ["## Success rate (Wilson 95 % interval)", "", *markdown_table(head, rows)]


QUALITY = (
    ("s_sum", 1),
    ("dtheta_sum", 1),
    ("dx_sum", 1),
    ("plan_s", 1e3),
    ("checks", 1),
    ("motion_checks", 1),
)
QUALITY_HEAD = (
    "| planner | s_sum | Δθ_sum [rad] | Δθ gap to the optimum [%] | ΔX_sum [m] | time [ms] | "
    "checks | motions | min clearance [mm] | passes within 1 cm | runs with extreme points |"
)
QUALITY_RULE = "|---|" + "---|" * 10


def _row(p: str, rs: list[Record], best: dict[str, float]) -> str:
    ok = [r for r in rs if r.success]
    ext = sum(bool(r.extreme_points) for r in rs)
    apf = p in PLANNERS and _extra(p) != "ompl" and p != OPTIMUM  # can be trapped
    ext_txt = f"{ext}/{len(rs)}" if apf else "–"
    cells = [quartiles([metric(o, m) * scale for o in ok]) for m, scale in QUALITY]
    gaps = [v for v in (gap(o, best) for o in ok) if np.isfinite(v)]
    cells.insert(2, quartiles(gaps) if gaps else "–")
    clear = [1e3 * o.min_clearance for o in ok if o.min_clearance is not None]
    near = sum(c < 10.0 for c in clear)
    cells += [quartiles(clear), f"{near}/{len(clear)}" if clear else "–"]
    return f"| {p} | " + " | ".join(cells) + f" | {ext_txt} |"


def _quality(g, planners: list[str], counts: list[int]) -> list[str]:
    best = optima([r for v in g.values() for r in v])
    L = ["", "## Path quality and cost of successful plans: median [IQR]", ""]
    L += [
        "The gap is each plan's Δθ_sum over the optimum of its scenario on the paper's "
        "λ-lattice (`lattice-astar`, least Δθ_sum, every move proved free by the same "
        "validator), in percent. OMPL's paths are continuous, not lattice paths, and can "
        "undercut it. The clearance is each plan's smallest link-ball clearance along its "
        "executed path (`min_clearance`, sampled every 10⁻³ rad, within 1 mm of the true "
        "minimum).",
        "",
    ]
    L += ["### All obstacle counts pooled", "", QUALITY_HEAD, QUALITY_RULE]
    for p in planners:
        L.append(_row(p, [r for (q, _), v in g.items() if q == p for r in v], best))
    L.append("")
    for c in counts:
        L += [f"### {_balls(c)}", "", QUALITY_HEAD, QUALITY_RULE]
        L += [_row(p, g.get((p, c), []), best) for p in main_planners(planners)]
        L.append("")
    return L


def _pairs(records: list[Record], planners: list[str], counts: list[int]) -> list[str]:
    L = [
        "## Paired comparisons on scenarios both planners solved",
        "",
        "Mean difference (first − second) with its 95 % t interval over the scenarios both "
        "planners solved (n; each scenario is planned once per planner, so the scenario is the "
        "unit); negative means the first is shorter, faster or cheaper. `dropped` counts the "
        "scenarios the comparison leaves out because one of the two failed: a planner that "
        "fails more often is compared on the easier scenarios only.",
        "",
        "| pair | balls | n | dropped | Δθ_sum [rad] | ΔX_sum [m] | time [ms] | checks |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for a, b in pairs_of(planners):
        for c in counts:
            cells = []
            n_pair = 0
            for name, scale in (("dtheta_sum", 1), ("dx_sum", 1), ("plan_s", 1e3), ("checks", 1)):
                d = [scale * v for v in paired(records, a, b, name, c)]
                n_pair = len(d)
                cells.append(difference_cell(d))
            drop = unpaired(records, a, b, c)
            L.append(f"| {a} − {b} | {c} | {n_pair} | {drop} | " + " | ".join(cells) + " |")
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
    total = sum(r.plan_s for r in records)
    full = total * 200 / n / (os.cpu_count() or 1)
    L = _header(records, command, wall_s, n, new)
    families = list(dict.fromkeys(r.tags.get("family", "head-on") for r in records))
    for fam in families:
        mine = [r for r in records if r.tags.get("family", "head-on") == fam]
        g = group(mine)
        planners = ran(mine)
        counts = sorted({k[1] for k in g})
        block = _success(g, planners, counts) + _quality(g, planners, counts)
        block += _pairs(mine, planners, counts)
        L += [f"# Family `{fam}`", ""] + block + [""]
    planners = ran(records)
    L += ["# Both families", ""]
    L += _budgets(records, planners) + complete_goals(records)
    L += [
        "",
        f"The full run (`repro bench obstacles`, 200 scenarios per count, "
        f"{len(records) * 200 // n} plans) costs about {full / 60:.0f} minutes of wall clock on "
        "this machine, scaled from these planning times.",
        "",
        "The figures pool both families.",
        "",
        "![success](figures/benchmark_success.png)",
        "",
        "![budget](figures/benchmark_budget.png)",
        "",
        "![distributions](figures/benchmark_distributions.png)",
        "",
    ]
    kept = kept_block(Path(path))  # the MotionBenchMaker sections of `repro benchmark-mbm`
    write_text_atomic(Path(path), "\n".join(L + ([kept] if kept else [])) + "\n")
    return Path(path)
