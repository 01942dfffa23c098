"""REPORT.md: every quantitative claim of Sec. 5 beside ours, from cached results only."""

from __future__ import annotations

import statistics
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import paper_data as paper
from .headline import headline, run_from_result
from .io import write_text_atomic
from .reproduce import EQ17_SEEDS, PLANNER_NAMES, SEEDS, TABLE_OBSTACLES, Context, all_tasks
from .tables import comparison_markdown

TOLERANCE = 0.15
"""Relative tolerance of a 'reproduced' verdict for a single number."""


def _rel(ours: float, theirs: float) -> float:
    return (ours - theirs) / theirs


def verdict(ours: float, theirs: float, tol: float = TOLERANCE) -> str:
    d = _rel(ours, theirs)
    word = "reproduced" if abs(d) <= tol else "not reproduced"
    return f"{word} ({d:+.1%})"


def _ms(values: Sequence[float], digits: int = 4) -> str:
    if not values:
        return "–"
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{statistics.mean(values):.{digits}f} ± {sd:.{digits}f}"


def _group(results: list[dict], **match) -> list[dict]:
    out = []
    for r in results:
        if all(_get(r, k) == v for k, v in match.items()):
            out.append(r)
    return out


def _get(r: dict, key: str):
    if key == "selection":
        return r["params"]["selection"]
    return r[key]


def _table_row(results: list[dict], table: int, planner: str, selection: str) -> str:
    """Success, extreme points and mean +- sd metrics of one planner on one table's
    scenarios, all seeds, as Markdown cells."""
    rs = [
        r
        for r in results
        if r["scenario"].startswith(f"table{table}-")
        and r["planner"] == planner
        and r["params"]["selection"] == selection
    ]
    s = _seed_summary(rs)
    return (
        f"{s['success']}/{s['n']} | {s['extreme']}/{s['n']} | "
        f"{_ms(s['s'], 1)} | {_ms(s['th'])} | {_ms(s['dx'])}"
    )


def _seed_summary(rs: list[dict]) -> dict[str, Any]:
    ok = [r for r in rs if r["success"]]
    return {
        "n": len(rs),
        "success": len(ok),
        "extreme": sum(bool(r["extreme_points"]) for r in rs),
        "s": [r["s_sum"] for r in ok],
        "th": [r["dtheta_sum"] for r in ok],
        "dx": [r["dx_sum"] for r in ok],
    }


def _paper_section(name: str, ref: dict, results: list[dict]) -> list[str]:
    out = []
    seed0 = {(r["planner"], r["params"]["selection"]): r for r in results if r["seed"] == 0}
    imp = seed0[("improved", "min_force")]
    ext_txt = ", ".join(map(str, ref["extreme_points"])) or "none"
    out += [
        "| quantity | paper | ours, seed 0 | ours, 10 seeds (mean ± sd of successes) | verdict (seed 0) |",
        "|---|---|---|---|---|",
    ]
    summ = _seed_summary(_group(results, planner="improved", selection="min_force"))
    for key, label, short in (
        ("s_sum", "$s_{sum}$", "s"),
        ("dtheta_sum", r"$\Delta\theta_{sum}$ [rad]", "th"),
        ("dx_sum", r"$\Delta X_{sum}$ [m]", "dx"),
    ):
        digits = 1 if key == "s_sum" else 4
        mine = imp[key]
        mine_txt = f"{mine}" if key == "s_sum" else f"{mine:.4f}"
        out.append(
            f"| {label} | {ref[key]} | {mine_txt} | {_ms(summ[short], digits)} | "
            f"{verdict(mine, ref[key])} |"
        )
    ours_ext = ", ".join(map(str, imp["extreme_points"])) or "none"
    same = bool(ref["extreme_points"]) == bool(imp["extreme_points"])
    out.append(
        f"| jump-out steps | {ext_txt} | {ours_ext} | {summ['extreme']}/{summ['n']} runs "
        f"with any | {'same qualitative result' if same else 'not reproduced'} |"
    )
    out.append(
        f"| success | yes | {'yes' if imp['success'] else 'no'} | {summ['success']}/"
        f"{summ['n']} | {'reproduced' if imp['success'] else 'not reproduced'} |"
    )
    out.append("")
    out.append(f"Both selection rules and both planners on `{name}` (10 seeds each):")
    out.append("")
    out.append(
        "| planner | selection | success | runs with extreme points | $s_{sum}$ | "
        r"$\Delta\theta_{sum}$ [rad] | $\Delta X_{sum}$ [m] | seed 0 |"
    )
    out.append("|---|---|---|---|---|---|---|---|")
    for planner in PLANNER_NAMES:
        for sel in ("min_force", "eq17"):
            rs = _group(results, planner=planner, selection=sel)
            s = _seed_summary(rs)
            r0 = seed0[(planner, sel)]
            r0_txt = (
                f"{r0['s_sum']}, {r0['dtheta_sum']:.4f}, {r0['dx_sum']:.4f}"
                if r0["success"]
                else f"failed ({r0['reason']})"
            )
            out.append(
                f"| {planner} | {sel} | {s['success']}/{s['n']} | {s['extreme']}/{s['n']} | "
                f"{_ms(s['s'], 1)} | {_ms(s['th'])} | {_ms(s['dx'])} | {r0_txt} |"
            )
    out.append("")
    return out


def _paper_table_md(table: int) -> list[str]:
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


def _headline_rows(ctx: Context, results: list[dict]) -> tuple[dict, dict, list[dict]]:
    theirs = headline(paper.TABLES)
    by_seed = []
    for seed in SEEDS:
        tables = {}
        for t in (5, 6, 7):
            pairs = []
            for scen in ctx.table_scenarios(t):
                name = f"table{t}-s{Path(scen).stem[1:]}"
                imp = [
                    r
                    for r in results
                    if r["scenario"] == name
                    and r["planner"] == "improved"
                    and r["seed"] == seed
                    and r["params"]["selection"] == "min_force"
                ]
                base = [
                    r
                    for r in results
                    if r["scenario"] == name
                    and r["planner"] == "baseline"
                    and r["seed"] == seed
                    and r["params"]["selection"] == "min_force"
                ]
                pairs.append((run_from_result(imp[0]), run_from_result(base[0])))
            tables[t] = pairs
        by_seed.append(headline(tables))
    return theirs, by_seed[0], by_seed


def write_report(ctx: Context) -> Path:
    results = ctx.run(all_tasks(ctx))
    r51 = [r for r in results if r["scenario"] == "paper-5.1"]
    r52 = [r for r in results if r["scenario"] == "paper-5.2"]
    L: list[str] = []
    L += [
        "# Reproduction report: Zhao & Lv (2020), improved APF path planning for the PUMA560",
        "",
        f"Generated by `make reproduce` (`repro report`) on {time.strftime('%Y-%m-%d')} from the "
        f"cached results in `{ctx.results}/` ({len(results)} plans, backend `{ctx.backend}`). "
        "Every number below is computed from those files; the paper's numbers are typed in "
        "`repro/paper_data.py`. A single number is *reproduced* when it lies within "
        f"±{TOLERANCE:.0%} of the paper's.",
        "",
        _defaults_text(),
        "",
        "## Sec. 5.1: one obstacle (Figs. 2, 3)",
        "",
    ]
    L += _paper_section("paper-5.1", paper.SEC51, r51)
    L += ["## Sec. 5.2: three obstacles (Figs. 4, 5, Table 4)", ""]
    L += _paper_section("paper-5.2", paper.SEC52, r52)
    imp52 = [
        r
        for r in r52
        if r["planner"] == "improved" and r["seed"] == 0 and r["params"]["selection"] == "min_force"
    ][0]
    eq52 = [
        r
        for r in r52
        if r["planner"] == "improved" and r["seed"] == 0 and r["params"]["selection"] == "eq17"
    ][0]
    L += [
        "Table 4's first rows against ours (wrist centre after steps 1–3, m):",
        "",
        "| step | paper | ours, min_force | ours, eq17 |",
        "|---|---|---|---|",
    ]
    for step, xyz in paper.TABLE4[:3]:
        a = " ".join(f"{v:.4f}" for v in imp52["end_points"][step])
        b = " ".join(f"{v:.4f}" for v in eq52["end_points"][step])
        L.append(f"| {step} | {' '.join(f'{v:.4f}' for v in xyz)} | {a} | {b} |")
    L += [
        "",
        "Only the `eq17` rule, which steps to the candidate nearest the Eq. (17) point, "
        "takes Table 4's first moves (0, −λ, +λ); the literal smallest-|F| rule also turns "
        "joint 1 from the first step. Our full 5.2 path is `figures/table4.csv`; "
        "`figures/table4.md` lays it out as the paper does.",
        "",
    ]

    # Tables 5-7
    L += [
        "## Tables 5–7: the two methods on six scenarios each (Figs. 6–14)",
        "",
        "The paper never gives the scenarios of Tables 5–7. Ours come from the seeded "
        "generator `repro scenarios` (seed 2020; `scenarios/table5/` … `scenarios/table7/`, "
        "Table 7 alternating three and four balls), so only the *pattern* can be compared, "
        "not the individual rows. Improved outside the parentheses, baseline inside, ∞ for "
        "a failed plan; ours at seed 0.",
        "",
    ]
    for t in (5, 6, 7):
        L += [f"### Table {t}: {TABLE_OBSTACLES[t]}", "", "Paper:", ""]
        L += _paper_table_md(t)
        L += ["", "Ours (seed 0):", ""]
        L += comparison_markdown(ctx.table_pairs(t), "").splitlines()[2:]
        L += [
            "",
            "Ours over 10 seeds (mean ± sd over successful runs):",
            "",
            "| planner | success | runs with extreme points | $s_{sum}$ | "
            "$\\Delta\\theta_{sum}$ [rad] | $\\Delta X_{sum}$ [m] |",
            "|---|---|---|---|---|---|",
        ]
        L += [f"| {p} | {_table_row(results, t, p, 'min_force')} |" for p in PLANNER_NAMES]
        L.append("")

    L += [
        "### All 18 scenarios with the `eq17` selection rule",
        "",
        f'The same comparison with `selection = "eq17"` ({len(EQ17_SEEDS)} seeds per '
        "scenario and planner):",
        "",
        "| table | planner | success | runs with extreme points | $s_{sum}$ | "
        "$\\Delta\\theta_{sum}$ [rad] | $\\Delta X_{sum}$ [m] |",
        "|---|---|---|---|---|---|---|",
    ]
    for t in (5, 6, 7):
        L += [f"| {t} | {p} | {_table_row(results, t, p, 'eq17')} |" for p in PLANNER_NAMES]
    L.append("")

    # headline
    theirs, ours0, by_seed = _headline_rows(ctx, results)
    L += [
        "## The five headline figures of Sec. 5.3",
        "",
        "One formula (`repro/headline.py`) over the 18 comparisons of Tables 5–7: the "
        "extreme-point figure is (E_baseline − E_improved)/18 with E counting runs that met "
        "an extreme point *or failed*; the failure figure is (F_baseline − F_improved)/18; "
        "steps, angle and distance are the mean relative reduction (baseline − improved)/"
        "baseline over the scenarios with two or more obstacles where both methods succeed.",
        "",
        "| figure | paper's text | the formula on the paper's own tables | ours, seed 0 | "
        "ours, 10 seeds (mean ± sd) |",
        "|---|---|---|---|---|",
    ]
    for key, label in (
        ("extreme", "fewer extreme points"),
        ("failure", "fewer failures"),
        ("steps", "fewer steps"),
        ("angle", "smaller angle change"),
        ("distance", "shorter end distance"),
    ):
        vals = [h[key] for h in by_seed if np.isfinite(h[key])]
        L.append(
            f"| {label} | {paper.HEADLINE[key]:.2f} % | {theirs[key]:.2f} % | "
            f"{ours0[key]:.2f} % | {_ms(vals, 2)} % |"
        )
    L += [
        "",
        f"From the paper's own tables the formula gives {theirs['extreme']:.2f} % and "
        f"{theirs['failure']:.2f} % ({theirs['e_count']:.0f}/{theirs['n']:.0f} and "
        f"{theirs['f_count']:.0f}/{theirs['n']:.0f}, counting failures as extreme points), "
        f"against the text's {paper.HEADLINE['extreme']:.2f} % and "
        f"{paper.HEADLINE['failure']:.2f} %; and {theirs['steps']:.2f} %, "
        f"{theirs['angle']:.2f} % and {theirs['distance']:.2f} % over the "
        f"{int(theirs['n_both'])} two-or-more-obstacle runs where both succeed, not quite the "
        f"paper's {paper.HEADLINE['steps']:.2f} %, {paper.HEADLINE['angle']:.2f} % and "
        f"{paper.HEADLINE['distance']:.2f} %: the paper's own averaging is not stated. "
        f"Ours use {int(ours0['n_both'])} such runs at seed 0.",
        "",
    ]

    L += _sweep_section(ctx)

    r51_0 = [
        r
        for r in r51
        if r["planner"] == "improved" and r["seed"] == 0 and r["params"]["selection"] == "min_force"
    ][0]
    from .params import PlannerParams
    from .scenario import load_scenario

    goal52 = np.asarray(load_scenario("paper-5.2").goal)
    rows = dict(paper.TABLE4)
    tol_lo = float(np.linalg.norm(np.array(rows[64]) - goal52))
    tol_hi = float(np.linalg.norm(np.array(rows[65]) - goal52))
    L += [
        _AMBIGUITIES.format(
            b_goal=_b_goal_inside(),
            tol_lo=tol_lo,
            tol_hi=tol_hi,
            p=PlannerParams(),
            bqga_box=PlannerParams().bqga_box / np.pi,
            sel_note=_selection_note(r51),
            t4_steps=max(rows),
            s52_paper=paper.SEC52["s_sum"],
        ),
        "",
        _FIGURES_SECTION.format(ext51=_ext_text(r51_0), ext52=_ext_text(imp52), s52=imp52["s_sum"]),
    ]
    path = Path(ctx.report)
    write_text_atomic(path, "\n".join(L) + "\n")
    return path


def _defaults_text() -> str:
    from .params import PlannerParams

    p = PlannerParams()
    return (
        f"Default parameters (all in `repro/params.py`): λ = {p.step / np.pi:.2f}π, "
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


def _sweep_section(ctx: Context) -> list[str]:
    """The parameter sweep of `make sweep` (figures/sweep.md and .json), if it was run."""
    import json

    md, js = ctx.figures / "sweep.md", ctx.figures / "sweep.json"
    if not (md.is_file() and js.is_file()):
        return [
            "## Sensitivity to the unstated parameters",
            "",
            "Not run yet: `make sweep` writes `figures/sweep.md`, which this section shows.",
            "",
        ]
    data = json.loads(js.read_text())
    rate = np.array([[np.nan if v is None else v for v in row] for row in data["success_rate"]])
    rows, key = data["rows"], data["keys"][0]
    row_mean = np.nanmean(rate, axis=1)
    col_mean = np.nanmean(rate, axis=0)
    best, worst = int(np.nanargmax(row_mean)), int(np.nanargmin(row_mean))
    spread_cols = 100 * (np.nanmax(col_mean) - np.nanmin(col_mean))
    from .benchmark import wilson

    per_row = int(data["plans_per_cell"]) * rate.shape[1]
    ci = [wilson(round(m * per_row), per_row) for m in row_mean]
    overlap = [i for i in range(len(rows)) if i != best and ci[i][2] >= ci[best][1]]
    sentence = (
        f"Averaged over the other parameter ({per_row} plans per value of {key}, Wilson 95 % "
        f"intervals), success is highest at {key} = {rows[best]} ({100 * row_mean[best]:.0f} % "
        f"[{100 * ci[best][1]:.0f}, {100 * ci[best][2]:.0f}]) and lowest at {key} = "
        f"{rows[worst]} ({100 * row_mean[worst]:.0f} % [{100 * ci[worst][1]:.0f}, "
        f"{100 * ci[worst][2]:.0f}]). "
        + (
            f"The intervals of {key} = {', '.join(str(rows[i]) for i in overlap)} overlap the "
            "best one, so those settings are not distinguishable with this sample; "
            if overlap
            else "No other setting's interval overlaps the best one; "
        )
        + f"across {', '.join(data['columns'])} the column means differ by {spread_cols:.0f} "
        "points. Larger b widens the influence zones until they hold goals (the planner warns "
        "then), where the goal is no longer the potential's minimum. The plans of a row share "
        "scenarios and seeds, so the intervals are optimistic."
    )
    return [
        "## Sensitivity to the unstated parameters (`make sweep`)",
        "",
        md.read_text().strip(),
        "",
        sentence,
        "",
        "![sweep](figures/sweep.png)",
        "",
    ]


def _selection_note(r51: list[dict]) -> str:
    """Which selection rule comes closer to Sec. 5.1's three totals (10-seed means)."""
    parts = []
    for key, label in (("s_sum", "s_sum"), ("dtheta_sum", "Δθ_sum"), ("dx_sum", "ΔX_sum")):
        means = {}
        for sel in ("min_force", "eq17"):
            vals = [
                r[key]
                for r in r51
                if r["planner"] == "improved" and r["success"] and r["params"]["selection"] == sel
            ]
            means[sel] = statistics.mean(vals)
        best = min(means, key=lambda k: abs(means[k] - paper.SEC51[key]))
        parts.append(
            f"`{best}` is closer in {label} ({means['min_force']:.4g} vs "
            f"{means['eq17']:.4g}, paper {paper.SEC51[key]})"
        )
    return "; ".join(parts)


def _ext_text(r: dict) -> str:
    e = r["extreme_points"]
    return "no jump-out" if not e else "jump-outs at steps " + ", ".join(map(str, e))


def _b_goal_inside() -> str:
    from .scenario import load_scenario

    s = load_scenario("paper-5.1")
    b = s.balls[0]
    gap = float(np.linalg.norm(np.asarray(s.goal) - b.c)) - b.radius
    return f"{gap / b.radius:.2f}"


_AMBIGUITIES = """## The paper's ambiguities and inconsistencies, and the readings chosen

| where | what the paper says | reading used here (parameter) | why |
|---|---|---|---|
| Table 2, last row | no collision when both roots < 0 *and* both > 1 | *or* | no pair of roots satisfies the literal condition; the segment misses the ball only when both roots lie on the same side outside [0, 1] |
| Eq. (8) | attraction angles taken to "the obstacle centre" | the target | a copy of Eq. (14)'s wording; attraction points at the target |
| Eq. (15) | F_j = F_jx + F_jy + F_jz | the vector sum and its magnitude \\|F\\| | the scalar sum is no magnitude and can vanish for a large force |
| Sec. 4.2.2 | ρ0,i = b·r_i, b unstated | b = {p.b:g} (`b`), ρ0 measured from the ball's surface | with ρ0 from the surface, b ≥ {b_goal} puts the 5.1 goal inside the obstacle's influence zone, where the goal is no longer the potential's minimum and the arm stalls short of it; the planner warns when that happens |
| Sec. 3.2 | a link radius, value unstated | {p.link_radius:g} m (`link_radius`) | a plausible PUMA560 link; every check uses it |
| Sec. 4.3 step (8) | "reaches the vicinity" of the goal | {p.goal_tolerance:g} m (`goal_tolerance`) | Table 4 stops at row 65, {tol_hi:.4f} m from the goal, and went on at row 64, {tol_lo:.4f} m away: the tolerance lies between |
| Sec. 4.3 step (7) | choose the candidate with the smallest resultant force | literal rule by default (`selection = "min_force"`); `eq17` offered | only `eq17` (the candidate nearest the Eq. 17 point) reproduces Table 4's first moves; on Sec. 5.1 (means over 10 seeds) {sel_note} |
| Sec. 4.2.1 | virtual target on the point path "within the specified range"; "small" path length | arc length uniform in [{p.vt_range_min:g}, {p.vt_range_max:g}] m, goal when the path is shorter than {p.vt_threshold:g} m, point step {p.vt_point_step:g} m (`vt_range_min`, `vt_range_max`, `vt_threshold`, `vt_point_step`) | unstated; a range of one to five arm steps ahead |
| Sec. 4.2.3 | an invisible obstacle at "the initial joint angle portion" | a ball of {p.invisible_factor:g} × link radius at the arm's first joint (the base at the shoulder) (`invisible_factor`) | the literal alternative, a ball at the start end point, puts the end at the ball's centre, makes the arm flee its start and contradicts Table 4 |
| Sec. 4.2.4, BQGA step (7) | "if fit(BX) < fit(GX), update BX ← GX … otherwise GX ← BX" | the global best only improves | read literally the global best would get worse |
| Sec. 4.2.4, BQGA and RRT settings | population, generations, search box, Δl, iterations unstated | {p.bqga_population} × {p.bqga_generations} generations in ±{bqga_box:.2f}π; Δl = {p.rrt_step:g} m, {p.rrt_iterations} iterations; X_ggg the tree node nearest the goal (`bqga_*`, `rrt_*`) | small and cheap; the paper's "node at the end of the path" needs a path, taken to the node nearest the goal |
| Sec. 5.3 | the commonly used method's settings | the same field, neighbour search and RRT; a random node of the RRT grown from the end, to be reached within {p.baseline_vt_tolerance:g} m (`baseline_vt_tolerance`) in {p.baseline_vt_steps} steps (`baseline_vt_steps`) | the paper compares "under the same conditions" |
| Table 4 vs text | Table 4 lists {t4_steps} steps; the text says {s52_paper} | both reported; neither matches our 5.2 runs | an inconsistency of the paper |
| Table 4, last row | x = 0.2000 | — | the goal's x is 0.30, and 0.2000 is 0.12 m from the previous row, far more than one step: a typo |
| Table 4, rows 20/21 and 24/25 | identical rows, although the text says repeated positions are not shown | the jump-out step is recorded as a step of its own | the table contradicts the text |
| Table 5 vs Sec. 5.1 | the 5.1 run (52 steps) is in no row of Table 5 | Tables 5–7 use generated scenarios | the paper's comparison scenarios are not given |
| Tables 5, 6 | Δθ 4.0527 appears twice in Table 5, ΔX 1.3254 in both Table 5 and Table 6 | noted | coincidences or copy errors |
| Tables 5–7 | scenarios never given | seeded generator, seed 2020, constraints in `repro/generator.py` | a first draw with goals anywhere in the joint range put several goals behind the robot, which neither planner reached in a trial run of both; the goal configurations were then restricted to the region of the paper's own goals (in front of and above the start, no elbow flip), keeping the seed |
"""

_FIGURES_SECTION = """## Figures

![Fig. 2](figures/fig02.png)

*Fig. 2 (Sec. 5.1): the arm at six steps of the improved planner's path round the ball, the
end path in red. As in the paper the arm passes the obstacle on its side and reaches the goal
without a collision; the paper's drawing cannot be compared in more detail. PyBullet's own
rendering of the same scene: `figures/fig02_bullet.png`.*

![Fig. 3](figures/fig03.png)

*Fig. 3: θ1–θ3 against the step number for that run ({ext51}); the angles change in
steps of at most λ per joint, continuously, as in the paper's figure.*

![Fig. 4](figures/fig04.png)

*Fig. 4 (Sec. 5.2): the three-ball scene; the arm reaches the goal in {s52} steps (the
paper: 59) without touching a ball (every path is re-checked densely in the tests). PyBullet's
rendering: `figures/fig04_bullet.png`.*

![Fig. 5](figures/fig05.png)

*Fig. 5: the joint angles of the 5.2 run ({ext52}; the paper had jump-outs at steps 21
and 24); jump-out steps, when there are any, are dashed lines.*

| | $s_{{sum}}$ | $\\Delta\\theta_{{sum}}$ | $\\Delta X_{{sum}}$ |
|---|---|---|---|
| one obstacle | ![Fig. 6](figures/fig06.png) | ![Fig. 7](figures/fig07.png) | ![Fig. 8](figures/fig08.png) |
| two obstacles | ![Fig. 9](figures/fig09.png) | ![Fig. 10](figures/fig10.png) | ![Fig. 11](figures/fig11.png) |
| three or more | ![Fig. 12](figures/fig12.png) | ![Fig. 13](figures/fig13.png) | ![Fig. 14](figures/fig14.png) |

*Figs. 6–14: our Tables 5–7 as grouped bars, improved beside baseline, failed runs as
hatched bars marked ∞, as in the paper's histograms.*
"""
