"""The reproduction of Sec. 5: which plans each figure and table needs, and the builders.

Every target first makes sure its plans are in the result cache (planning only what is
missing), then draws from the cached files.  Targets: fig02 ... fig14, table4 ... table7,
report (REPORT.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .experiments import Task, ensure_results

SEEDS = tuple(range(10))
"""Seeds of the repeated runs reported as mean +- sd (the tables show seed 0)."""
EQ17_SEEDS = tuple(range(3))
"""Seeds of the table scenarios re-run with the eq17 selection rule (report only)."""
PLANNER_NAMES = ("improved", "baseline")
TABLE_OBSTACLES = {5: "an obstacle", 6: "two obstacles", 7: "3 or more obstacles"}
BAR_FIGURES = {  # figure number: (table, metric)
    6: (5, "s_sum"),
    7: (5, "dtheta_sum"),
    8: (5, "dx_sum"),
    9: (6, "s_sum"),
    10: (6, "dtheta_sum"),
    11: (6, "dx_sum"),
    12: (7, "s_sum"),
    13: (7, "dtheta_sum"),
    14: (7, "dx_sum"),
}


@dataclass
class Context:
    """Where things go and how plans are run."""

    results: Path = Path("results")
    figures: Path = Path("figures")
    scenarios: Path = Path("scenarios")
    report: Path = Path("REPORT.md")
    backend: str = "bullet"
    workers: int | None = None
    progress: bool = True

    def run(self, tasks: list[Task]) -> list[dict[str, Any]]:
        return ensure_results(tasks, self.results, self.workers, self.progress)

    def task(self, scenario: str, planner: str = "improved", seed: int = 0, **over) -> Task:
        return Task(scenario, planner, seed, self.backend, tuple(sorted(over.items())))

    def table_scenarios(self, table: int) -> list[str]:
        return [str(self.scenarios / f"table{table}" / f"s{i}.toml") for i in range(1, 7)]

    def table_pairs(self, table: int, seed: int = 0) -> list[tuple[dict, dict]]:
        tasks = [self.task(s, p, seed) for s in self.table_scenarios(table) for p in PLANNER_NAMES]
        res = self.run(tasks)
        return [(res[i], res[i + 1]) for i in range(0, len(res), 2)]


def build_fig_paper(ctx: Context, number: int) -> list[Path]:
    from .figures import fig_arm, fig_bullet, fig_joints

    scenario = "paper-5.1" if number in (2, 3) else "paper-5.2"
    (result,) = ctx.run([ctx.task(scenario)])
    stem = ctx.figures / f"fig{number:02d}"
    if number in (2, 4):
        what = "an obstacle (Sec. 5.1)" if number == 2 else "three obstacles (Sec. 5.2)"
        title = f"Fig. {number}: path plan of {what}"
        return fig_arm(result, stem, title) + [fig_bullet(result, Path(f"{stem}_bullet"), title)]
    sec = "5.1" if number == 3 else "5.2"
    return fig_joints(result, stem, f"Fig. {number} (Sec. {sec})")


def build_fig_bars(ctx: Context, number: int) -> list[Path]:
    from .figures import METRICS, fig_bars

    table, metric = BAR_FIGURES[number]
    label = METRICS[metric][0]
    title = (
        f"Fig. {number}: comparison of {label} with {TABLE_OBSTACLES[table]} "
        f"(Table {table}, seed 0)"
    )
    return fig_bars(ctx.table_pairs(table), metric, ctx.figures / f"fig{number:02d}", title)


def build_table4(ctx: Context) -> list[Path]:
    from .tables import table4_csv, table4_markdown, write_table

    (result,) = ctx.run([ctx.task("paper-5.2")])
    cap = (
        f"Table 4: coordinates of the path points of the end (paper-5.2, improved, seed 0, "
        f"{ctx.backend}); full path in table4.csv"
    )
    return write_table(ctx.figures / "table4", table4_markdown(result, cap), table4_csv(result))


def build_table(ctx: Context, table: int) -> list[Path]:
    from .tables import comparison_csv, comparison_markdown, write_table

    pairs = ctx.table_pairs(table)
    cap = (
        f"Table {table}: comparison of the two methods with {TABLE_OBSTACLES[table]} "
        "(improved outside the parentheses, baseline inside; ∞: planning failed; seed 0)"
    )
    return write_table(
        ctx.figures / f"table{table}", comparison_markdown(pairs, cap), comparison_csv(pairs)
    )


def build_animations(ctx: Context) -> list[Path]:
    """figures/anim_paper-5.1.gif and anim_paper-5.2.gif, redrawn only when the plan changed
    (the plan's cache key is kept beside each GIF)."""
    from .animate import animate
    from .io import write_text_atomic

    out = []
    for scenario in ("paper-5.1", "paper-5.2"):
        (result,) = ctx.run([ctx.task(scenario)])
        gif = ctx.figures / f"anim_{scenario}.gif"
        key_file = ctx.figures / f".anim_{scenario}.key"
        if (
            gif.is_file()
            and key_file.is_file()
            and key_file.read_text().strip() == result["cache_key"]
        ):
            continue
        animate(result, gif, max_frames=30)
        write_text_atomic(key_file, result["cache_key"] + "\n")
        out.append(gif)
    return out


def build_report(ctx: Context) -> list[Path]:
    from .report import write_report

    return [write_report(ctx)]


TARGETS: dict[str, Callable[[Context], list[Path]]] = {}
for _n in (2, 3, 4, 5):
    TARGETS[f"fig{_n:02d}"] = lambda ctx, n=_n: build_fig_paper(ctx, n)
for _n in BAR_FIGURES:
    TARGETS[f"fig{_n:02d}"] = lambda ctx, n=_n: build_fig_bars(ctx, n)
TARGETS["table4"] = build_table4
for _n in (5, 6, 7):
    TARGETS[f"table{_n}"] = lambda ctx, n=_n: build_table(ctx, n)
TARGETS["animations"] = build_animations
TARGETS["report"] = build_report

FIGURES = tuple(t for t in TARGETS if t.startswith("fig"))
TABLES = tuple(t for t in TARGETS if t.startswith("table"))


def all_tasks(ctx: Context) -> list[Task]:
    """Every plan the report needs: both paper scenarios and all table scenarios, both
    planners, every seed; and the paper scenarios with the eq17 selection rule."""
    tasks = []
    for scenario in ("paper-5.1", "paper-5.2"):
        for p in PLANNER_NAMES:
            tasks += [ctx.task(scenario, p, s) for s in SEEDS]
            tasks += [ctx.task(scenario, p, s, selection="eq17") for s in SEEDS]
    for table in (5, 6, 7):
        for scenario in ctx.table_scenarios(table):
            tasks += [ctx.task(scenario, p, s) for p in PLANNER_NAMES for s in SEEDS]
            tasks += [
                ctx.task(scenario, p, s, selection="eq17")
                for p in PLANNER_NAMES
                for s in EQ17_SEEDS
            ]
    return tasks
