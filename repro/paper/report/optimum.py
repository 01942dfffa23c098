"""The report's yardstick: each planner's excess over the optimal path on the paper's own
lambda-lattice (:mod:`repro.planners.lattice_astar`), on Sec. 5.1, 5.2 and Tables 5-7."""

from __future__ import annotations

import statistics

from ...runs.record import Record
from ...studies.benchmark import OPTIMUM, excess, metric
from .. import data as paper
from ..config import OMPL_COMPARED, PAPER_SCENARIOS, SEEDS, TABLES, PaperConfig

COSTS = {"dtheta": "dtheta_sum", "steps": "s_sum", "dx": "dx_sum"}
"""The A* cost of each of the paper's metrics (Eqs. 18-21), by cost name."""
LABELS = {"dtheta": "Δθ_sum [rad]", "steps": "s_sum", "dx": "ΔX_sum [m]"}
GAP_PLANNERS = ("improved", "baseline", "improved-complete", *OMPL_COMPARED)
"""The planners whose excess over the optimum the summary lists."""
PAPER_RUNS = {"paper-5.1": paper.SEC51, "paper-5.2": paper.SEC52}


def optimum_tasks(c: PaperConfig) -> list:
    """A* under each cost on the paper's scenarios and the tables' (deterministic: seed 0)."""
    scenarios = [*PAPER_SCENARIOS, *(s for t in TABLES for s in c.table_scenarios(t))]
    return [c.task(s, OPTIMUM, 0, astar_cost=cost) for s in scenarios for cost in COSTS]


def optima(results: list[Record]) -> dict[tuple[str, str], Record]:
    """The A* record of each (scenario, cost)."""
    return {(r.scenario, r.params.astar_cost): r for r in results if r.planner == OPTIMUM}


def _cell(r: Record | None, name: str, best: Record, digits: int) -> str:
    if r is None or not r.success:
        return "failed | –"
    v = metric(r, name)
    return f"{v:.{digits}f} | {excess(v, metric(best, name)):+.0f} %"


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
    name = COSTS[cost]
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
            gaps.append(excess(metric(r, name), metric(opt, name)))
    if not gaps:
        return "–"
    return f"{statistics.median(gaps):+.0f} % ({len(gaps)})"


def _question(o51: Record, o52: Record, ours51: Record | None) -> list[str]:
    """The paper's question: is Sec. 5.1's Delta-theta_sum close to the best possible?"""
    e51 = excess(paper.SEC51["dtheta_sum"], o51.dtheta_sum)
    answer = "Yes" if abs(e51) <= 10 else "No"
    ours = "" if ours51 is None else f" (ours: {excess(ours51.dtheta_sum, o51.dtheta_sum):.0f} %)"
    return [
        f"**Is Sec. 5.1's {paper.SEC51['dtheta_sum']} rad close to the best possible?** "
        f"{answer} (within 10 % counts as close): the lattice optimum of Δθ_sum for 5.1 is "
        f"{o51.dtheta_sum:.4f} rad in {o51.s_sum} steps, so the paper's path turns the "
        f"joints {e51:.0f} % more than needed{ours}. For 5.2 the optimum is "
        f"{o52.dtheta_sum:.4f} rad in {o52.s_sum} steps against the paper's "
        f"{paper.SEC52['dtheta_sum']} rad ({excess(paper.SEC52['dtheta_sum'], o52.dtheta_sum):+.0f} %)."
    ]


def optimum_section(results: list[Record]) -> list[str]:
    """The optimality-gap tables and what they say about Sec. 5.1's 4.1783 rad."""
    best = optima(results)
    if not best:
        return []
    o51, o52 = best[("paper-5.1", "dtheta")], best[("paper-5.2", "dtheta")]
    expanded = [int(r.extra.get("expanded", 0)) for r in best.values()]
    nodes = max(int(r.extra.get("lattice_nodes", 0)) for r in best.values())
    n_tables = len({s for s, _ in best} - set(PAPER_SCENARIOS))
    ours51 = _seed0(results, "paper-5.1", "improved")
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
        f"scenario; at most {max(expanded)} nodes expanded of the lattice's {nodes:,}).",
        "",
        *_question(o51, o52, ours51),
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
        f"Median excess over the optimum of each metric on the {n_tables} table scenarios, every "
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
