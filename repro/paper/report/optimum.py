"""The report's yardstick: each planner's excess over the optimal path on the paper's own
lambda-lattice (:mod:`repro.planners.lattice_astar`), on Sec. 5.1, 5.2 and Tables 5-7."""

from __future__ import annotations

import statistics

from ...runs.record import Record
from ...runs.task import Task
from ...scenarios.generator import to_toml
from ...scenarios.load import load_scenario
from ...scenarios.model import Scenario
from ...studies.benchmark import OPTIMUM, excess, metric
from .. import data as paper
from ..config import OMPL_COMPARED, PAPER_SCENARIOS, SEEDS, TABLES, PaperConfig

COSTS = {"dtheta": "dtheta_sum", "steps": "s_sum", "dx": "dx_sum"}
"""The A* cost of each of the paper's metrics (Eqs. 18-21), by cost name."""
LABELS = {"dtheta": "Δθ_sum [rad]", "steps": "s_sum", "dx": "ΔX_sum [m]"}
GAP_PLANNERS = ("improved", "baseline", "improved-complete", *OMPL_COMPARED)
"""The planners whose excess over the optimum the summary lists."""
PAPER_RUNS = {"paper-5.1": paper.SEC51, "paper-5.2": paper.SEC52}


FREE = "-no-balls"
"""The suffix of a scenario's obstacle-free twin (the same start and goal, no ball)."""


def free_twin(spec: str) -> tuple[str, str]:
    """The name and TOML text of scenario ``spec`` without its balls (the planner table and
    start kept): the yardstick that shows what the obstacles cost."""
    sc = load_scenario(spec)
    twin = Scenario(sc.name + FREE, sc.goal, sc.start, planner=dict(sc.planner))
    return twin.name, to_toml(twin, f"{sc.name} without its balls")


def optimum_tasks(c: PaperConfig) -> list:
    """A* under each cost on the paper's scenarios and the tables' (deterministic: seed 0),
    then on each one's obstacle-free twin (:func:`free_twin`)."""
    scenarios = [*PAPER_SCENARIOS, *(s for t in TABLES for s in c.table_scenarios(t))]
    tasks = [c.task(s, OPTIMUM, 0, astar_cost=cost) for s in scenarios for cost in COSTS]
    for s in scenarios:
        name, text = free_twin(s)
        tasks += [
            Task.make(name, OPTIMUM, 0, c.backend, {"astar_cost": cost}, text=text)
            for cost in COSTS
        ]
    return tasks


def optima(results: list[Record], free: bool = False) -> dict[tuple[str, str], Record]:
    """The A* record of each (scenario, cost); with ``free``, of each scenario's
    obstacle-free twin, keyed by the scenario's own name."""
    return {
        (r.scenario.removesuffix(FREE), r.params.astar_cost): r
        for r in results
        if r.planner == OPTIMUM and r.scenario.endswith(FREE) == free
    }


def obstacle_rows(best: dict, free: dict) -> list[str]:
    """Per metric: the share of scenarios whose optimum the obstacles change, and the
    median of how much they lengthen it."""
    L = [
        "| metric | scenarios where the obstacles change the optimum | median lengthening "
        "(where they do) | Sec. 5.1 with / without | Sec. 5.2 with / without |",
        "|---|---|---|---|---|",
    ]
    for cost, name in COSTS.items():
        pairs = [
            (best[k], free[k])
            for k in sorted(best)
            if k[1] == cost and k in free and best[k].success and free[k].success
        ]
        changed = [excess(metric(b, name), metric(f, name)) for b, f in pairs
                   if abs(metric(b, name) - metric(f, name)) > 1e-9]
        med = f"{statistics.median(changed):+.0f} %" if changed else "–"
        cells = []
        for sc in PAPER_SCENARIOS:
            b, f = best.get((sc, cost)), free.get((sc, cost))
            ok = b is not None and f is not None and b.success and f.success
            cells.append(f"{metric(b, name):.4g} / {metric(f, name):.4g}" if ok else "–")
        L.append(
            f"| {LABELS[cost]} | {len(changed)}/{len(pairs)} | {med} | " + " | ".join(cells) + " |"
        )
    return L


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


def _question(best: dict, ours51: Record | None) -> list[str]:
    """The paper's question: are Sec. 5.1's and 5.2's sums close to the best possible?  In
    every metric, each against its own optimum."""
    o51 = best[("paper-5.1", "dtheta")]
    e51 = excess(paper.SEC51["dtheta_sum"], o51.dtheta_sum)
    answer = "Yes" if abs(e51) <= 10 else "No"
    ours = "" if ours51 is None else f" (ours: {excess(ours51.dtheta_sum, o51.dtheta_sum):.0f} %)"
    L = [
        f"**Is Sec. 5.1's {paper.SEC51['dtheta_sum']} rad close to the best possible?** "
        f"{answer} (within 10 % counts as close): the lattice optimum of Δθ_sum for 5.1 is "
        f"{o51.dtheta_sum:.4f} rad in {o51.s_sum} steps, so the paper's path turns the "
        f"joints {e51:.0f} % more than needed{ours}. The paper's sums against the optimum of "
        "each metric (Δθ is the metric least favourable to the paper):",
        "",
        "| scenario | " + " | ".join(f"{LABELS[c]}: paper / optimum / excess" for c in COSTS) + " |",
        "|---|---|---|---|",
    ]
    for sc, ref in PAPER_RUNS.items():
        cells = []
        for cost, name in COSTS.items():
            o = best.get((sc, cost))
            if o is None or not o.success:
                cells.append("–")
                continue
            v, b = float(ref[name]), metric(o, name)
            cells.append(f"{v:.4g} / {b:.4g} / {excess(v, b):+.0f} %")
        L.append(f"| {sc} | " + " | ".join(cells) + " |")
    return L


def optimum_section(results: list[Record]) -> list[str]:
    """The optimality-gap tables and what they say about Sec. 5.1's 4.1783 rad."""
    best = optima(results)
    if not best:
        return []
    expanded = [r.details.expanded or 0 for r in best.values()]
    nodes = max(r.details.lattice_nodes or 0 for r in best.values())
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
        *_question(best, ours51),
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
        "What the obstacles cost: the optimum of each metric beside the optimum of the same "
        "start and goal without any ball (the lattice's distance to the goal tolerance). "
        "Where the two coincide, the obstacles play no part in the best path, and an excess "
        "over the optimum measures only the planner's detour in free space:",
        "",
        *obstacle_rows(best, optima(results, free=True)),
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
