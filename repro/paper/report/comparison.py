"""The report's comparison with RRT-Connect on the paper's own scenarios, on one checker,
and what the exact motion validation did in every run of the report."""

from __future__ import annotations

import statistics

from ...planners.catalogue import PAPER_PLANNERS
from ...planners.extras import install_command
from ...planners.motion import MAX_EVALUATIONS, MIN_RESOLUTION
from ...runs.record import Record
from ...studies.stats import cluster_bootstrap
from ..config import OMPL_COMPARED

COMPARED = (*PAPER_PLANNERS, *OMPL_COMPARED)
"""The planners of the comparison: the paper's two and OMPL's RRT-Connect."""


def _median(values: list[float], fmt: str) -> str:
    return format(statistics.median(values), fmt) if values else "–"


def comparison_section(results: list[Record]) -> list[str]:
    """Success, path length, checks and time of the paper's planners beside RRT-Connect's on
    the Sec. 5 and Tables 5-7 scenarios (min_force selection, every seed)."""
    rs = [r for r in results if r.planner in COMPARED and r.selection == "min_force"]
    if not any(r.planner.startswith("rrtconnect") for r in rs):
        return [
            "## Against RRT-Connect on the paper's scenarios",
            "",
            f"Not made: OMPL is not installed (`{install_command('ompl')}`).",
            "",
        ]
    n_scen = len({r.scenario for r in rs})
    L = [
        "## Against RRT-Connect on the paper's scenarios",
        "",
        f"Not in the paper. The {n_scen} scenarios of Sec. 5.1, 5.2 and Tables 5–7, every "
        "seed, planned by the paper's two methods and by OMPL's RRT-Connect (with and without "
        "path simplification) on the same backend and the same checker "
        "(`repro.planners.motion.Checker`: one single-configuration verdict, one exact "
        "motion validation, both counted). RRT-Connect's goal states are the closed-form "
        "inverse-kinematics solutions. `checks` are configurations whose verdict or "
        "clearance was computed, `motions` motion validations: costs that do not depend on "
        "the machine. Medians over the successful plans; ΔX_sum along the executed "
        "joint-space motion.  Only seeded, machine-independent quantities appear here, so "
        "this report stays byte-identical between runs.",
        "",
        "| planner | solved | ΔX_sum [m] | Δθ_sum [rad] | checks | motions | min clearance "
        "[mm]: median (10th percentile) | solved runs passing within 1 cm |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for p in COMPARED:
        mine = [r for r in rs if r.planner == p]
        ok = [r for r in mine if r.success]
        clear = [1e3 * r.min_clearance for r in ok if r.min_clearance is not None]
        near = sum(c < 10.0 for c in clear)
        low = f"{statistics.quantiles(clear, n=10)[0]:.1f}" if len(clear) > 1 else "–"
        L.append(
            f"| {p} | {len(ok)}/{len(mine)} | "
            f"{_median([r.dx_executed for r in ok], '.3f')} | "
            f"{_median([r.dtheta_sum for r in ok], '.3f')} | "
            f"{_median([float(r.checks) for r in ok], '.0f')} | "
            f"{_median([float(r.motion_checks) for r in ok], '.0f')} | "
            f"{_median(clear, '.1f')} ({low}) | {near}/{len(clear)} = "
            f"{near / max(1, len(clear)):.0%} |"
        )
    L += ["", _verdict(rs), "", _clearance_text(rs), "", *_motion_note(results), ""]
    return L


def _clearance_text(rs: list[Record]) -> str:
    """How close each planner passes, in words, from the same runs."""
    parts, med = [], {}
    for p in COMPARED:
        clear = [1e3 * r.min_clearance for r in rs
                 if r.planner == p and r.success and r.min_clearance is not None]
        if clear:
            near = sum(c < 10.0 for c in clear) / len(clear)
            med[p] = statistics.median(clear)
            parts.append(f"{p} {med[p]:.1f} mm ({near:.0%} within 1 cm)")
    closer = [p for p in PAPER_PLANNERS if p in med and med[p] < med.get("rrtconnect", 0.0)]
    tail = (
        f" The {' and the '.join(closer)} planner{'s' * (len(closer) > 1)} of the paper "
        f"pass{'es' * (len(closer) == 1)} closer to the balls than RRT-Connect: nothing in "
        "the method keeps a margin beyond the link radius."
        if closer
        else ""
    )
    return (
        "How close they pass (`min_clearance`, the smallest link-ball clearance along the "
        "executed path, within 1 mm of a dense re-check): the median solved run of "
        + "; ".join(parts) + "." + tail
    )


def _verdict(rs: list[Record]) -> str:
    """The comparison in words, computed from the medians."""

    def med(p: str, f) -> float:
        ok = [f(r) for r in rs if r.planner == p and r.success]
        return statistics.median(ok) if ok else float("nan")

    def rate(p: str) -> float:
        mine = [r for r in rs if r.planner == p]
        return sum(r.success for r in mine) / max(1, len(mine))

    imp_c, rrt_c = med("improved", lambda r: r.checks), med("rrtconnect", lambda r: r.checks)
    ratio = imp_c / rrt_c if rrt_c < imp_c else rrt_c / imp_c
    fewer = "fewer" if rrt_c < imp_c else "more"
    est, lo, hi, used, dropped = paired_by_scenario(
        rs, "rrtconnect-simplify", "improved", lambda r: r.dx_executed
    )
    if lo > 0:
        word = "longer than"
    elif hi < 0:
        word = "shorter than"
    else:
        word = "not shown to differ from"
    return (
        f"RRT-Connect solved {rate('rrtconnect'):.0%} of these queries and the improved "
        f"planner {rate('improved'):.0%}. RRT-Connect's median plan checks {ratio:.0f} times "
        f"{fewer} configurations ({rrt_c:.0f} against {imp_c:.0f}). After simplification its "
        f"wrist path is {word} the improved planner's: paired by scenario over {used} "
        f"scenarios, simplified minus improved ΔX_sum {est:+.3f} m (95 % cluster bootstrap "
        f"[{lo:+.3f}, {hi:+.3f}]; {dropped} runs that not both solved left out). Planning "
        "times depend on the machine and are left to `BENCHMARK.md`, which extends this "
        "comparison to generated scenarios and more of OMPL's planners."
    )


def paired_by_scenario(
    rs: list[Record], a: str, b: str, metric
) -> tuple[float, float, float, int, int]:
    """Planner ``a`` minus planner ``b`` in ``metric``, paired by (scenario, seed) over the
    runs both solved, each scenario's mean difference one cluster: (mean, 95 % cluster
    bootstrap lo, hi, scenarios used, runs left out because not both solved)."""
    runs = {(r.planner, r.scenario, r.seed): r for r in rs}
    keys = sorted({(s, seed) for p, s, seed in runs if p == a} & {(s, seed) for p, s, seed in runs if p == b})
    by: dict[str, list[float]] = {}
    dropped = 0
    for s, seed in keys:
        ra, rb = runs[(a, s, seed)], runs[(b, s, seed)]
        if ra.success and rb.success:
            by.setdefault(s, []).append(metric(ra) - metric(rb))
        else:
            dropped += 1
    est, lo, hi = cluster_bootstrap(list(by.values()))
    return est, lo, hi, len(by), dropped


def _motion_note(results: list[Record]) -> list[str]:
    motions = sum(r.motion_checks for r in results)
    unproven = sum(r.motion_unproven for r in results)
    return [
        f"Motion validation in all {len(results)} plans of this report: {motions} motions "
        f'validated, {unproven} of them ended "not provably free" (a half-motion shorter '
        f"than {MIN_RESOLUTION:g} rad, or {MAX_EVALUATIONS} clearances, without a verdict) "
        "and were refused. Every planner's motions go through the exact adaptive test of "
        "Schwarzer, Saha & Latombe (free when the two ends' clearances exceed the sweep "
        "bound, else bisected). It replaced a λ/10-sampled test whose uniform bound refused "
        "every motion once a link came within about 1.4 mm of a ball, so that "
        "`scenarios/head-on/table5/s2.toml` (improved, seed 0) froze at step 31; "
        "`tests/planners/test_frozen.py` checks that no planner ends frozen while a provably "
        "free move exists."
    ]
