"""The report's yardstick: each planner's excess over the optimal path on the paper's own
lambda-lattice (:mod:`repro.planners.lattice_astar`), on Sec. 5.1, 5.2 and Tables 5-7."""

from __future__ import annotations

import statistics

from ...runs.record import Record
from .. import data as paper
from ..config import OMPL_COMPARED, PAPER_SCENARIOS, SEEDS, TABLES, PaperConfig

ASTAR = "lattice-astar"
COSTS = {"dtheta": "dtheta_sum", "steps": "s_sum", "dx": "dx_sum"}
"""The A* cost of each of the paper's metrics (Eqs. 18-21), by cost name."""
LABELS = {"dtheta": "Δθ_sum [rad]", "steps": "s_sum", "dx": "ΔX_sum [m]"}
GAP_PLANNERS = ("improved", "baseline", *OMPL_COMPARED)
"""The planners whose excess over the optimum the summary lists."""
PAPER_RUNS = {"paper-5.1": paper.SEC51, "paper-5.2": paper.SEC52}


def optimum_tasks(c: PaperConfig) -> list:
    """A* under each cost on the paper's scenarios and the tables' (deterministic: seed 0)."""
    scenarios = [*PAPER_SCENARIOS, *(s for t in TABLES for s in c.table_scenarios(t))]
    return [c.task(s, ASTAR, 0, astar_cost=cost) for s in scenarios for cost in COSTS]


def optima(results: list[Record]) -> dict[tuple[str, str], Record]:
    """The A* record of each (scenario, cost)."""
    return {(r.scenario, r.params.astar_cost): r for r in results if r.planner == ASTAR}


def excess(value: float, best: float) -> float:
    """How much longer than the optimum, in percent."""
    return 100.0 * (value - best) / best


def _cell(r: Record | None, metric: str, best: Record, digits: int) -> str:
    if r is None or not r.success:
        return "failed | –"
    v = float(getattr(r, metric))
    return f"{v:.{digits}f} | {excess(v, float(getattr(best, metric))):+.0f} %"


def _seed0(results: list[Record], scenario: str, planner: str) -> Record | None:
    for r in results:
        if (r.scenario, r.planner, r.seed, r.selection) == (scenario, planner, 0, "min_force"):
            return r
    return None


def _scenario_rows(results: list[Record], best: dict) -> list[str]:
    L = []
    for (scenario, cost), opt in best.items():
        if cost != "dtheta":
            continue
        if not opt.success:
            L.append(f"| {scenario} | none on the lattice | – | – | – | – | – | – | – |")
            continue
        ref = PAPER_RUNS.get(scenario)
        theirs = "– | –"
        if ref is not None:
            th = ref["dtheta_sum"]
            theirs = f"{th:.4f} | {excess(th, opt.dtheta_sum):+.0f} %"
        imp, base = (_seed0(results, scenario, p) for p in ("improved", "baseline"))
        L.append(
            f"| {scenario} | {opt.dtheta_sum:.4f} | {opt.s_sum} | {theirs} | "
            f"{_cell(imp, 'dtheta_sum', opt, 4)} | {_cell(base, 'dtheta_sum', opt, 4)} |"
        )
    return L


def _median_excess(results: list[Record], best: dict, planner: str, cost: str) -> str:
    metric = COSTS[cost]
    if planner in OMPL_COMPARED and cost == "steps":
        return "not comparable"
    gaps = []
    for r in results:
        opt = best.get((r.scenario, cost))
        if (
            r.planner == planner
            and r.success
            and r.selection == "min_force"
            and opt is not None
            and opt.success
            and r.scenario not in PAPER_SCENARIOS
        ):
            gaps.append(excess(float(getattr(r, metric)), float(getattr(opt, metric))))
    if not gaps:
        return "–"
    return f"{statistics.median(gaps):+.0f} % ({len(gaps)})"


def optimum_section(results: list[Record]) -> list[str]:
    """The optimality-gap tables and what they say about Sec. 5.1's 4.1783 rad."""
    best = optima(results)
    if not best:
        return []
    o51, o52 = best[("paper-5.1", "dtheta")], best[("paper-5.2", "dtheta")]
    expanded = [int(r.extra.get("expanded", 0)) for r in best.values()]
    L = [
        "## How far from the best path: the optimum on the paper's own lattice",
        "",
        "Not in the paper, which compares two heuristics with each other but never with the "
        "best possible path. `lattice-astar` (`repro/planners/lattice_astar.py`) searches the "
        "same λ-lattice the paper's planner walks (joints 1–3, the 26 moves of Sec. 4.3 step "
        "(4) less staying, Table 1's limits, every move proved free by the same exact motion "
        "validator) with an admissible, consistent heuristic, so it returns the path of least "
        "Δθ_sum (Eqs. 18–19), least s_sum or least ΔX_sum (Eqs. 20–21) at resolution λ, or a "
        "proof that none exists. Each metric is optimised on its own (three searches per "
        f"scenario; at most {max(expanded)} nodes expanded of the lattice's 3.9 million).",
        "",
        "**Is Sec. 5.1's 4.1783 rad close to the best possible?** No: the lattice optimum "
        f"of Δθ_sum for 5.1 is {o51.dtheta_sum:.4f} rad in {o51.s_sum} steps, so the paper's "
        f"path turns the joints {excess(paper.SEC51['dtheta_sum'], o51.dtheta_sum):.0f} % "
        f"more than needed (ours: {excess(_seed0(results, 'paper-5.1', 'improved').dtheta_sum, o51.dtheta_sum):.0f} %). "
        f"For 5.2 the optimum is {o52.dtheta_sum:.4f} rad in {o52.s_sum} steps against the "
        f"paper's {paper.SEC52['dtheta_sum']} rad "
        f"({excess(paper.SEC52['dtheta_sum'], o52.dtheta_sum):+.0f} %).",
        "",
        "Δθ_sum per scenario, seed 0 (excess over the optimum in percent; the paper's "
        "planner only on its own two scenarios, since Tables 5–7's scenarios are not "
        "published):",
        "",
        "| scenario | optimum Δθ_sum | its steps | paper | excess | improved | excess | "
        "baseline | excess |",
        "|---|---|---|---|---|---|---|---|---|",
        *_scenario_rows(results, best),
        "",
        f"Median excess over the optimum of each metric on the 18 table scenarios, every "
        f"seed ({len(SEEDS)}) of every successful plan (how many in parentheses):",
        "",
        "| planner | " + " | ".join(LABELS[c] for c in COSTS) + " |",
        "|---|---|---|---|",
    ]
    for p in GAP_PLANNERS:
        cells = [_median_excess(results, best, p, cost) for cost in COSTS]
        if all(c in ("–", "not comparable") for c in cells):
            continue
        L.append(f"| {p} | " + " | ".join(cells) + " |")
    L += [
        "",
        "RRT-Connect's paths are not lattice paths: its Δθ_sum is the L1 length of a "
        "continuous joint path, which can undercut the lattice optimum (a negative excess); "
        "its s_sum counts path states, not λ-steps. `lattice-astar`'s configuration "
        "verdicts are the compiled Table 2 test on either backend (identical to PyBullet's, "
        "tested).",
        "",
    ]
    return L
