"""The sections of REPORT.md, each a function of records (and of the paper's data)."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from typing import Any

import numpy as np

from ...planners.catalogue import PAPER_PLANNERS
from ...planners.params import PlannerParams
from ...runs.record import Record
from ...scenarios.families import TABLE_FAMILY
from ...scenarios.load import load_scenario
from ...studies.sensitivity import (
    column_labels,
    grid_cells,
    grid_table,
    success_rate,
    sweep_markdown,
)
from .. import data as paper
from ..config import SEEDS, SWEEP_GRID, TABLES, PaperConfig, scenario_name
from ..headline import headline, run_from_result

TOLERANCE = 0.15
"""Relative tolerance the calibration's fit reports a published sum within (a summary of
the fit, not a verdict: verdicts are :mod:`repro.paper.verdicts`')."""


def ms(values: Sequence[float], digits: int = 4) -> str:
    if not values:
        return "–"
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{statistics.mean(values):.{digits}f} ± {sd:.{digits}f}"


def group(results: list[Record], **match) -> list[Record]:
    """The records whose attributes equal ``match`` (``selection`` included)."""
    return [r for r in results if all(getattr(r, k) == v for k, v in match.items())]


def table_row(results: list[Record], table: int, planner: str, selection: str) -> str:
    """Success, extreme points and mean +- sd metrics of one planner on one table's
    scenarios, all seeds, as Markdown cells."""
    rs = [
        r
        for r in results
        if r.scenario.startswith(f"table{table}-")
        and r.planner == planner
        and r.selection == selection
    ]
    s = seed_summary(rs)
    return (
        f"{s['success']}/{s['n']} | {s['extreme']}/{s['n']} | "
        f"{ms(s['s'], 1)} | {ms(s['th'])} | {ms(s['dx'])}"
    )


def seed_summary(rs: list[Record]) -> dict[str, Any]:
    ok = [r for r in rs if r.success]
    return {
        "n": len(rs),
        "success": len(ok),
        "extreme": sum(bool(r.extreme_points) for r in rs),
        "s": [r.s_sum for r in ok],
        "th": [r.dtheta_sum for r in ok],
        "dx": [r.dx_sum for r in ok],
    }


def paper_section(name: str, ref: dict, results: list[Record]) -> list[str]:
    out = []
    seed0 = {(r.planner, r.selection): r for r in results if r.seed == 0}
    imp = seed0[("improved", "min_force")]
    ext_txt = ", ".join(map(str, ref["extreme_points"])) or "none"
    out += [
        "The verdict on each published number, over 100 seeds, is in the Verdicts section "
        "above; seed 0 and the first 10 seeds here describe the runs the figures show.",
        "",
        "| quantity | paper | ours, seed 0 | ours, 10 seeds (mean ± sd of successes) |",
        "|---|---|---|---|",
    ]
    summ = seed_summary(group(results, planner="improved", selection="min_force"))
    for key, label, short in (
        ("s_sum", "$s_{sum}$", "s"),
        ("dtheta_sum", r"$\Delta\theta_{sum}$ [rad]", "th"),
        ("dx_sum", r"$\Delta X_{sum}$ [m]", "dx"),
    ):
        digits = 1 if key == "s_sum" else 4
        mine = getattr(imp, key)
        mine_txt = f"{mine}" if key == "s_sum" else f"{mine:.4f}"
        out.append(f"| {label} | {ref[key]} | {mine_txt} | {ms(summ[short], digits)} |")
    ours_ext = ", ".join(map(str, imp.extreme_points)) or "none"
    out.append(
        f"| jump-out steps | {ext_txt} | {ours_ext} | {summ['extreme']}/{summ['n']} runs "
        "with any |"
    )
    out.append(
        f"| success | yes | {'yes' if imp.success else 'no'} | {summ['success']}/{summ['n']} |"
    )
    out.append("")
    out.append(f"Both selection rules and both planners on `{name}` (10 seeds each):")
    out.append("")
    out.append(
        "| planner | selection | success | runs with extreme points | $s_{sum}$ | "
        r"$\Delta\theta_{sum}$ [rad] | $\Delta X_{sum}$ [m] | seed 0 |"
    )
    out.append("|---|---|---|---|---|---|---|---|")
    for planner in PAPER_PLANNERS:
        for sel in ("min_force", "eq17"):
            rs = group(results, planner=planner, selection=sel)
            s = seed_summary(rs)
            r0 = seed0[(planner, sel)]
            r0_txt = (
                f"{r0.s_sum}, {r0.dtheta_sum:.4f}, {r0.dx_sum:.4f}"
                if r0.success
                else f"failed ({r0.reason})"
            )
            out.append(
                f"| {planner} | {sel} | {s['success']}/{s['n']} | {s['extreme']}/{s['n']} | "
                f"{ms(s['s'], 1)} | {ms(s['th'])} | {ms(s['dx'])} | {r0_txt} |"
            )
    out.append("")
    return out


def paper_table_md(table: int) -> list[str]:
    def cell(run, key):
        if run["s_sum"] is None:
            return "∞"
        if key == "extreme":
            return "Yes" if run["extreme"] else "No"
        return f"{run[key]}" if key == "s_sum" else f"{run[key]:.4f}"

    out = [
        "| S/N | $s_{sum}$ | $\\Delta\\theta_{sum}$ | $\\Delta X_{sum}$ | Extreme point? |",
        "|---|---|---|---|---|",
    ]
    for n, (i, b) in enumerate(paper.TABLES[table], start=1):
        cells = [
            f"{cell(i, k)} ({cell(b, k)})" for k in ("s_sum", "dtheta_sum", "dx_sum", "extreme")
        ]
        out.append(f"| {n} | " + " | ".join(cells) + " |")
    return out


def headline_rows(
    c: PaperConfig, results: list[Record], family: str = TABLE_FAMILY
) -> tuple[dict, dict, list[dict]]:
    """The five headline figures of the paper's own tables, and ours on the table
    scenarios of ``family`` at seed 0 and at every seed."""
    theirs = headline(paper.TABLES)
    by_seed = []
    for seed in SEEDS:
        tables = {}
        for t in TABLES:
            pairs = []
            for i in range(1, len(c.table_scenarios(t, family)) + 1):
                name = scenario_name(t, i, family)
                imp, base = (
                    group(results, scenario=name, planner=p, seed=seed, selection="min_force")[0]
                    for p in PAPER_PLANNERS
                )
                pairs.append((run_from_result(imp), run_from_result(base)))
            tables[t] = pairs
        by_seed.append(headline(tables))
    return theirs, by_seed[0], by_seed


def defaults_text() -> str:
    """The default parameters in one paragraph."""
    p = PlannerParams()
    return (
        f"Default parameters (all in `repro/planners/params.py`): λ = {p.step / np.pi:.2f}π, "
        f"k = {p.k_att:g}, η = {p.eta:g} (Table 3); b = {p.b:g}, link radius {p.link_radius:g} m, "
        f"goal tolerance {p.goal_tolerance:g} m, selection `{p.selection}`, virtual target "
        f"from the point-APF path (step {p.vt_point_step:g} m) at an arc length drawn in "
        f"[{p.vt_range_min:g}, {p.vt_range_max:g}] m (the goal itself when that path is shorter "
        f"than {p.vt_threshold:g} m), invisible obstacle {p.invisible_factor:g} × link radius, "
        f"BQGA {p.bqga_population} chromosomes × {p.bqga_generations} generations in a "
        f"±{p.bqga_box / np.pi:.2f}π box, RRT Δl = {p.rrt_step:g} m with {p.rrt_iterations} "
        f"iterations, at most {p.max_steps} steps and {p.max_jumpouts} jump-outs per plan. A run "
        "without jump-outs moves every joint by 0 or ±λ per step, so its Δθ_sum is an integer "
        "multiple of λ (tested)."
    )


def sweep_section(c: PaperConfig, records: list[Record]) -> list[str]:
    """The parameter sweep (``make sweep``; `figures/sweep.md`) and what it shows."""
    rows, cols, rate, count = grid_table(records, SWEEP_GRID)
    key = next(iter(SWEEP_GRID))
    cells = grid_cells(records, SWEEP_GRID)[2]
    ci = [success_rate([r for cell in line for r in cell]) for line in cells]
    row_mean = np.array([m for m, _, _ in ci])
    col_mean = np.nanmean(rate, axis=0)
    best, worst = int(np.nanargmax(row_mean)), int(np.nanargmin(row_mean))
    spread_cols = 100 * (np.nanmax(col_mean) - np.nanmin(col_mean))
    per_row = int(count.max()) * rate.shape[1]
    n_sc = len({r.scenario for r in records})
    overlap = [i for i in range(len(rows)) if i != best and ci[i][2] >= ci[best][1]]
    sentence = (
        f"Averaged over the other parameter ({per_row} plans of {n_sc} scenarios per value "
        f"of {key}; Wilson 95 % intervals over the scenarios, each weighing one, since its "
        f"seeds and the other parameter's values are not independent draws), success is highest at {key} = {rows[best]} ({100 * row_mean[best]:.0f} % "
        f"[{100 * ci[best][1]:.0f}, {100 * ci[best][2]:.0f}]) and lowest at {key} = "
        f"{rows[worst]} ({100 * row_mean[worst]:.0f} % [{100 * ci[worst][1]:.0f}, "
        f"{100 * ci[worst][2]:.0f}]). "
        + (
            f"The intervals of {key} = {', '.join(str(rows[i]) for i in overlap)} overlap the "
            "best one, so those settings are not distinguishable with this sample; "
            if overlap
            else "No other setting's interval overlaps the best one; "
        )
        + f"across {', '.join(column_labels(SWEEP_GRID))} the column means differ by {spread_cols:.0f} "
        "points. Larger b widens the influence zones until they hold goals (the planner warns "
        "then), where the goal is no longer the potential's minimum."
    )
    return [
        "## Sensitivity to the unstated parameters (`make sweep`)",
        "",
        "\n".join(sweep_markdown(records, SWEEP_GRID, c.sweep_command())),
        "",
        sentence,
        "",
        "![sweep](figures/sweep.png)",
        "",
    ]


def selection_note(r51: list[Record]) -> str:
    """Which selection rule comes closer to Sec. 5.1's three totals (10-seed means)."""
    parts = []
    for key, label in (("s_sum", "s_sum"), ("dtheta_sum", "Δθ_sum"), ("dx_sum", "ΔX_sum")):
        means = {}
        for sel in ("min_force", "eq17"):
            vals = [
                getattr(r, key)
                for r in r51
                if r.planner == "improved" and r.success and r.selection == sel
            ]
            means[sel] = statistics.mean(vals)
        best = min(means, key=lambda k: abs(means[k] - paper.SEC51[key]))
        parts.append(
            f"`{best}` is closer in {label} ({means['min_force']:.4g} vs "
            f"{means['eq17']:.4g}, paper {paper.SEC51[key]})"
        )
    return "; ".join(parts)


def ext_text(r: Record) -> str:
    """The jump-out steps of a run, as words."""
    e = r.extreme_points
    return "no jump-out" if not e else "jump-outs at steps " + ", ".join(map(str, e))


def b_goal_inside() -> str:
    """The b from which the 5.1 goal lies inside the obstacle's influence zone."""
    s = load_scenario("paper-5.1")
    b = s.balls[0]
    gap = float(np.linalg.norm(np.asarray(s.goal) - b.c)) - b.radius
    return f"{gap / b.radius:.2f}"
